"""Picking motions of the designed tomato arm for the FMU check (beyond the paper).

The chosen design of rule tomato_harvest_optimise (optimum.json) picks a seeded sample of
bunches of the task space (poses.parquet), one trajectory per bunch. Each picking pose is
solved by the batched IK engine with the tool free to turn about its y axis within the
acceptable band of Eq. 15 (60-120 deg between tool Z and peduncle), seeded from the
previous posture so that consecutive postures stay close. The peduncle-cutting
end-effector approaches along its Z axis (Section 2.1.3: the shears close about the
peduncle in the tool's X-Y plane): the pre-approach pose is the solved picking pose moved
``pre_approach_m`` back along tool Z, solved as a full pose seeded from the picking
posture. A peduncle whose picking or pre-approach pose has no IK solution is skipped and
recorded. Trajectory: home -> (pre-approach -> pick -> pre-approach) per peduncle, every
segment a jtraj quintic with limit-keeping timing.

Among the plant (``motions.collision``, beyond the paper): each bunch's main stem is a capsule
through its crossing point; a pick whose posture collides with it (arm file collision block)
gets further IK starts, every straight segment entering it is planned around it (native OMPL,
:mod:`pipeline.toolkit.planning`), and each trajectory carries its stem to the FMU checks.
"""
from __future__ import annotations

import logging
import time
from typing import Any, Mapping

import numpy as np
import pandas as pd

from casadi_models.arm_files import load_arm
from casadi_models.ik import AxisFreeTarget, IKOptions, PoseTarget, solve_ik
from casadi_models.kinematics import Kinematics, kinematics
from pipeline.toolkit.collision import Scene, arm_robot_model, clearances, scene_from
from pipeline.toolkit.planning import collision_block, plan_settings, planned_waypoints
from pipeline.toolkit.sampling import rng_from
from pipeline.toolkit.motion import (Motion, Waypoint, approach_and_back, backed_off, build_manifest, inside_limits,
                                     motion_settings, segment_durations)

from .settings import Picking, settings
from .task_space import poses

log = logging.getLogger("pipeline.tomato_harvest")
STUDY = "tomato_harvest"
Y_AXIS = (0.0, 1.0, 0.0)  # Eq. 2: the acceptable postures turn about the tool y axis


def design_from_optimum(optimum: Mapping[str, Any], arm) -> dict[str, float]:
    """The chosen design of an optimum.json (mm) as {design variable: value [m]}."""
    return {k: float(optimum["chosen"][k]) * 1e-3 for k in arm.design_names}


def _ik(pk: Picking, restarts: int) -> IKOptions:
    return IKOptions(tol_pos_m=pk.tol_pos_m, tol_rot_rad=pk.tol_rot_rad, max_iter=pk.max_iter, restarts=restarts)


def solve_pick(kin: Kinematics, T: np.ndarray, p: np.ndarray, q_prev: np.ndarray, pk: Picking, offset: float,
               seed: int, restarts: int = 20) -> tuple[np.ndarray, np.ndarray] | None:
    """(pick posture, pre-approach posture) of ideal picking pose ``T`` (4, 4) [m], or None.

    The pick allows |eps| <= the acceptable half-width about tool y; the pre-approach is the
    solved pick pose moved ``offset`` [m] back along tool Z (full pose).
    """
    hw = pk.half_width
    r = solve_ik(kin, AxisFreeTarget(T[None], Y_AXIS, -hw, hw), p=p, q0=q_prev, seed=seed, options=_ik(pk, restarts))
    if not r.success[0]:
        return None
    q = r.q[0]
    Tpre = backed_off(kin.fk(q, p), offset)
    r2 = solve_ik(kin, PoseTarget(Tpre[None]), p=p, q0=q, seed=seed, options=_ik(pk, restarts))
    return (q, r2.q[0]) if r2.success[0] else None


def free_pick(kin: Kinematics, T: np.ndarray, p: np.ndarray, q_prev: np.ndarray, pk: Picking, offset: float,
              seed: int, free, tries: int) -> tuple[tuple[np.ndarray, np.ndarray] | None, bool]:
    """:func:`solve_pick`, then, while its pick or pre-approach posture collides (``free(Q)`` False),
    up to ``tries`` further seeded random starts without restarts. Returns the postures (the
    first solution if none is free) and whether they are free."""
    got = solve_pick(kin, T, p, q_prev, pk, offset, seed)
    if got is None or free is None or free(np.stack(got)):
        return got, got is not None
    lo, hi = kin.arm.joint_limits(p)
    rng = np.random.default_rng([seed, 0xC0111DE])
    for _ in range(tries):
        alt = solve_pick(kin, T, p, rng.uniform(lo, hi), pk, offset, seed, restarts=0)
        if alt is not None and free(np.stack(alt)):
            return alt, True
    return got, False


def bunch_waypoints(kin: Kinematics, T: np.ndarray, rows: np.ndarray, p: np.ndarray, pk: Picking, offset: float,
                    home: np.ndarray, seed: int, want: int, free=None, tries: int = 0
                    ) -> tuple[list[Waypoint], list[int], list[int]]:
    """Waypoints through up to ``want`` of the poses ``T[rows]`` (in the given order); with a
    collision test ``free`` (postures (k, n) -> bool) a colliding pick gets ``tries`` further starts.

    Returns the waypoints (home first), the picked rows and the skipped rows.
    """
    wps, picked, skipped, q_prev = [Waypoint("H", home)], [], [], home
    for i in rows:
        if len(picked) == want:
            break
        got, _ = free_pick(kin, T[i], p, q_prev, pk, offset, seed, free, tries)
        if got is None:
            skipped.append(int(i))
            continue
        q, q_pre = got
        wps += approach_and_back(f"P{i}", q_pre, q, info={"pose_row": int(i)})
        picked.append(int(i))
        q_prev = q_pre
    return wps, picked, skipped


