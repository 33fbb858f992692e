"""The pre-check: every cross-field rule of the config, run before any job.

:func:`pipeline.workflow.precheck.check_config` (called by the Snakefile and by ``bin/run`` through
``python -m pipeline.workflow.precheck``) validates the schema, then calls :func:`precheck` here. What a
JSON schema cannot say is checked in this package:

- ``run_name`` stays inside ``results/`` (:mod:`.run_name`);
- each study section passes its own settings checks (``pipeline/<study>/settings.py``) and
  names an arm of the family the study needs (:mod:`.families`);
- each codesign case: its ``task_sizes`` name sets and counts the task file has, and its
  task file's targets lie at a plausible distance for its arm (:mod:`.cases`);
- every arm the dynamics FMU checks has motors (:func:`.studies.dynamics_arms`).

Every refusal is a :class:`FieldError` (the field and the problem); ``check_config`` adds the
config files, so the user reads one line: file, field, what is allowed.
"""
from __future__ import annotations

from typing import Any, Mapping

from .errors import FieldError, as_field_error

__all__ = ["FieldError", "as_field_error", "precheck"]


def precheck(config: Mapping[str, Any], given: set[str] | None = None) -> None:
    """Run every cross-field check on a schema-valid config (defaults filled); raise
    :class:`FieldError` for the first problem. ``given``: the sections the config files give
    (a study section only filled with schema defaults is not checked; default None: all)."""
    from . import cases, families, run_name, studies

    sections = {k: v for k, v in config.items() if given is None or k in given}
    run_name.check(config["run_name"])
    families.check(sections)
    studies.check(sections)
    cases.check(sections)
    studies.dynamics_arms(config)  # the rule file uses the defaults too
