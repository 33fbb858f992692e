"""Pruning motions of Prubot from the OMPL paths of Test 1, for the FMU check (beyond the paper).

Rule vine_planning writes every query's path (planning_paths.json, schema
``vine_prune/planning_paths/1``). For one configured
planner, run 0 of Test 1 per side is the phase-1 sequence home -> pre-pruning posture of
cut-point 1 -> ... (each segment planned from the previous pre-pruning posture). Here it is
time-parameterised: a jtraj quintic between consecutive path waypoints, so the joint-space
motion follows exactly the straight joint-space segments the planner checked for collision
(a smooth spline through the waypoints would leave them), with limit-keeping timing. After
each planned segment comes phase 2, the cut: the pre-pruning pose moved
``pre_cut_distance_m`` forward along the tool axis (the evaluation's cut pose), solved as a
full pose seeded from the pre-pruning posture, and back. A side stops at its first unsolved
segment (as Test 1 does); what was left out is recorded.

OMPL's first solutions are not simplified (the planner comparison measures them as found) and
wander; with ``motions.shortcut`` a path keeps only the waypoints it needs: from each kept
waypoint the farthest later one whose straight joint-space segment is collision-free (the same
capsule model, checked every ``planning.resolution_rad`` as OMPL checks motions) is the next.
The shortcut path is a subset of the planned waypoints, so each of its segments is collision-free.
"""
from __future__ import annotations

import logging
import time
from typing import Any, Mapping

import numpy as np

from casadi_models.ik import IKOptions, PoseTarget, solve_ik
from casadi_models.kinematics import Kinematics, kinematics
from pipeline.toolkit.motion import (Motion, Waypoint, approach_and_back, backed_off, build_manifest, inside_limits,
                                     motion_settings, segment_durations)

from .planning import PATHS_SCHEMA, World, build_world

log = logging.getLogger("pipeline.vine_prune")
STUDY = "vine_prune"
SIDES = ("left", "right")


def cut_posture(kin: Kinematics, q_pre: np.ndarray, distance: float, seed: int) -> np.ndarray | None:
    """The posture with the tool ``distance`` [m] further along its axis than at ``q_pre`` (same
    orientation), seeded from ``q_pre``; None if the IK fails."""
    T = backed_off(kin.fk(q_pre), -distance)
    r = solve_ik(kin, PoseTarget(T[None]), q0=q_pre, seed=seed, options=IKOptions(restarts=20))
    return r.q[0] if r.success[0] else None


def segment_free(world: World, a: np.ndarray, b: np.ndarray, resolution: float) -> bool:
    """Whether the straight joint-space segment a -> b is collision-free, checked at interior
    postures at most ``resolution`` [rad] apart (the ends are assumed valid)."""
    n = max(int(np.ceil(np.linalg.norm(b - a) / resolution)), 1)
    s = np.linspace(0.0, 1.0, n + 1)[1:-1]
    return bool(s.size == 0 or world.free(a + s[:, None] * (b - a)).all())


def shortcut(world: World, path: np.ndarray, resolution: float) -> np.ndarray:
    """The waypoints of ``path`` (m, n) kept by the greedy farthest-visible shortcut (first and last kept)."""
    keep, i = [0], 0
    while i < len(path) - 1:
        j = len(path) - 1
        while j > i + 1 and not segment_free(world, path[i], path[j], resolution):
            j -= 1
        keep.append(j)
        i = j
    return path[keep]


def path_length(path: np.ndarray) -> float:
    """Joint-space length [rad] of a path (m, n)."""
    return float(np.linalg.norm(np.diff(path, axis=0), axis=1).sum())


def test1_segments(paths: list[dict], planner: str, side: str, run: int = 0) -> dict[int, np.ndarray]:
    """Solved Test 1 paths of one planner, side and run: cut-point index -> waypoints (m, n) [rad]."""
    return {p["cut_point"]: np.asarray(p["waypoints_rad"], dtype=float) for p in paths
            if p["test"] == 1 and p["planner"] == planner and p["side"] == side and p["run"] == run
            and p["success"]}


