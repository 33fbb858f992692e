"""Pruning motions of the PRRPR arm for the FMU check (beyond the paper, which stops at IK).

A seeded sample of reachable branch forms (cut point D, direction l) is pruned with the
posture-optimal IK solutions of rule tomato_prune_posture at the paper's design. The PRRPR
tool axis z5 is the telescope axis (:mod:`pipeline.tomato_prune.geometry`), so the approach
along the tool axis is a pure telescope stroke: the pre-approach posture is the cut posture
with d4 shortened by the pre-approach offset (not below 0). Each trajectory runs
home -> (pre-approach -> cut -> pre-approach) per branch, branches in order of slide
position d1 (along the row); every segment is a jtraj quintic with limit-keeping timing.

Among the branches (``motions.collision``, beyond the paper): each form's branch is a capsule
from D back towards the main stem; only forms whose cut and pre-approach postures keep the
margin from their own branch are sampled (the share is reported), each trajectory's branches
are its scene, segments entering one are planned around it (native OMPL,
:mod:`pipeline.toolkit.planning`), and the FMU checks get the scene per trajectory.
"""
from __future__ import annotations

import logging
import time
from typing import Any, Mapping

import numpy as np

from casadi_models.arm_files import load_arm
from casadi_models.kinematics import kinematics
from pipeline.toolkit.collision import (RobotModel, arm_robot_model, clearances, empty_scene, own_capsule_clearances,
                                        scene_from)
from pipeline.toolkit.planning import collision_block, plan_settings, planned_waypoints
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