def motions_study(section: Mapping[str, Any], seed: int, table: pd.DataFrame,
                  optimum: Mapping[str, Any]) -> tuple[dict, dict]:
    """Manifest and trajectory tables of the chosen design picking ``motions.n_bunches`` bunches."""
    t0 = time.perf_counter()
    c = section["motions"]
    ms = motion_settings(c, f"{STUDY}.motions")
    pk = settings(section).picking
    arm, kin = load_arm(section["arm"]), kinematics(section["arm"])
    design = design_from_optimum(optimum, arm)
    p = arm.design_vector(design)
    lim = ms.limits(arm)
    home = np.zeros(arm.n)  # the arm's zero posture (Table 2 offsets): an assumption, no rest posture is given
    T, model = poses(table), table["model"].to_numpy()
    rng = rng_from(seed, STUDY, "motions")
    s_ik = int(rng_from(seed, STUDY, "motions_ik").integers(2**31))
    motions, bunches, collisions = [], [], {}
    col = c["collision"]
    robot = arm_robot_model(kin, p=p)   # the poses are in the base frame
    s_plan = int(rng_from(seed, STUDY, "motions_plan").integers(2**31))
    for m in rng.permutation(np.unique(model)):
        if len(motions) == c["n_bunches"]:
            break
        rows = rng.permutation(np.flatnonzero(model == m))
        scene = bunch_scene(table, int(m), col) if col["use"] else None
        free = None if scene is None else (lambda Q, scene=scene: bool(np.all(clearances(robot, scene, Q, p)["min"] >= 0)))
        wps, picked, skipped = bunch_waypoints(kin, T, rows, p, pk, ms.pre_approach, home, s_ik, c["picks_per_bunch"],
                                               free, int(col["tries"]))
        if not picked:
            bunches.append({"model": int(m), "picked_rows": [], "skipped_rows": skipped, "trajectory": None})
            continue
        name = f"bunch_{len(motions)}"
        wps = inside_limits(wps, *arm.joint_limits(p))
        planning = None
        if scene is not None:
            wps, planning = planned_waypoints(robot, scene, wps, p, plan_settings(col), s_plan + len(motions))
            wps = inside_limits(wps, *arm.joint_limits(p))
            collisions[name] = collision_block(robot, scene)
        Q = np.stack([w.q for w in wps])
        dur = segment_durations(Q, ms.T_min, ms.dt, lim, kin, p, torque=ms.torque_timing(arm, p))
        motions.append(Motion(name, f"bunch model {int(m)}: home, then {len(picked)} peduncles (pre-approach "
                              f"{ms.pre_approach:g} m back along tool Z, pick, back)", tuple(wps), dur))
        bunches.append({"model": int(m), "picked_rows": picked, "skipped_rows": skipped, "trajectory": name,
                        "planning": planning})
        log.info("%s (model %d): %d picked, %d skipped, %.2f s", name, m, len(picked), len(skipped), motions[-1].duration)
    if len(motions) < c["n_bunches"]:
        raise ValueError(f"config {STUDY}.motions.n_bunches: only {len(motions)} of the {len(np.unique(model))} "
                         f"bunches have a reachable peduncle at the chosen design; allowed: <= {len(motions)}")
    picked = np.array([i for b in bunches for i in b["picked_rows"]])
    ev = [w for mo in motions for w in mo.waypoints if w.event]
    F = kin.fk(np.stack([w.q for w in ev]), p)
    u = table[["u_x", "u_y", "u_z"]].to_numpy()[picked]
    angle = np.degrees(np.arccos(np.clip(np.einsum("ni,ni->n", F[:, :3, 2], u), -1, 1)))
    extra = {"scene": {"design_mm": {k: v * 1e3 for k, v in design.items()}, "home_q": home.tolist(),
                       "bunches": bunches, "pre_approach_m": ms.pre_approach,
                       "max_pick_point_error_m": float(np.linalg.norm(F[:, :3, 3] - T[picked, :3, 3], axis=1).max()),
                       "pick_angle_tool_z_peduncle_deg_range": [float(angle.min()), float(angle.max())],
                       "limits": {"qd_max": lim.qd_max.tolist(), "qdd_max": lim.qdd_max.tolist(),
                                  "v_tool_max_m_s": lim.v_tool_max, "margin": lim.margin}},
             "runtime_s": time.perf_counter() - t0}
    manifest, tables = build_manifest(STUDY, arm.name, design, motions, ms.dt, extra)
    for tr in manifest["trajectories"]:   # each bunch among its own stem (the FMU checks' clearance)
        if tr["name"] in collisions:
            tr["collision"] = collisions[tr["name"]]
    return manifest, tables


def bunch_scene(table: pd.DataFrame, model: int, col: Mapping[str, Any]) -> Scene:
    """The main stem of bunch ``model`` as a capsule through its crossing point A along s (base frame)."""
    row = table[table["model"] == model].iloc[0]
    A = row[["A_x", "A_y", "A_z"]].to_numpy(float)
    s = row[["s_x", "s_y", "s_z"]].to_numpy(float)
    L = float(col["stem_length_m"])
    return scene_from([{"name": "main_stem", "kind": "capsule", "a": A - L * s, "b": A + L * s,
                        "radius": float(col["stem_radius_m"]), "margin": float(col["margin_m"])}])
