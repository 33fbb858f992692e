"""Logging for rule scripts: everything a script prints goes to its Snakemake log."""
from __future__ import annotations

import contextlib
import logging
import os
import sys
from pathlib import Path
from typing import Iterator


@contextlib.contextmanager
def redirect_log(path: str | Path) -> Iterator[logging.Logger]:
    """Send stdout, stderr and the ``pipeline`` logger to ``path`` for the block.

    The first line records the threads the job may use: Snakemake sets
    ``$OMP_NUM_THREADS`` (and the BLAS variables) to the rule's ``threads``, which the
    IK engine honours (`casadi_models.ik.threads_for`), so a cluster job's log shows
    whether it used the cores it asked for.
    """
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as fh:
        handler = logging.StreamHandler(fh)
        handler.setFormatter(logging.Formatter("%(asctime)s %(name)s %(levelname)s %(message)s"))
        logger = logging.getLogger("pipeline")
        logger.addHandler(handler)
        logger.setLevel(logging.INFO)
        logger.info(thread_note())
        try:
            with contextlib.redirect_stdout(fh), contextlib.redirect_stderr(fh):
                yield logger
        except BaseException:
            import traceback
            traceback.print_exc(file=fh)
            raise
        finally:
            logger.removeHandler(handler)


def thread_note() -> str:
    """One line: ``$OMP_NUM_THREADS`` and the CPUs this process may run on."""
    cpus = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return f"threads: OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS', 'unset')}, {cpus} CPUs available"