def sample_free_groups(robot, Q: np.ndarray, G: np.ndarray, p: np.ndarray, pool_mask: np.ndarray, n_traj: int,
                       per_traj: int, offset: float, rng: np.random.Generator) -> list[np.ndarray]:
    """Like :func:`sample_branches` on the forms of ``pool_mask``, but the branches of one trajectory
    are one plant: a form joins a group only if its cut and pre-approach postures keep the margin
    from every branch of the group and theirs from its branch (seeded order, groups filled in turn)."""
    pool = np.flatnonzero(pool_mask)
    if pool.size < n_traj:
        raise ValueError(f"config tomato_prune.motions.n_trajectories: {n_traj} trajectories need at least as many "
                         f"collision-free reachable branch forms, there are {pool.size}; allowed: <= {pool.size}")
    order = rng.permutation(pool)
    postures = {int(i): np.stack([Q[i], pre_approach(Q[i], offset)]) for i in order}

    def clear(i: int, j: int) -> bool:   # form i's postures against form j's branch
        return bool(own_capsule_clearances(robot, postures[i], np.repeat(G[j:j + 1], 2, axis=0), p).min() >= 0)

    groups, used = [], set()
    for _ in range(n_traj):
        g: list[int] = []
        for i in order:
            if len(g) == per_traj:
                break
            i = int(i)
            if i in used or not all(clear(i, j) and clear(j, i) for j in g):
                continue
            g.append(i)
            used.add(i)
        groups.append(np.array(g, dtype=int))
    return groups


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
    col = c["collision"]
    robot = arm_robot_model(kin, p=p)   # the task space is in the base frame
    G = branch_capsules(P, L, col)
    free = np.ones(len(Q), bool)
    if col["use"]:
        free = free_forms(robot, Q, G, p, posture["reachable"], ms.pre_approach)
    if col["use"]:
        groups = sample_free_groups(robot, Q, G, p, posture["reachable"] & free, c["n_trajectories"],
                                    c["branches_per_trajectory"], ms.pre_approach, rng_from(seed, STUDY, "motions"))
    else:
        groups = sample_branches(posture["reachable"], c["n_trajectories"], c["branches_per_trajectory"],
                                 rng_from(seed, STUDY, "motions"))
    motions, branches, collisions, planning = [], [], {}, {}
    s_plan = int(rng_from(seed, STUDY, "motions_plan").integers(2**31))
    for k, idx in enumerate(groups):
        wps = inside_limits(prune_waypoints(idx, Q, ms.pre_approach), *arm.joint_limits(p))
        if col["use"]:
            scene = scene_from([{"name": f"branch {int(i)}", "kind": "capsule", "a": G[i, 0:3], "b": G[i, 3:6],
                                 "radius": G[i, 6], "margin": G[i, 7]} for i in idx])
            wps, planning[f"prune_{k}"] = planned_waypoints(robot, scene, wps, p, plan_settings(col), s_plan + k)
            wps = inside_limits(wps, *arm.joint_limits(p))
            collisions[f"prune_{k}"] = collision_block(robot, scene)
        Qw = np.stack([w.q for w in wps])
        T = segment_durations(Qw, ms.T_min, ms.dt, lim, kin, p, torque=ms.torque_timing(arm, p))
        motions.append(Motion(f"prune_{k}", f"home, then {idx.size} seeded reachable branches in slide order "
                              "(pre-approach, cut along the telescope axis, back)", tuple(wps), T))
        log.info("prune_%d: %d branches, %.2f s", k, idx.size, motions[-1].duration)
        for i in idx:
            branches.append({"trajectory": f"prune_{k}", "form": int(i), "D_m": P[i].tolist(), "l": L[i].tolist()})
    cut = np.array([b["form"] for b in branches])
    fk_err = np.linalg.norm(kin.fk(Q[cut], p)[:, :3, 3] - P[cut], axis=1)
    reach = posture["reachable"]
    extra = {"scene": {"design_m": list(design_m), "home_q": HOME.tolist(), "branches": branches,
                       "collision": {"use": col["use"], "reachable_forms": int(reach.sum()),
                                     "collision_free_forms": int((reach & free).sum()),
                                     "collision_free_share": float((reach & free).sum() / max(int(reach.sum()), 1)),
                                     "planning": planning},
                       "pre_approach_m": ms.pre_approach, "max_cut_point_fk_error_m": float(fk_err.max()),
                       "limits": {"qd_max": lim.qd_max.tolist(), "qdd_max": lim.qdd_max.tolist(),
                                  "v_tool_max_m_s": lim.v_tool_max, "margin": lim.margin}},
             "runtime_s": time.perf_counter() - t0}
    manifest, tables = build_manifest(STUDY, arm.name, {"d1max": design_m[0], "d4max": design_m[1]}, motions, ms.dt,
                                      extra)
    for tr in manifest["trajectories"]:   # each trajectory among its branches (the FMU checks' clearance)
        if tr["name"] in collisions:
            tr["collision"] = collisions[tr["name"]]
    return manifest, tables


def branch_capsules(P: np.ndarray, L: np.ndarray, col: Mapping[str, Any]) -> np.ndarray:
    """(N, 9) the branch of every form: from the cut point D back along -l by ``branch_length_m``
    ([a, b, radius, margin, present], :func:`pipeline.toolkit.collision.own_capsule_clearances`)."""
    G = np.zeros((len(P), 9))
    G[:, 0:3], G[:, 3:6] = P - float(col["branch_length_m"]) * L, P
    G[:, 6], G[:, 7], G[:, 8] = float(col["branch_radius_m"]), float(col["margin_m"]), 1.0
    return G


def free_forms(robot: RobotModel, Q: np.ndarray, G: np.ndarray, p: np.ndarray, reachable: np.ndarray,
               offset: float) -> np.ndarray:
    """(N,) True where a reachable form's cut and pre-approach postures keep the margin from its
    own branch (and the arm's links from each other)."""
    out = np.zeros(len(Q), bool)
    rows = np.flatnonzero(reachable)
    if rows.size == 0:
        return out
    pre = np.stack([pre_approach(Q[i], offset) for i in rows])
    ok = np.ones(rows.size, bool)
    for X in (Q[rows], pre):
        own = own_capsule_clearances(robot, X, G[rows], p).min(axis=1)
        ok &= np.minimum(own, clearances(robot, empty_scene(), X, p)["self"]) >= 0
    out[rows] = ok
    return out
