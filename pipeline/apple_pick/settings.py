"""The validated config section ``apple_pick`` as frozen settings, with the checks a
JSON schema cannot make (NaN, cross-field consistency). Errors name the field."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from pipeline.toolkit.motion import TorqueSettings, torque_settings

from .workspace import Hypothesis

SECTION = "apple_pick"


def _finite(value: Any, field: str, lower: float | None = None, strict: bool = True, unit: str = "") -> float:
    """``value`` as a float; ValueError naming ``apple_pick.<field>`` if NaN, inf or too small."""
    v = float(value)
    bad = not math.isfinite(v) or (lower is not None and (v <= lower if strict else v < lower))
    if bad:
        rel = ">" if strict else ">="
        allowed = f"a finite number {rel} {lower} {unit}".rstrip() if lower is not None else "a finite number"
        raise ValueError(f"config {SECTION}.{field}: got {value!r}; allowed: {allowed}")
    return v


@dataclass(frozen=True)
class TrajectorySettings:
    """Segment duration T [s] and sample step dt [s] of every quintic; the fraction of the
    limits the limit-respecting (``*_timed``) sequences may use."""

    T: float
    dt: float
    margin: float = 0.95
    torque: TorqueSettings = TorqueSettings()


@dataclass(frozen=True)
class Limits:
    """Joint speed [rad/s] and acceleration [rad/s^2] limits per joint, tool speed [m/s]."""

    qd_max: np.ndarray
    qdd_max: np.ndarray
    v_tool_max: float


def trajectory_settings(c: Mapping[str, Any]) -> TrajectorySettings:
    """From ``apple_pick.trajectory``; T and dt finite and > 0, dt <= T."""
    T = _finite(c["segment_duration_s"], "trajectory.segment_duration_s", 0.0, unit="s")
    dt = _finite(c["dt_s"], "trajectory.dt_s", 0.0, unit="s")
    if dt > T:
        raise ValueError(f"config {SECTION}.trajectory.dt_s: {dt} s is longer than segment_duration_s {T} s")
    margin = _finite(c.get("limit_margin", 0.95), "trajectory.limit_margin", 0.0)
    if margin > 1:
        raise ValueError(f"config {SECTION}.trajectory.limit_margin: got {margin}; allowed: (0, 1]")
    return TrajectorySettings(T, dt, margin, torque_settings(c.get("torque_limits"), f"{SECTION}.trajectory.torque_limits"))


def limits(c: Mapping[str, Any]) -> Limits:
    """From ``apple_pick.limits``; every limit finite and > 0."""
    qd = np.array([_finite(v, f"limits.max_joint_speed_rad_s[{i}]", 0.0) for i, v in
                   enumerate(c["max_joint_speed_rad_s"])])
    qdd = np.array([_finite(v, f"limits.max_joint_accel_rad_s2[{i}]", 0.0) for i, v in
                    enumerate(c["max_joint_accel_rad_s2"])])
    return Limits(qd, qdd, _finite(c["max_tool_speed_m_s"], "limits.max_tool_speed_m_s", 0.0, unit="m/s"))


def hypotheses(c: Mapping[str, Any]) -> list[Hypothesis]:
    """Workspace extent hypotheses; joint numbers in the config are 1-based."""
    out = []
    for k, h in enumerate(c["hypotheses"]):
        lims = {}
        for j, (lo, hi) in (h.get("joint_limits_deg") or {}).items():
            where = f"workspace.hypotheses[{k}].joint_limits_deg.{j}"
            lo, hi = _finite(lo, where), _finite(hi, where)
            if lo >= hi:
                raise ValueError(f"config {SECTION}.{where}: lower {lo} must be < upper {hi} (deg)")
            lims[int(j) - 1] = (lo, hi)
        tool = _finite(h.get("tool_length_m", 0.0), f"workspace.hypotheses[{k}].tool_length_m", 0.0, strict=False)
        out.append(Hypothesis(str(h["name"]), lims, tool))
    return out


def dexterous_settings(c: Mapping[str, Any]) -> tuple[float, float, int, int]:
    """(grid step [m], cone half-angle [rad], ring size, k) with k <= 1 + ring size."""
    step = _finite(c["grid_step_m"], "dexterous.grid_step_m", 0.0, unit="m")
    half = math.radians(_finite(c["cone_half_angle_deg"], "dexterous.cone_half_angle_deg", 0.0, strict=False))
    n_ring, k = int(c["n_ring"]), int(c["min_directions"])
    if k > 1 + n_ring:
        raise ValueError(f"config {SECTION}.dexterous.min_directions: {k} > the {1 + n_ring} directions "
                         f"(1 + n_ring); allowed: 1..{1 + n_ring}")
    return step, half, n_ring, k


def section_with_defaults(section: Mapping[str, Any] | None = None) -> dict:
    """A copy of ``apple_pick`` validated against its schema with the defaults filled.

    The workflow's Snakefile does the same; scripts get the filled section from it,
    tests and notebooks from here.
    """
    import copy

    from snakemake.utils import validate

    from pipeline.core.config import SCHEMA

    out = copy.deepcopy(dict(section or {}))
    validate(out, str(SCHEMA.parent / f"{SECTION}.schema.yaml"))
    return out
