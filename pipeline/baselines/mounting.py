"""Commercial arms with a task's end-effector: derived arm files written next to the results.

A shipped arm file describes the bare arm up to its flange. A task mounts its own tool
(the paper's end-effector) by adding its length to the file's ``tool.d``; the derived file
keeps every other entry, so the IK engine and the studies' functions, which take arm
names or paths, use it like any shipped arm.
"""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import yaml

from casadi_models.arm import LENGTH_UNITS, Arm
from casadi_models.arm_files import arm_path, load_arm
from pipeline.core.yamlio import load_yaml


def mount_tool(name: str, tool_m: float, out_path: str | Path) -> Path:
    """Write arm ``name`` with ``tool_m`` [m] added along its last z axis to ``out_path``
    (the written arm is named after that file, e.g. ``iiwa14_tool175mm.yaml``).

    Raises ValueError for a negative or non-finite tool length.
    """
    if not (tool_m >= 0.0 and tool_m < 10.0):
        raise ValueError(f"end-effector length of {name}: {tool_m} m; allowed [0, 10) m")
    data = load_yaml(arm_path(name))
    scale = LENGTH_UNITS[data["units"]["length"]]
    tool = dict(data.get("tool") or {})
    tool["d"] = float(tool.get("d", 0.0)) + tool_m / scale
    data["tool"] = tool
    data["name"] = Path(out_path).stem  # an arm file's name is its file name (casadi_models.arm.check_name)
    data["notes"] = list(data.get("notes") or []) + [
        f"Derived from {arm_path(name).name}: {tool_m * 1e3:g} mm end-effector added to tool.d (study baselines)."]
    out = Path(out_path)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(yaml.safe_dump(data, sort_keys=False))
    load_arm(out)  # validate what was written
    return out


def arm_section(arm: Arm, n_joints: int, wrist_d: float) -> Arm:
    """The positioning section of an arm: its first ``n_joints`` joints with the point
    ``wrist_d`` [m] along the last z axis (e.g. the wrist centre) as the tool."""
    if not 1 <= n_joints <= arm.n:
        raise ValueError(f"arm section of {arm.name}: n_joints = {n_joints}; allowed [1, {arm.n}]")
    return replace(arm, name=f"{arm.name}_arm{n_joints}", joints=arm.joints[:n_joints], tool_d=wrist_d, path="")
