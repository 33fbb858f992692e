"""Named readings of the paper (issue 13): variants computed and reported beside the default.

A reading overrides some of: ``manipulability_form`` and ``isotropy_weighting`` (which
globalisation, Section 7), ``breakpoints_deg`` (its quadrature), ``joint2_twist_deg`` (the
garbled twist of joint 2, Tables 1-2) and ``q4_zero_shift_deg`` (where the arm section's q4
starts: Table 2's 90-deg elbow or prubot7's straight one). The arm section is always a view
of the 7R arm file (casadi_models/views.py), so a twist reading changes both.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Mapping

import yaml

from casadi_models.arm import Arm
from casadi_models.arm_files import arm_path, load_arm, parse_arm
from casadi_models.views import section_view, with_twist
from pipeline.core.yamlio import load_yaml

INDEX_KEYS = ("manipulability_form", "isotropy_weighting", "breakpoints_deg")
ARM_KEYS = ("joint2_twist_deg", "q4_zero_shift_deg")
MANIPULABILITY_KEY = {"paper": "w2_mean", "workspace_mean": "w2_workspace", "gosselin": "w_gosselin"}
ISOTROPY_KEY = {"volume": "iso_volume", "uniform": "iso_uniform", "workspace": "iso_workspace"}


def readings(section: Mapping[str, Any]) -> list[dict]:
    """The configured readings (``vine_prune.readings``), each a dict with its name."""
    return [dict(r) for r in section.get("readings", [])]


def indices_settings(section: Mapping[str, Any], reading: Mapping[str, Any] | None) -> dict:
    """``vine_prune.indices`` with the reading's overrides."""
    return {**section["indices"], **{k: reading[k] for k in INDEX_KEYS if reading and k in reading}}


def with_reading(section: Mapping[str, Any], reading: Mapping[str, Any] | None) -> dict:
    """A copy of the section whose ``indices`` carry the reading's overrides."""
    return {**section, "indices": indices_settings(section, reading)}


def changes_arm(reading: Mapping[str, Any] | None) -> bool:
    return bool(reading) and any(k in reading for k in ARM_KEYS)


def section_arm(section: Mapping[str, Any], reading: Mapping[str, Any] | None = None) -> Arm:
    """The arm section (``arm_section``, a view file) under a reading's twist and q4 zero."""
    if not changes_arm(reading):
        return load_arm(section["arm_section"])
    spec = load_yaml(arm_path(section["arm_section"]))
    if "view_of" not in spec:
        raise ValueError(f"config vine_prune.arm_section: {section['arm_section']} is not a view of the 7R arm; "
                         "readings of the twist need one (casadi_models/views.py)")
    parent = load_arm(spec["view_of"])
    if "joint2_twist_deg" in reading:
        parent = with_twist(parent, 2, math.radians(reading["joint2_twist_deg"]))
    shifts = {int(k): math.radians(v) for k, v in (spec.get("zero_shift_deg") or {}).items()}
    if "q4_zero_shift_deg" in reading:
        shifts[4] = math.radians(reading["q4_zero_shift_deg"])
    return section_view(parent, int(spec["joints"]), spec.get("point", "flange"), shifts,
                        name=f"{spec['name']}_{reading['name']}")


def write_arm_variant(arm_name: str, reading: Mapping[str, Any], out_path: str | Path) -> Path:
    """The 7R arm file with the reading's joint-2 twist [deg], written to ``out_path`` (for the IK engine)."""
    data = load_yaml(arm_path(arm_name))
    scale = {"deg": 1.0, "rad": math.pi / 180}[data["units"]["angle"]]
    data["joints"][1][2] = float(reading["joint2_twist_deg"]) * scale
    # named after its file (casadi_models.arm.check_name); the study writes <arm>_<reading>.yaml
    data["name"] = Path(out_path).stem
    data["notes"] = list(data.get("notes") or []) + [
        f"Reading {reading['name']} of vine_prune: twist of joint 2 = {reading['joint2_twist_deg']} deg."]
    out = Path(out_path)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(yaml.safe_dump(data, sort_keys=False))
    parse_arm(load_yaml(out), out)
    return out
