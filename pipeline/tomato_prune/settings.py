"""The validated config section ``tomato_prune`` as frozen settings in SI units (m, rad).

The JSON schema (config/schema/tomato_prune.schema.yaml) checks types and ranges; the
cross-field checks here raise ValueError naming ``tomato_prune.<field>`` and what is allowed.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

SECTION = "tomato_prune"
MM, DEG = 1e-3, np.pi / 180.0


@dataclass(frozen=True)
class TaskSpace:
    """Target pruning space in the arm base frame [m] and the branch direction set [rad]."""

    n_points: int
    x: tuple[float, float]       # across the row (stem line +- band)
    y: tuple[float, float]       # along the row
    z: tuple[float, float]       # height above the arm base
    opening: tuple[float, float]  # branch opening angle from the upright main stem
    n_opening: int
    n_azimuth: int


@dataclass(frozen=True)
class Settings:
    """Everything the study needs, SI units."""

    arm: str
    task: TaskSpace
    alpha_band: tuple[float, float]
    d1_step: float
    d4_step: float
    iterations: int
    paper: Mapping[str, float]
    loss_pct: float
    baseline_forms: int
    baseline_penalty: float
    sweep_d1: tuple[float, float]
    sweep_d4: tuple[float, float]


def _range(c: Mapping[str, Any], key: str, scale: float, where: str) -> tuple[float, float]:
    lo, hi = (float(v) for v in c[key])
    if not lo < hi:
        raise ValueError(f"config {SECTION}.{where}{key}: lower {lo} must be < upper {hi}")
    return lo * scale, hi * scale


def task_space(c: Mapping[str, Any]) -> TaskSpace:
    """From ``tomato_prune.task_space`` (mm, deg in the config)."""
    base = float(c["base_height_mm"])
    zg = _range(c, "height_above_ground_mm", 1.0, "task_space.")
    if zg[0] <= base:
        raise ValueError(f"config {SECTION}.task_space.height_above_ground_mm: the pruning band {zg} mm must lie "
                         f"above base_height_mm = {base} mm (the arm looks upward)")
    row, band = float(c["row_distance_mm"]), float(c["stem_band_mm"])
    if band >= row:
        raise ValueError(f"config {SECTION}.task_space.stem_band_mm: {band} mm must be < row_distance_mm {row} mm")
    return TaskSpace(
        n_points=int(c["n_points"]), x=((row - band) * MM, (row + band) * MM),
        y=_range(c, "row_span_mm", MM, "task_space."), z=((zg[0] - base) * MM, (zg[1] - base) * MM),
        opening=_range(c, "opening_deg", DEG, "task_space."), n_opening=int(c["n_opening"]),
        n_azimuth=int(c["n_azimuth"]))


def settings(c: Mapping[str, Any], bounds: tuple[np.ndarray, np.ndarray]) -> Settings:
    """All settings of the section; ``bounds`` are the arm's (d1max, d4max) design bounds [m]."""
    p, o, b = c["posture"], c["optimisation"], c["baseline"]
    band = _range(p, "alpha_band_deg", DEG, "posture.")
    if band[0] < 0 or band[1] > np.pi:
        raise ValueError(f"config {SECTION}.posture.alpha_band_deg: {p['alpha_band_deg']} must lie in [0, 180] deg")
    paper = {k: float(v) for k, v in c["paper"].items()}
    for key, i in (("d1max_mm", 0), ("d4max_mm", 1)):
        lo, hi = bounds[0][i] / MM, bounds[1][i] / MM
        if not lo <= paper[key] <= hi:
            raise ValueError(f"config {SECTION}.paper.{key}: {paper[key]} mm lies outside the arm's design bounds "
                             f"[{lo:g}, {hi:g}] mm (casadi_models/arms/{c['arm']}.yaml)")
    return Settings(
        arm=str(c["arm"]), task=task_space(c["task_space"]), alpha_band=band, d1_step=float(p["d1_step_mm"]) * MM,
        d4_step=float(p["d4_step_mm"]) * MM, iterations=int(p["golden_iterations"]), paper=paper,
        loss_pct=float(o["reachability_loss_pct"]), baseline_forms=int(b["n_forms"]),
        baseline_penalty=float(b["penalty"]),
        sweep_d1=(bounds[0][0], bounds[1][0]), sweep_d4=(bounds[0][1], bounds[1][1]))
