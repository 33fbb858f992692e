"""Pruning motions of the PRRPR arm for the FMU check (beyond the paper, which stops at IK).

A seeded sample of reachable branch forms (cut point D, direction l) is pruned with the
posture-optimal IK solutions of rule tomato_prune_posture at the paper's design. The PRRPR
tool axis z5 is the telescope axis (:mod:`pipeline.tomato_prune.geometry`), so the approach
along the tool axis is a pure telescope stroke: the pre-approach posture is the cut posture
with d4 shortened by the pre-approach offset (not below 0). Each trajectory runs
home -> (pre-approach -> cut -> pre-approach) per branch, branches in order of slide
position d1 (along the row); every segment is a jtraj quintic with limit-keeping timing.
"""
from __future__ import annotations

import logging
import time
from typing import Any, Mapping

import numpy as np

from casadi_models.arm_files import load_arm
from casadi_models.kinematics import kinematics
from pipeline.toolkit.sampling import rng_from
from pipeline.toolkit.motion import (Motion, MotionSettings, Waypoint, approach_and_back, build_manifest,
                                     inside_limits, motion_settings, segment_durations)

from .settings import DEG

log = logging.getLogger(__name__)
STUDY = "tomato_prune"
# Home: slide at the row start, waist 0, telescope near vertical and retracted, shear plane
# across the row (theta5 = 90 deg). Assumption: the paper gives no rest posture. The home and
# the pre-approach stay D4_FLOOR / 5 deg inside the lower limits (d1, theta3, d4 >= 0), so that
# a servo lag of a few micrometres never reads as a joint-range violation in the FMU check.
D4_FLOOR = 0.01  # [m]
HOME = np.array([D4_FLOOR, 0.0, 5.0 * DEG, D4_FLOOR, 90.0 * DEG])


def sample_branches(reachable: np.ndarray, n_traj: int, per_traj: int, rng: np.random.Generator) -> list[np.ndarray]:
    """``n_traj`` groups of ``per_traj`` distinct reachable form indices (smaller groups if fewer are reachable)."""
    pool = np.flatnonzero(reachable)
    if pool.size < n_traj:
        raise ValueError(f"config tomato_prune.motions.n_trajectories: {n_traj} trajectories need at least as many "
                         f"reachable branch forms, the posture IK has {pool.size}; allowed: <= {pool.size}")
    pick = rng.choice(pool, size=min(n_traj * per_traj, pool.size), replace=False)
    return np.array_split(pick, n_traj)


def pre_approach(q: np.ndarray, offset: float) -> np.ndarray:
    """The cut posture with the telescope d4 (joint 4) shortened by ``offset`` [m], not below
    :data:`D4_FLOOR` (nor below the cut posture's own d4)."""
    out = np.array(q, dtype=float)
    out[3] = max(out[3] - offset, min(out[3], D4_FLOOR))
    return out


def prune_waypoints(idx: np.ndarray, Q: np.ndarray, offset: float) -> list[Waypoint]:
    """Home, then per branch (in slide order) pre-approach, cut (event), pre-approach."""
    wps = [Waypoint("H", HOME)]
    for i in sorted(idx.tolist(), key=lambda i: Q[i, 0]):
        wps += approach_and_back(f"C{i}", pre_approach(Q[i], offset), Q[i], info={"form": int(i)})
    return wps


def motions_study(section: Mapping[str, Any], task: Mapping[str, np.ndarray], posture: Mapping[str, np.ndarray],
                  design_m: tuple[float, float], seed: int) -> tuple[dict, dict]:
    """Manifest and trajectory tables of the pruning motions.

    ``task``: task_space.npz (points, directions); ``posture``: posture.npz (q, reachable);
    ``design_m``: the (d1max, d4max) [m] the postures were solved for.
    """
    t0 = time.perf_counter()
    c = section["motions"]
    ms: MotionSettings = motion_settings(c, f"{STUDY}.motions")
    arm, kin = load_arm(section["arm"]), kinematics(section["arm"])
    p = arm.design_vector({"d1max": design_m[0], "d4max": design_m[1]})
    lim = ms.limits(arm)
    Q, P, L = posture["q"], np.repeat(task["points"], len(task["directions"]), axis=0), np.tile(task["directions"], (len(task["points"]), 1))
    groups = sample_branches(posture["reachable"], c["n_trajectories"], c["branches_per_trajectory"],
                             rng_from(seed, STUDY, "motions"))
    motions, branches = [], []
    for k, idx in enumerate(groups):
        wps = inside_limits(prune_waypoints(idx, Q, ms.pre_approach), *arm.joint_limits(p))
        Qw = np.stack([w.q for w in wps])
        T = segment_durations(Qw, ms.T_min, ms.dt, lim, kin, p, torque=ms.torque_timing(arm, p))
        motions.append(Motion(f"prune_{k}", f"home, then {idx.size} seeded reachable branches in slide order "
                              "(pre-approach, cut along the telescope axis, back)", tuple(wps), T))
        log.info("prune_%d: %d branches, %.2f s", k, idx.size, motions[-1].duration)
        for i in idx:
            branches.append({"trajectory": f"prune_{k}", "form": int(i), "D_m": P[i].tolist(), "l": L[i].tolist()})
    cut = np.array([b["form"] for b in branches])
    fk_err = np.linalg.norm(kin.fk(Q[cut], p)[:, :3, 3] - P[cut], axis=1)
    extra = {"scene": {"design_m": list(design_m), "home_q": HOME.tolist(), "branches": branches,
                       "pre_approach_m": ms.pre_approach, "max_cut_point_fk_error_m": float(fk_err.max()),
                       "limits": {"qd_max": lim.qd_max.tolist(), "qdd_max": lim.qdd_max.tolist(),
                                  "v_tool_max_m_s": lim.v_tool_max, "margin": lim.margin}},
             "runtime_s": time.perf_counter() - t0}
    return build_manifest(STUDY, arm.name, {"d1max": design_m[0], "d4max": design_m[1]}, motions, ms.dt, extra)
