"""Arm files that are views of another arm file: one source for shared geometry.

A view file names its parent (``view_of``) and takes the parent's first ``joints`` rows,
design variables and limits as they are. ``point: next_d`` moves the tool point to the
offset d of the parent's next joint along the last joint's z axis (e.g. the wrist centre
of a spherical wrist), written as that last row's ``a`` so a design variable may be the
offset: for a row with twist +-90 deg, the point d along z_i is the point a along x_i of
the same row with theta shifted by -+90 deg and twist 0. ``zero_shift_deg`` shifts the
zero of a view joint against the parent's (theta offset added, limits unchanged).

Fields: name, view_of, joints, point (``next_d`` or ``flange``), zero_shift_deg
({joint number: deg}), description, source, notes.
"""
from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Any, Mapping

from .arm import Arm, ArmFileError, Joint

VIEW_FIELDS = {"name", "view_of", "joints", "point", "zero_shift_deg", "description", "source", "notes"}
POINTS = ("next_d", "flange")


def with_twist(arm: Arm, joint: int, alpha_rad: float, name: str | None = None) -> Arm:
    """``arm`` with the twist of joint ``joint`` (1-based) set to ``alpha_rad`` [rad]."""
    if not 1 <= joint <= arm.n:
        raise ValueError(f"arm {arm.name}: joint {joint} out of range [1, {arm.n}]")
    joints = list(arm.joints)
    joints[joint - 1] = replace(joints[joint - 1], alpha=float(alpha_rad))
    return replace(arm, name=name or arm.name, joints=tuple(joints), path="")


def section_view(parent: Arm, n_joints: int, point: str = "next_d",
                 zero_shift_rad: Mapping[int, float] | None = None, name: str | None = None) -> Arm:
    """The first ``n_joints`` joints of ``parent`` with the tool point of ``point``.

    ``next_d``: the point at joint n+1's offset d along z_n (standard DH, that row's a = 0,
    twist +-pi/2 and joint n+1's a = 0), folded into row n as a = d_{n+1}, twist 0, theta
    shifted by -sign(twist) pi/2, so that it equals the parent's point at the same q.
    ``zero_shift_rad`` adds a further theta offset per joint (1-based) [rad].
    """
    if not 1 <= n_joints <= parent.n:
        raise ValueError(f"view of {parent.name}: joints = {n_joints}; allowed [1, {parent.n}]")
    if point not in POINTS:
        raise ValueError(f"view of {parent.name}: point {point!r}; allowed {list(POINTS)}")
    joints = list(parent.joints[:n_joints])
    tool_d = parent.tool_d if n_joints == parent.n else 0.0
    if point == "next_d":
        if n_joints == parent.n or parent.convention != "standard":
            raise ValueError(f"view of {parent.name}: point next_d needs a standard-DH joint after joint {n_joints}")
        last, nxt = joints[-1], parent.joints[n_joints]
        if (last.a != 0 or nxt.a != 0 or isinstance(last.alpha, str) or isinstance(last.theta, str)
                or not math.isclose(abs(last.alpha), math.pi / 2, abs_tol=1e-12)):
            raise ValueError(f"view of {parent.name}: point next_d needs joint {n_joints} with a = 0, twist +-90 deg "
                             f"and joint {n_joints + 1} with a = 0")
        theta = last.theta - math.copysign(math.pi / 2, last.alpha)
        joints[-1] = Joint(last.type, a=nxt.d, alpha=0.0, d=last.d, theta=theta, lower=last.lower, upper=last.upper)
        tool_d = 0.0
    for j, shift in (zero_shift_rad or {}).items():
        if not 1 <= j <= n_joints or joints[j - 1].type != "R":
            raise ValueError(f"view of {parent.name}: zero shift of joint {j}; allowed: revolute joints 1-{n_joints}")
        joints[j - 1] = replace(joints[j - 1], theta=joints[j - 1].theta + float(shift))
    return replace(parent, name=name or f"{parent.name}_arm{n_joints}", joints=tuple(joints), tool_d=tool_d,
                   path="", notes=parent.notes)


def parse_view(data: Mapping[str, Any], path: Path | str, load) -> Arm:
    """An :class:`Arm` from a view file's mapping; ``load`` loads the parent by name."""
    unknown = sorted(set(data) - VIEW_FIELDS)
    if unknown:
        raise ArmFileError(path, unknown[0], f"unknown field of a view file; allowed: {sorted(VIEW_FIELDS)}")
    for key in ("name", "view_of", "joints"):
        if key not in data:
            raise ArmFileError(path, key, "missing; a view file needs name, view_of, joints")
    parent = load(str(data["view_of"]))
    n = data["joints"]
    if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= parent.n:
        raise ArmFileError(path, "joints", f"got {n!r}; allowed: integer in [1, {parent.n}] (joints of {parent.name})")
    point = data.get("point", "flange")
    if point not in POINTS:
        raise ArmFileError(path, "point", f"got {point!r}; allowed: {list(POINTS)}")
    shifts = {}
    for key, value in (data.get("zero_shift_deg") or {}).items():
        if str(key) not in {str(i) for i in range(1, n + 1)} or isinstance(value, bool) \
                or not isinstance(value, (int, float)):
            raise ArmFileError(path, f"zero_shift_deg.{key}", f"allowed: joint 1-{n} -> angle in deg")
        shifts[int(key)] = math.radians(value)
    try:
        arm = section_view(parent, n, point, shifts, str(data["name"]))
    except ValueError as exc:
        msg = str(exc)
        fieldname = "joints" if "joints =" in msg else "zero_shift_deg" if "zero shift" in msg else "point"
        raise ArmFileError(path, fieldname, msg) from None
    return replace(arm, path=str(path), description=str(data.get("description", "")),
                   source=str(data.get("source", parent.source)),
                   notes=tuple(str(s) for s in data.get("notes", []) or []))
