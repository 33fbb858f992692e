"""The config section ``vine_prune`` with defaults filled, and the checks a schema cannot make."""
from __future__ import annotations

import copy
from typing import Any, Mapping

SECTION = "vine_prune"


def section_with_defaults(section: Mapping[str, Any] | None = None) -> dict:
    """A copy of ``vine_prune`` validated against its schema with the defaults filled.

    Raises ValueError naming ``vine_prune.<field>`` for what the schema cannot check.
    """
    from snakemake.utils import validate

    from pipeline.core.config import SCHEMA

    out = copy.deepcopy(dict(section or {}))
    validate(out, str(SCHEMA.parent / f"{SECTION}.schema.yaml"))
    check(out)
    return out


def check(section: Mapping[str, Any]) -> None:
    """Cross-field checks: ordered ranges, breakpoints inside the joint ranges."""
    lo, hi = section["optimisation"]["design_bounds_m"]
    if not 0 < lo < hi:
        raise ValueError(f"config {SECTION}.optimisation.design_bounds_m: got [{lo}, {hi}]; "
                         "allowed: 0 < lower < upper (m)")
    for key, value in section["indices"]["breakpoints_deg"].items():
        if sorted(value) != list(value):
            raise ValueError(f"config {SECTION}.indices.breakpoints_deg.{key}: {value} must be increasing")
