"""Logging for rule scripts: everything a script prints goes to its Snakemake log."""
from __future__ import annotations

import contextlib
import logging
import sys
from pathlib import Path
from typing import Iterator


@contextlib.contextmanager
def redirect_log(path: str | Path) -> Iterator[logging.Logger]:
    """Send stdout, stderr and the ``pipeline`` logger to ``path`` for the block."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as fh:
        handler = logging.StreamHandler(fh)
        handler.setFormatter(logging.Formatter("%(asctime)s %(name)s %(levelname)s %(message)s"))
        logger = logging.getLogger("pipeline")
        logger.addHandler(handler)
        logger.setLevel(logging.INFO)
        try:
            with contextlib.redirect_stdout(fh), contextlib.redirect_stderr(fh):
                yield logger
        except BaseException:
            import traceback
            traceback.print_exc(file=fh)
            raise
        finally:
            logger.removeHandler(handler)
