"""The pre-check of a run: every config file, arm file and task file checked before any job.

The Snakefile and ``bin/run`` (``python -m pipeline.workflow.precheck run-name ...``) call
:func:`check_config`, so both refuse the same inputs with the same one-line messages
naming the file and the field. It sits above the studies (it may read any study's or
the toolkit's files); the schema helpers it uses are in :mod:`pipeline.core.config`.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Iterable

from casadi_models.arm import ArmFileError
from casadi_models.arm_files import load_arm
from pipeline.core.config import (SCHEMA, ConfigError, Draft202012Validator, _allowed, _arm_fields, _field,
                                  _merge, _non_finite, _registry, _with_defaults, full_schema, read_config_file)
from pipeline.toolkit.tasks import TaskFileError, load_task, resolve_task_path
from pipeline.workflow.checks import FieldError, precheck
from pipeline.workflow.checks.run_name import check as check_run_name
from pipeline.workflow.sweeps import SweepError
from pipeline.workflow.sweeps import apply as apply_sweeps


def check_config(config: dict, sources: Iterable[str] = ("config/config.yaml",),
                 schema_path: Path = SCHEMA) -> dict:
    """Validate ``config`` in place (filling defaults) and return it.

    Raises :class:`ConfigError` naming the config file(s), the field and the allowed
    range. Also loads every arm and task file the config names and runs the cross-field
    rules of :mod:`pipeline.workflow.checks` (studies, arm families, codesign cases). The
    design sweeps (``codesign.sweeps``) are expanded into cases of ``codesign.cases`` here, their
    derived task and arm files written (:func:`pipeline.workflow.sweeps.apply`).
    """
    where = " + ".join(str(s) for s in sources)
    given = set(config) if isinstance(config, dict) else set()  # sections the files give (before defaults)
    schema = full_schema(schema_path)
    cls = _with_defaults(Draft202012Validator)
    validator = cls(schema, registry=_registry(schema_path))
    if isinstance(config, dict) and isinstance(config.get("run_name"), str):
        try:  # before the schema: its words say more than the schema's pattern
            check_run_name(config["run_name"])
        except FieldError as exc:
            raise ConfigError(f"config ({where}): field '{exc.field}': {exc.problem}") from None
    errors = sorted(validator.iter_errors(config), key=lambda e: list(e.absolute_path))
    if errors:
        e = errors[0]
        raise ConfigError(f"config ({where}): field '{_field(e)}': {e.message}{_allowed(e)}")
    bad = _non_finite(config)
    if bad:
        raise ConfigError(f"config ({where}): field '{bad}': must be a finite number (got NaN or infinity)")
    for fieldname, name in _arm_fields(config):
        try:
            load_arm(name)
        except ArmFileError as exc:
            raise ConfigError(f"config ({where}): field '{fieldname}': arm {name!r} is invalid: {exc}") from None
    for fieldname, name in _arm_fields(config, key_name="task", list_key=None):
        try:
            load_task(resolve_task_path(name))
        except TaskFileError as exc:
            raise ConfigError(f"config ({where}): field '{fieldname}': task file {name!r} is invalid: {exc}") from None
    # Design sweeps: expanded into ordinary cases of codesign.cases (their derived task and arm
    # files written), every axis value checked before any job: pipeline/workflow/sweeps.py.
    try:
        apply_sweeps(config)
    except SweepError as exc:
        raise ConfigError(f"config ({where}): field '{exc.field}': {exc.problem}") from None
    # Cross-field rules (run_name, study settings, arm families, codesign cases): pipeline/workflow/checks.
    try:
        precheck(config, given)
    except FieldError as exc:
        raise ConfigError(f"config ({where}): field '{exc.field}': {exc.problem}") from None
    return config


def load_config(*files: str | Path) -> dict:
    """Merge YAML config files (later ones override earlier ones) and validate them."""
    merged: dict[str, Any] = {}
    for f in files:
        _merge(merged, read_config_file(f))
    return check_config(merged, [str(f) for f in files])



def run_name(*files: str | Path) -> str:
    """The validated ``run_name`` of merged config files (outputs go to results/<run_name>/)."""
    return load_config(*files)["run_name"]


if __name__ == "__main__":  # python -m pipeline.workflow.precheck run-name FILE [FILE ...]  (bin/run)
    import sys

    if len(sys.argv) < 3 or sys.argv[1] != "run-name":
        sys.exit("usage: python -m pipeline.workflow.precheck run-name CONFIG [OVERRIDE ...]")
    try:
        print(run_name(*sys.argv[2:]))
    except ConfigError as e:
        sys.exit(f"config error: {e}")
