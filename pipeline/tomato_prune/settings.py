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
    azimuth: tuple[float, float] = (0.0, 2.0 * np.pi)  # azimuth range, upper end excluded


@dataclass(frozen=True)
class CasadiSettings:
    """The posture NLP and the minimax problems (issue 15)."""

    n_cold: int
    sweeps: int
    threads: int
    ipopt_tol: float
    tol_pos: float                # [m]
    minimax_forms: int
    weights: tuple[float, float]
    nlp_points: int = 0           # cut points (first ones) solved by the NLP; 0 = all
    method: str = "sqp"           # posture NLP solver: "sqp" (batched, generated C) or "ipopt"
    ipopt_points: int = 0         # first cut points also solved by IPOPT (and the SQP) for the speed ratio
    minimax_starts: int = 8       # seeded cold starts of the minimax front's posture oracle
    minimax_grid: int = 8         # d1max values of the front
    minimax_bisections: int = 10  # halvings of the d4max (and smallest d1max) search


@dataclass(frozen=True)
class Sensitivity:
    """Task-space readings (name -> TaskSpace) and the settings every row is computed with."""

    variants: Mapping[str, TaskSpace]
    overrides: Mapping[str, Mapping[str, Any]]
    d1_step: float
    d4_step: float
    paper_solver_forms: int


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
    casadi: CasadiSettings | None = None
    sensitivity: Sensitivity | None = None


def _range(c: Mapping[str, Any], key: str, scale: float, where: str) -> tuple[float, float]:
    lo, hi = (float(v) for v in c[key])
    if not lo < hi:
        raise ValueError(f"config {SECTION}.{where}{key}: lower {lo} must be < upper {hi}")
    return lo * scale, hi * scale


def task_space(c: Mapping[str, Any], where: str = "task_space.") -> TaskSpace:
    """From ``tomato_prune.task_space`` (mm, deg in the config); ``where`` prefixes field names."""
    base = float(c["base_height_mm"])
    zg = _range(c, "height_above_ground_mm", 1.0, where)
    if base < 0 or zg[0] <= base:
        raise ValueError(f"config {SECTION}.{where}height_above_ground_mm: the pruning band {zg} mm must lie "
                         f"above base_height_mm = {base} mm >= 0 (the arm looks upward)")
    row, band = float(c["row_distance_mm"]), float(c["stem_band_mm"])
    if not 0 <= band < row:
        raise ValueError(f"config {SECTION}.{where}stem_band_mm: {band} mm must be >= 0 and < row_distance_mm "
                         f"{row} mm")
    opening = _range(c, "opening_deg", DEG, where)
    if opening[0] < 0 or opening[1] > np.pi:
        raise ValueError(f"config {SECTION}.{where}opening_deg: {c['opening_deg']} must lie in [0, 180] deg")
    az = _range(c, "azimuth_deg", DEG, where) if "azimuth_deg" in c else (0.0, 2.0 * np.pi)
    if az[1] - az[0] > 2.0 * np.pi + 1e-12:
        raise ValueError(f"config {SECTION}.{where}azimuth_deg: {c['azimuth_deg']} spans more than 360 deg")
    for key in ("n_points", "n_opening", "n_azimuth"):
        if int(c[key]) < 1:
            raise ValueError(f"config {SECTION}.{where}{key}: {c[key]} must be >= 1")
    return TaskSpace(
        n_points=int(c["n_points"]), x=((row - band) * MM, (row + band) * MM),
        y=_range(c, "row_span_mm", MM, where), z=((zg[0] - base) * MM, (zg[1] - base) * MM),
        opening=opening, n_opening=int(c["n_opening"]), n_azimuth=int(c["n_azimuth"]), azimuth=az)


def casadi_settings(c: Mapping[str, Any]) -> CasadiSettings:
    """From ``tomato_prune.casadi``."""
    w = tuple(float(x) for x in c["minimax_weights"])
    if len(w) != 2 or min(w) <= 0:
        raise ValueError(f"config {SECTION}.casadi.minimax_weights: {c['minimax_weights']} must be two positive numbers")
    return CasadiSettings(n_cold=int(c["n_cold_starts"]), sweeps=int(c["sweeps"]), threads=int(c["threads"]),
                          ipopt_tol=float(c["ipopt_tol"]), tol_pos=float(c["tol_pos_mm"]) * MM,
                          minimax_forms=int(c["minimax_forms"]), weights=w, nlp_points=int(c["nlp_points"]),
                          method=str(c.get("method", "sqp")), ipopt_points=int(c.get("ipopt_points", 0)),
                          minimax_starts=int(c.get("minimax_starts", 8)), minimax_grid=int(c.get("minimax_grid", 8)),
                          minimax_bisections=int(c.get("minimax_bisections", 10)))


def sensitivity_settings(c: Mapping[str, Any], task: Mapping[str, Any]) -> Sensitivity:
    """From ``tomato_prune.sensitivity``; each variant is ``task`` with its overrides, checked like it."""
    variants = c.get("variants") or {}
    if not variants:
        raise ValueError(f"config {SECTION}.sensitivity.variants: at least one variant (e.g. default: {{}})")
    out = {}
    for name, over in variants.items():
        unknown = sorted(set(over) - set(task) - {"azimuth_deg"})
        if unknown or "n_points" in over:
            bad = unknown[0] if unknown else "n_points"
            raise ValueError(f"config {SECTION}.sensitivity.variants.{name}.{bad}: not a task_space reading; "
                             f"allowed: {sorted(set(task) - {'n_points'})}")
        merged = {**task, **over, "n_points": int(c["n_points"])}
        out[name] = task_space(merged, f"sensitivity.variants.{name}.")
    return Sensitivity(out, {k: dict(v) for k, v in variants.items()}, float(c["d1_step_mm"]) * MM,
                       float(c["d4_step_mm"]) * MM, int(c["paper_solver_forms"]))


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
    if "casadi" in c:
        cs, n_pts = c["casadi"], int(c["task_space"]["n_points"])
        nlp_pts = int(cs.get("nlp_points", 0)) or n_pts
        if int(cs.get("ipopt_points", 0)) > nlp_pts:
            raise ValueError(f"config {SECTION}.casadi.ipopt_points: {cs['ipopt_points']} must be at most the cut points "
                             f"the NLP solves ({nlp_pts}: casadi.nlp_points, 0 = task_space.n_points)")
    return Settings(
        arm=str(c["arm"]), task=task_space(c["task_space"]), alpha_band=band, d1_step=float(p["d1_step_mm"]) * MM,
        d4_step=float(p["d4_step_mm"]) * MM, iterations=int(p["golden_iterations"]), paper=paper,
        loss_pct=float(o["reachability_loss_pct"]), baseline_forms=int(b["n_forms"]),
        baseline_penalty=float(b["penalty"]),
        sweep_d1=(bounds[0][0], bounds[1][0]), sweep_d4=(bounds[0][1], bounds[1][1]),
        casadi=casadi_settings(c["casadi"]) if "casadi" in c else None,
        sensitivity=sensitivity_settings(c["sensitivity"], c["task_space"]) if "sensitivity" in c else None)
