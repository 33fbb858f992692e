"""tomato_harvest task (Peng et al. 2024): the study's picking poses with the 60-120 deg
free-rotation rule, for commercial 7R arms beside tomato7.

Every arm stands in tomato7's base frame (origin at the base bottom, 653 mm above the
floor, z up, y towards the plants), optionally shifted by the best of a few seeded base
offsets. The poses are moved into the shifted base frame, so the same IK engine call
(:class:`casadi_models.ik.AxisFreeTarget` about the target's y axis) serves every arm.
"""
from __future__ import annotations

import logging
from typing import Any, Mapping

import numpy as np

from casadi_models.kinematics import Kinematics
from pipeline.toolkit.sampling import rng_from
from pipeline.toolkit.reach import PostureFree, Reach, elbow_limit, posture_free, spherical_wrist_filter

log = logging.getLogger("pipeline.baselines")


def shift_base(T: np.ndarray, offset: np.ndarray) -> np.ndarray:
    """Poses T (N, 4, 4) [m] in a base frame translated by ``offset`` (3,) [m]."""
    out = T.copy()
    out[:, :3, 3] -= offset
    return out


def evaluate_banded(kin: Kinematics, T: np.ndarray, spec: PostureFree, seed: int, p: np.ndarray | None = None) -> Reach:
    """Posture-free IK of picking poses ``T`` (N, 4, 4) [m] within widening |eps| bands
    (:func:`pipeline.toolkit.reach.posture_free`, no arm-specific pre-filter); ``p``: design (default p0)."""
    return posture_free(kin, T, p, spec, seed)


def tomato7_eval(kin: Kinematics, T: np.ndarray, d: np.ndarray, spec: PostureFree, seed: int) -> Reach:
    """tomato7 at design (d1, d3, d5, d7) [m] with its spherical-wrist pre-filter (elbow = joint 4),
    the evaluation tomato_harvest uses."""
    p = kin.arm.design_vector(d)
    pre = spherical_wrist_filter(*d, elbow_limit(kin, p, 4))
    return posture_free(kin, T, p, spec, seed, prefilter=pre)


def offset_candidates(c: Mapping[str, Any], rng: np.random.Generator) -> np.ndarray:
    """Base offsets (K, 3) [m]: zero first, then ``n_candidates`` uniform in the config box."""
    box = c["offset_mm"]
    lo = np.array([box[a][0] for a in "xyz"]) * 1e-3
    hi = np.array([box[a][1] for a in "xyz"]) * 1e-3
    return np.vstack([np.zeros(3), rng.uniform(lo, hi, (int(c["n_candidates"]), 3))])


def search_base(kin: Kinematics, T: np.ndarray, pk: PostureFree, c: Mapping[str, Any], seed: int) -> tuple[np.ndarray, list[dict]]:
    """Best base offset [m] by reachability (then smaller sigma) on a seeded pose subset."""
    rng = rng_from(seed, "baselines", "tomato_base", kin.arm.name)
    cand = offset_candidates(c, rng)
    sub = np.sort(rng.choice(len(T), size=min(int(c["n_poses"]), len(T)), replace=False))
    rows = []
    for k, off in enumerate(cand):
        ev = evaluate_banded(kin, shift_base(T[sub], off), pk, seed)
        rows.append({"offset_mm": (off * 1e3).tolist(), "reachability": ev.reachability, "sigma_deg": ev.sigma_deg})
        log.info("%s base offset %d/%d %s mm: reachability %.3f", kin.arm.name, k + 1, len(cand),
                 np.round(off * 1e3, 1).tolist(), ev.reachability)
    best = max(range(len(rows)), key=lambda i: (rows[i]["reachability"], -rows[i]["sigma_deg"]))
    return cand[best], rows


def arm_row(arm: str, design: str, ev: Reach, offset: np.ndarray, regions: np.ndarray) -> dict[str, Any]:
    """One comparison row: reachability [%], sigma (Eq. 11) [deg], solved share [%]."""
    by_region = {int(r): 100 * float(np.mean(ev.reachable[regions == r])) for r in np.unique(regions)}
    return {"task": "tomato_harvest", "arm": arm, "design": design, "base_offset_mm": (offset * 1e3).round(3).tolist(),
            "n_targets": int(len(ev.eps)), "reachability_pct": 100 * ev.reachability, "sigma_deg": ev.sigma_deg,
            "solved_any_angle_pct": 100 * float(np.mean(ev.solved)), "reachability_by_region_pct": by_region}


def tomato7_rows(kin: Kinematics, T: np.ndarray, designs: Mapping[str, np.ndarray], pk: PostureFree, seed: int,
                 regions: np.ndarray) -> list[dict[str, Any]]:
    """tomato7 at each named design (d1, d3, d5, d7) [m], by the study's own evaluation."""
    rows = []
    for name, d in designs.items():
        ev = tomato7_eval(kin, T, d, pk, seed)
        rows.append(arm_row("tomato7", name, ev, np.zeros(3), regions))
        log.info("tomato7 %s: reachability %.2f %%", name, rows[-1]["reachability_pct"])
    return rows