def side_waypoints(kin: Kinematics, q_home: np.ndarray, segments: dict[int, np.ndarray], n_goals: int,
                   distance: float, seed: int) -> tuple[list[Waypoint], list[int], str]:
    """Home, then per solved segment its path waypoints and the cut (pre -> cut -> pre).

    Returns the waypoints, the cut-points reached and why the side ended ("" if complete).
    """
    wps, done = [Waypoint("H", q_home)], []
    for k in range(n_goals):
        if k not in segments:
            return wps, done, f"Test 1 segment to cut-point {k} not solved by the planner"
        path = segments[k]
        for j, q in enumerate(path[1:-1], start=1):
            wps.append(Waypoint(f"S{k}.{j}", q))
        q_cut = cut_posture(kin, path[-1], distance, seed)
        if q_cut is None:
            return wps, done, f"cut posture of cut-point {k} has no IK solution"
        wps += approach_and_back(f"C{k}", path[-1], q_cut)
        done.append(k)
    return wps, done, ""


def motions_study(section: Mapping[str, Any], seed: int, planning: Mapping[str, Any],
                  paths: Mapping[str, Any]) -> tuple[dict, dict]:
    """Manifest and trajectory tables of the Test 1 sequences of ``motions.planner`` (one per side).

    ``planning``: planning.json (planners, queries per side); ``paths``: planning_paths.json.
    """
    t0 = time.perf_counter()
    c = section["motions"]
    ms = motion_settings(c, f"{STUDY}.motions")
    planner = c["planner"]
    if planner not in planning["planners"]:
        raise ValueError(f"config {STUDY}.motions.planner: {planner!r} was not run by vine_planning; allowed: "
                         f"{list(planning['planners'])} (planning.planners)")
    if paths.get("schema") != PATHS_SCHEMA:
        raise ValueError(f"planning_paths.json: schema {paths.get('schema')!r}, expected {PATHS_SCHEMA!r}")
    kin = kinematics(section["arm"])
    lim = ms.limits(kin.arm)
    distance = section["evaluation"]["pre_cut_distance_m"]
    q_home = np.asarray(paths["home_posture_rad"], dtype=float)
    world = build_world(section) if c["shortcut"] else None
    resolution = section["planning"]["resolution_rad"]
    motions, sides = [], {}
    for side in SIDES:
        q = planning["queries"].get(side)
        if q is None:
            continue
        planned = test1_segments(paths["paths"], planner, side)
        used = {k: shortcut(world, P, resolution) for k, P in planned.items()} if world is not None else planned
        wps, done, why = side_waypoints(kin, q_home, used, q["n"], distance, seed)
        sides[side] = {"cut_points_reached": done, "n_cut_points": q["n"], "ended": why,
                       "X_world_m": [q["X_m"][k] for k in done], "kinds": [q["kinds"][k] for k in done],
                       "planned_waypoints": [len(planned[k]) for k in done],
                       "used_waypoints": [len(used[k]) for k in done],
                       "planned_path_length_rad": [path_length(planned[k]) for k in done],
                       "used_path_length_rad": [path_length(used[k]) for k in done]}
        if not done:
            log.warning("%s side: no cut-point reached (%s): no trajectory", side, why)
            continue
        wps = inside_limits(wps, *kin.arm.joint_limits())
        Q = np.stack([w.q for w in wps])
        dur = segment_durations(Q, ms.T_min, ms.dt, lim, kin, torque=ms.torque_timing(kin.arm))
        motions.append(Motion(f"test1_{side}", f"{planner} Test 1 run 0, {side} side: {len(done)} of {q['n']} "
                              "cut-points (OMPL path waypoints" + (", shortcut" if world is not None else "") + ", then cut and back)", tuple(wps), dur))
        log.info("test1_%s: %d cut-points, %d waypoints, %.2f s", side, len(done), len(wps), motions[-1].duration)
    if not motions:
        raise ValueError(f"config {STUDY}.motions.planner: {planner} solved no Test 1 segment on either side; "
                         "choose a planner with Test 1 successes (planning_table.csv)")
    extra = {"scene": {"planner": planner, "shortcut": bool(c["shortcut"]), "home_q": q_home.tolist(), "sides": sides,
                       "pre_cut_distance_m": distance,
                       "limits": {"qd_max": lim.qd_max.tolist(), "qdd_max": lim.qdd_max.tolist(),
                                  "v_tool_max_m_s": lim.v_tool_max, "margin": lim.margin}},
             "runtime_s": time.perf_counter() - t0}
    return build_manifest(STUDY, kin.arm.name, {}, motions, ms.dt, extra)
