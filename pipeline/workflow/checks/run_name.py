"""``run_name``: the folder ``results/<run_name>/`` of a run, which must stay in ``results/``.

A single path component of letters, digits, ``-`` and ``_`` (so not ``.``, ``..``, no ``/``),
and not a name the pipeline itself writes at the top level of ``results/``: the compiled-code
cache ``_build`` (casadi_models/codegen.py), the cluster profiles' ``logs`` (profiles/*), and
``benchmarks`` (measured rates of the benchmark scripts). Names starting with ``_`` are kept for
the pipeline's own folders.
"""
from __future__ import annotations

import re

from .errors import FieldError

PATTERN = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_-]{0,63}$")
RESERVED = ("_build", "logs", "benchmarks")


def check(name: object) -> None:
    allowed = ("a single folder name of 1-64 letters, digits, '-' and '_', starting with a letter or "
               f"digit, not one of the pipeline's own folders under results/ {list(RESERVED)}")
    if not isinstance(name, str) or not PATTERN.match(name):
        raise FieldError("run_name", f"got {name!r}; allowed: {allowed}")
    if name.lower() in RESERVED:
        raise FieldError("run_name", f"got {name!r}: results/{name} is the pipeline's own folder; allowed: {allowed}")
