"""The error of a cross-field check: the field and the problem (the pre-check adds the files)."""
from __future__ import annotations

import re


class FieldError(ValueError):
    """A config field's problem; :func:`pipeline.workflow.precheck.check_config` adds the config files."""

    def __init__(self, fieldname: str, problem: str):
        self.field, self.problem = fieldname, problem
        super().__init__(f"config {fieldname}: {problem}")


# The settings modules raise ValueError("config <section>.<field>: <problem>").
_SETTINGS_MESSAGE = re.compile(r"^config ([A-Za-z_][\w.\[\]\-]*?):\s+(.*)$", re.S)


def as_field_error(exc: ValueError, section: str) -> FieldError:
    """A settings module's ValueError as a :class:`FieldError` (the field it names, else ``section``)."""
    if isinstance(exc, FieldError):
        return exc
    msg = " ".join(str(exc).split())
    m = _SETTINGS_MESSAGE.match(msg)
    if m and (m.group(1) == section or m.group(1).startswith(section + ".") or m.group(1).startswith(section + "[")):
        return FieldError(m.group(1), m.group(2))
    return FieldError(section, msg)
