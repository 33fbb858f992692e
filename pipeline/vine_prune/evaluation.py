"""Evaluation of the chosen Prubot (Molaei & Ghatrehsamani 2022, Section 10): Monte Carlo
workspace and the kinematic success rate of reaching the cut-points of the vine model.

World frame: x along the row, y horizontal from the trunk towards the robot, z up, the
trunk foot O1 at the origin. The shoulder S is R from the trunk at height h1 (Eq. 2); the
base is on the platform wall l1 behind S with z0 pointing at the vine (-y), x0 along +x.
"""
from __future__ import annotations

import logging
import math
import time
from typing import Any, Mapping

import numpy as np

from casadi_models.kinematics import kinematics
from pipeline.toolkit.sampling import rng_from, sample_joints
from pipeline.toolkit.row_reach import KINDS, base_pose, reach_cut_points, to_base  # noqa: F401

log = logging.getLogger("pipeline.vine_prune")


def cut_points(c: Mapping[str, Any], A: float, B: float, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Seeded cut-points of ``n_vines`` vine models (Figs. 2-3, 12) on the robot's side of the row.

    trunk: suckers on the trunk surface facing the robot, 0.1 m to A - head size above the
    ground; head: in a box of half-size ``head_size_m`` around the vine head at height A;
    cane: the end O2 of a kept cane of length B rising from the head, leaning left/right
    by up to ``cane_lean_deg``. Returns points (N, 3) [m, world] and kind indices (N,).
    """
    n = c["n_vines"]
    k = c["cut_points_per_vine"]
    h, r = c["head_size_m"], c["trunk_radius_m"]
    pts, kind = [], []
    z = rng.uniform(0.1, max(0.1, A - h), (n, k["trunk"]))
    pts.append(np.stack([np.zeros_like(z), np.full_like(z, r), z], -1).reshape(-1, 3)); kind += [0] * z.size
    hb = rng.uniform(-h, h, (n, k["head"], 3))
    pts.append((hb + (0.0, 0.0, A)).reshape(-1, 3)); kind += [1] * (n * k["head"])
    lean = np.radians(rng.uniform(-c["cane_lean_deg"], c["cane_lean_deg"], (n, k["cane"])))
    pts.append(np.stack([B * np.sin(lean), np.zeros_like(lean), A + B * np.cos(lean)], -1).reshape(-1, 3))
    kind += [2] * lean.size
    return np.concatenate(pts), np.array(kind)


def workspace(c: Mapping[str, Any], arm_name: str, seed: int) -> dict[str, np.ndarray]:
    """Monte Carlo tool points (Fig. 10) of ``n_workspace`` seeded postures [m, world]."""
    kin = kinematics(arm_name)
    Q = sample_joints(kin.arm, c["n_workspace"], rng_from(seed, "vine_prune", "workspace"))
    l1 = float(kin.arm.joints[0].d)
    Tb = base_pose(c["R_m"], c["shoulder_height_m"], l1)
    X = kin.positions(Q) @ Tb[:3, :3].T + Tb[:3, 3]
    return {"X": X, "T_base": Tb}


def evaluation_study(section: Mapping[str, Any], seed: int) -> tuple[dict, dict[str, np.ndarray]]:
    """Workspace of prubot7 and the success rate over the seeded vine cut-points."""
    t0 = time.perf_counter()
    c, ts = section["evaluation"], section["task_space"]
    arm = section["arm"]
    ws = workspace(c, arm, seed)
    X, kinds = cut_points(c, ts["A_m"], ts["B_m"], rng_from(seed, "vine_prune", "cut_points"))
    log.info("workspace: %d points; %d cut-points", len(ws["X"]), len(X))
    reach = reach_cut_points(c, arm, X, seed)
    kin = kinematics(arm)
    lo, hi = kin.arm.joint_limits()
    l1, l2 = float(kin.arm.joints[0].d), float(kin.arm.p0[0])
    shoulder = np.array([0.0, c["R_m"], c["shoulder_height_m"]])
    dist = np.linalg.norm(X - shoulder, axis=1)
    per_kind = {k: {"n": int((kinds == i).sum()), "success_pct": 100 * float(reach["success"][kinds == i].mean())
                    if (kinds == i).any() else None} for i, k in enumerate(KINDS)}
    Xw = ws["X"]
    result = {
        "n_workspace": int(len(Xw)),
        "workspace_extent_m": {a: [float(Xw[:, i].min()), float(Xw[:, i].max())] for i, a in enumerate("xyz")},
        "reach_from_shoulder_m": float(np.linalg.norm(Xw - shoulder, axis=1).max()),
        "n_cut_points": int(len(X)), "success_pct": 100 * float(reach["success"].mean()),
        "per_kind": per_kind,
        "mean_attempts": float(reach["attempts"].mean()),
        "first_attempt_success_pct": 100 * float((reach["success"] & (reach["attempts"] == 1)).mean()),
        "fail_stage_counts": {str(s): int((reach["fail_stage"] == s).sum()) for s in np.unique(reach["fail_stage"])},
        "cut_point_distance_from_shoulder_m": [float(dist.min()), float(dist.max())],
        # Section 10's reason for l1: elbow-to-wall distance at the joint-2 limits
        "elbow_wall_clearance_m": l1 + l2 * math.cos(float(hi[1])),
        "link_radius_m": c["link_radius_m"],
        "runtime_s": time.perf_counter() - t0,
    }
    data = {"workspace": Xw, "cut_points": X, "kinds": kinds, "success": reach["success"],
            "T_base": ws["T_base"], "q_cut": reach["q_cut"]}
    return result, data
