"""Reach of cut-points from an arm mounted on a wall facing a plant row (first written for
Molaei & Ghatrehsamani 2022, Section 10; used by vine_prune and baselines): the cut pose in
an approach cone, roll free, then the straight segment back to a pre-cut point.

World frame: x along the row, y horizontal from the trunk towards the robot, z up, the
trunk foot at the origin. The shoulder is R from the trunk at height h1; the base is on the
platform wall l1 behind the shoulder with z0 pointing at the row (-y), x0 along +x.
"""
from __future__ import annotations

import logging
import math
from typing import Any, Mapping

import numpy as np

from casadi_models.ik import ConeTarget, IKOptions, solve_ik
from casadi_models.kinematics import kinematics
from pipeline.toolkit.sampling import rng_from, sample_joints

log = logging.getLogger("pipeline.toolkit.row_reach")
KINDS = ("trunk", "head", "cane")  # cut-point kinds of a vine row (the cut_points.csv vocabulary)


def base_pose(R: float, h1: float, l1: float) -> np.ndarray:
    """World pose (4, 4) of the arm base frame: z0 = -y (towards the vine), x0 = +x, origin l1 behind S."""
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2] = (1, 0, 0), (0, 0, 1), (0, -1, 0)
    T[:3, 3] = (0.0, R + l1, h1)
    return T


def to_base(T_base: np.ndarray, X: np.ndarray) -> np.ndarray:
    """World points X (N, 3) [m] in the base frame."""
    return (X - T_base[:3, 3]) @ T_base[:3, :3]


def _path_from(kin, c: Mapping[str, Any], q_cut: np.ndarray, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Follow the straight cut -> pre-cut segment from cut postures q_cut (N, n): (success, fail stage)."""
    T = kin.fk(q_cut)
    ok = np.ones(len(q_cut), dtype=bool)
    stage = np.full(len(q_cut), -1)
    q = q_cut
    for s in range(1, c["path_steps"] + 1):
        Ts = T.copy()
        Ts[:, :3, 3] -= (s / c["path_steps"]) * c["pre_cut_distance_m"] * T[:, :3, 2]
        r = solve_ik(kin, Ts, q0=q, seed=seed + s, options=IKOptions(restarts=0))
        stage[ok & ~r.success] = s
        ok &= r.success
        q = np.where(r.success[:, None], r.q, q)
    return ok, stage


def reach_cut_points(c: Mapping[str, Any], arm_name: str, X_world: np.ndarray, seed: int,
                     rng_keys: tuple[str, ...] = ("vine_prune", "cut_attempts")) -> dict[str, np.ndarray]:
    """Per cut-point success of the pruning motion (Section 10, phases 2-3): the cut pose
    (tool axis within ``approach_cone_deg`` of the horizontal towards the vine, roll free),
    then the straight segment back to the pre-pruning point ``pre_cut_distance_m`` behind
    it along the tool axis, ``path_steps`` poses, each solved from the previous solution.
    A cut-point that fails is retried from up to ``attempts`` - 1 seeded random postures (a
    redundant arm reaches a point in many ways). Collisions are not checked.
    Returns success flags, the stage at which each last failed (0 = cut pose, s = step s
    of the segment, -1 = success) and the attempts used.
    """
    kin = kinematics(arm_name)
    Tb = base_pose(c["R_m"], c["shoulder_height_m"], float(kin.arm.joints[0].d))
    Xb = to_base(Tb, X_world)
    direction = Tb[:3, :3].T @ np.array([0.0, -1.0, 0.0])
    N = len(Xb)
    ok, stage = np.zeros(N, dtype=bool), np.zeros(N, dtype=int)
    used, q_cut = np.zeros(N, dtype=int), np.zeros((N, kin.n))
    rng = rng_from(seed, *rng_keys)
    for k in range(c["attempts"]):
        todo = np.flatnonzero(~ok)
        if todo.size == 0:
            break
        q0 = None if k == 0 else sample_joints(kin.arm, todo.size, rng)
        cone = ConeTarget(Xb[todo], direction, 0.0, math.radians(c["approach_cone_deg"]))
        res = solve_ik(kin, cone, q0=q0, seed=seed + 1000 * k, options=IKOptions(restarts=c["ik_restarts"]))
        path_ok, st = _path_from(kin, c, res.q, seed + 1000 * k)
        good = res.success & path_ok
        ok[todo] = good
        stage[todo] = np.where(res.success, st, 0)
        used[todo] = k + 1
        q_cut[todo] = res.q
        log.info("cut-points: attempt %d, %d of %d reached", k + 1, int(ok.sum()), N)
    return {"success": ok, "fail_stage": stage, "attempts": used, "q_cut": q_cut}
