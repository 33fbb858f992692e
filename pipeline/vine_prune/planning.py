"""Comparison of single-query sampling-based path planners for Prubot (Molaei & Ghatrehsamani
2022, Section 10-11, Figs. 14-16), with OMPL's own implementations of all eight, in C++
(:mod:`pipeline.toolkit.ompl_native`).

Phase 1 of the pruning motion (start posture -> pre-pruning posture 10 cm before a cut-point
with the shears' approach) is planned in joint space with the toolkit's collision model
(:mod:`pipeline.toolkit.collision`) of the vine row (:mod:`pipeline.vine_prune.collision`).
Test 1: the cut-points of one side are planned one
after the other, each from the previous pre-pruning posture; a run succeeds only if every
segment does. Test 2: every cut-point once from the same start out of the canopy.

Determinism: every query seeds OMPL's RNG from the run seed and the query's key (planner,
test, side, run, cut-point; :func:`query_seed`) before any OMPL object of it exists, and
stops after ``max_checks`` state validity checks or ``max_samples`` sampled states (lazy
planners grow their graph without checking it), or ``time_limit_s`` as a safety cap,
recorded when it fires. So success, checks, planner-graph sizes and the paths repeat
exactly, whatever ran before and however many threads the IK used; only the wall times
(fields ``wall_*``) do not. Planners are ranked by success and validity checks
(:func:`rank`), never by time.

Paths file (``planning_paths.json``, :func:`paths_document`; schema ``vine_prune/planning_paths/1``)::

    {"schema": "vine_prune/planning_paths/1", "arm": "prubot7", "units": "rad",
     "joints": ["q1", ...], "seed": 3, "ompl_version": "1.5.2",
     "home_posture_rad": [...],
     "paths": [{"test": 1|2, "planner": "RRT", "side": "left", "run": 0, "cut_point": 0,
                "kind": "trunk", "query_seed": 123, "success": true,
                "q_start_rad": [...], "q_goal_rad": [...], "cut_point_m": [x, y, z],
                "waypoints_rad": [[...], ...]}, ...]}

``waypoints_rad`` is the planner's first solution (not simplified or time-parameterised),
from ``q_start_rad`` to ``q_goal_rad``; straight joint-space segments between waypoints are
collision-free at ``resolution_rad``. Failed queries have an empty list.
"""
from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from casadi_models.ik import ConeTarget, IKOptions, PoseTarget, solve_ik
from casadi_models.kinematics import Kinematics, kinematics
from pipeline.toolkit.sampling import rng_from, sample_joints

from pipeline.toolkit.collision import RobotModel, Scene, clearance_function, is_free
from pipeline.toolkit.ompl_native import PLANNERS, NativeCheck, native_check, ompl_version, path_length, plan_native

from .collision import prubot_model, vine_scene
from .evaluation import base_pose, cut_points, to_base

log = logging.getLogger("pipeline.vine_prune")
KINDS = ("trunk", "head", "cane")
PATHS_SCHEMA = "vine_prune/planning_paths/1"


@dataclass(frozen=True)
class World:
    """Prubot in front of the vine: kinematics, base pose, capsule model, scene, clearance Function."""

    kin: Kinematics
    T_base: np.ndarray
    robot: RobotModel
    scene: Scene
    clearance: Any            # casadi Function q -> (environment, self)
    self_collision: bool

    def free(self, Q: np.ndarray) -> np.ndarray:
        return is_free(self.robot, self.scene, Q, self.self_collision)

    def native(self) -> NativeCheck:
        """The clearance Function compiled to C: the native planners' validity check."""
        return native_check(self.clearance)


def kept_canes(A: float, B: float, lean_deg: float) -> np.ndarray:
    """Ends O2 (2, 3) [m] of the two kept canes, leaning +-``lean_deg`` in the row plane."""
    t = math.radians(lean_deg)
    return np.array([[-B * math.sin(t), 0.0, A + B * math.cos(t)], [B * math.sin(t), 0.0, A + B * math.cos(t)]])


def build_world(section: Mapping[str, Any]) -> World:
    """The planning world from the validated ``vine_prune`` section."""
    e, ts, c = section["evaluation"], section["task_space"], section["planning"]
    kin = kinematics(section["arm"])
    l1 = float(kin.arm.joints[0].d)
    Tb = base_pose(e["R_m"], e["shoulder_height_m"], l1)
    scene_c = {**c["scene"], "trunk_radius_m": e["trunk_radius_m"]}
    scene = vine_scene(scene_c, ts["A_m"], ts["B_m"], e["R_m"] + l1, kept_canes(ts["A_m"], ts["B_m"], c["kept_cane_lean_deg"]))
    robot = prubot_model(kin, Tb, e["link_radius_m"], c["tool_radius_m"])
    return World(kin, Tb, robot, scene, clearance_function(robot, scene, "vine_clearance"), c["self_collision"])


def pre_cut_postures(world: World, X: np.ndarray, cone_deg: float, distance: float, attempts: int,
                     rng: np.random.Generator, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Collision-free pre-pruning postures (N, n) for cut-points X (N, 3) [m, world] and flags (N,).

    A cut pose puts the tool point on the cut-point with the tool axis within ``cone_deg`` of
    the horizontal towards the vine (roll free); the pre-pruning pose is the same orientation
    ``distance`` [m] back along the tool axis (Section 10, Fig. 13). Up to ``attempts`` cut
    postures are tried (mid-range first, then seeded random) until the pre-pruning posture is
    reachable and collision-free.
    """
    kin = world.kin
    Xb = to_base(world.T_base, np.atleast_2d(X))
    direction = world.T_base[:3, :3].T @ np.array([0.0, -1.0, 0.0])
    N = len(Xb)
    q = np.zeros((N, kin.n))
    ok = np.zeros(N, dtype=bool)
    for k in range(attempts):
        todo = np.flatnonzero(~ok)
        if todo.size == 0:
            break
        q0 = None if k == 0 else sample_joints(kin.arm, todo.size, rng)
        cone = ConeTarget(Xb[todo], direction, 0.0, math.radians(cone_deg))
        r = solve_ik(kin, cone, q0=q0, seed=seed + k, options=IKOptions(restarts=0))
        T = kin.fk(r.q)
        T[:, :3, 3] -= distance * T[:, :3, 2]
        r2 = solve_ik(kin, PoseTarget(T), q0=r.q, seed=seed + k, options=IKOptions(restarts=0))
        good = r.success & r2.success & world.free(r2.q)
        q[todo[good]] = r2.q[good]
        ok[todo[good]] = True
    return q, ok


def home_posture(world: World, point: np.ndarray, seed: int) -> np.ndarray:
    """The start posture out of the canopy: tool point at ``point`` [m, world], tool axis towards the vine."""
    kin = world.kin
    Xb = to_base(world.T_base, np.atleast_2d(point))
    direction = world.T_base[:3, :3].T @ np.array([0.0, -1.0, 0.0])
    r = solve_ik(kin, ConeTarget(Xb, direction, 0.0, 1e-3), seed=seed, options=IKOptions(restarts=50))
    if not (r.success[0] and world.free(r.q)[0]):
        raise ValueError(f"config vine_prune.planning.home_point_m: {list(point)} has no collision-free posture "
                         "with the tool axis towards the vine; choose a point in reach and out of the canopy (m, world)")
    return r.q[0]


def select_queries(world: World, section: Mapping[str, Any], seed: int) -> dict[str, dict[str, np.ndarray]]:
    """Per side (``left``, ``right``) the seeded cut-points with a collision-free pre-pruning posture.

    Trunk and head cut-points are drawn as in the evaluation step from ``n_candidates`` seeded
    vines (the first valid ones are kept); the cane cut-points are the kept canes' ends.
    """
    c, e, ts = section["planning"], section["evaluation"], section["task_space"]
    out = {}
    for side, counts in c["cut_points"].items():
        ec = {**e, "n_vines": c["n_candidates"], "cut_points_per_vine": {"trunk": 1, "head": 1, "cane": 0}}
        X, kind = cut_points(ec, ts["A_m"], ts["B_m"], rng_from(seed, "vine_prune", "planning", side))
        canes = kept_canes(ts["A_m"], ts["B_m"], c["kept_cane_lean_deg"])
        X = np.vstack([X, canes]); kind = np.concatenate([kind, [2, 2]])
        q, ok = pre_cut_postures(world, X, e["approach_cone_deg"], e["pre_cut_distance_m"], c["goal_attempts"],
                                 rng_from(seed, "vine_prune", "planning_goals", side), seed)
        pick = []
        for k, name in enumerate(KINDS):
            idx = np.flatnonzero((kind == k) & ok)[: counts[name]]
            if len(idx) < counts[name]:
                raise ValueError(f"config vine_prune.planning.cut_points.{side}.{name}: only {len(idx)} of "
                                 f"{counts[name]} {name} cut-points have a collision-free pre-pruning posture "
                                 "(raise n_candidates or goal_attempts)")
            pick += list(idx)
        pick = np.array(pick, dtype=int)
        log.info("planning %s side: %d cut-points (%d of %d candidates valid)", side, len(pick), int(ok.sum()), len(ok))
        out[side] = {"X": X[pick], "kind": kind[pick], "q_goal": q[pick], "n_candidates": len(ok),
                     "n_valid": int(ok.sum())}
    return out


def query_seed(seed: int, planner: str, test: int, side: str, run: int, cut_point: int) -> int:
    """OMPL's RNG seed (1 .. 2^32 - 1) of one query, from the run seed and the query's key."""
    return int(rng_from(seed, "vine_prune", "ompl", planner, test, side, run, cut_point).integers(1, 2**32 - 1))


def plan(world: World, planner: str, q_start: np.ndarray, q_goal: np.ndarray, c: Mapping[str, Any],
         seed: int) -> dict:
    """One phase-1 query with one OMPL planner (paper name), natively; the first solution, not simplified.

    Returns success (exact solution), validity checks used, states sampled, planner-graph vertices, what ended
    the search, joint-space path length [rad], tool path length [m] along the waypoints, the
    planner's wall time ``wall_time_s`` and the path ``Q`` (k, n) [rad].
    """
    lo, hi = world.kin.arm.joint_limits()
    r = plan_native(world.native(), planner, lo, hi, q_start, q_goal, c, seed, world.self_collision)
    Q = r["Q"]
    tool = float(np.linalg.norm(np.diff(world.kin.positions(Q), axis=0), axis=1).sum()) if len(Q) else math.nan
    return {"success": r["success"], "checks": r["checks"], "samples": r["samples"], "vertices": r["vertices"],
            "terminated_by": r["terminated_by"], "path_length_rad": path_length(Q), "tool_path_m": tool,
            "waypoints": int(len(Q)), "query_seed": int(seed), "wall_time_s": r["time_s"], "Q": Q}


def test1(world: World, planner: str, q_home: np.ndarray, queries: Mapping, c: Mapping, seed: int) -> list[dict]:
    """Test 1: each side's cut-points consecutively, ``test1_runs`` times; a run stops at its first failure."""
    rows = []
    for side, qs in queries.items():
        for run in range(c["test1_runs"]):
            q = q_home
            for k, qg in enumerate(qs["q_goal"]):
                r = plan(world, planner, q, qg, c, query_seed(seed, planner, 1, side, run, k))
                rows.append({"test": 1, "planner": planner, "side": side, "run": run, "cut_point": k,
                             "kind": KINDS[qs["kind"][k]], "q_start": q, "q_goal": qg, **r})
                if not r["success"]:
                    break
                q = qg
    return rows


def test2(world: World, planner: str, q_home: np.ndarray, queries: Mapping, c: Mapping, seed: int) -> list[dict]:
    """Test 2: every cut-point from the home posture, ``test2_repeats`` times."""
    rows = []
    for side, qs in queries.items():
        for run in range(c["test2_repeats"]):
            for k, qg in enumerate(qs["q_goal"]):
                r = plan(world, planner, q_home, qg, c, query_seed(seed, planner, 2, side, run, k))
                rows.append({"test": 2, "planner": planner, "side": side, "run": run, "cut_point": k,
                             "kind": KINDS[qs["kind"][k]], "q_start": q_home, "q_goal": qg, **r})
    return rows


def planner_table(rows: list[dict], planners, paper: Mapping) -> list[dict]:
    """Per planner: Test 1 run success, Test 2 success, validity checks, graph size, path length,
    paper values, and (fields ``wall_*``) the measured planner times [s]."""
    import pandas as pd
    df = pd.DataFrame([{k: v for k, v in r.items() if k not in ("Q", "q_start", "q_goal")} for r in rows])
    table = []
    for p in planners:
        d = df[df.planner == p]
        t1, t2 = d[d.test == 1], d[d.test == 2]
        runs = t1.groupby(["side", "run"]).apply(lambda g: bool(g.success.all() and len(g) == g.n_goals.iloc[0]),
                                                 include_groups=False)
        ok2 = t2[t2.success]
        table.append({
            "planner": p, "ompl_class": PLANNERS[p],
            "paper_test1_success_pct": paper["test1_success_pct"].get(p),
            "paper_test2_success_pct": paper["test2_success_pct"].get(p),
            "test1_runs": int(len(runs)), "test1_success_pct": 100.0 * float(runs.mean()),
            "test1_segment_success_pct": 100.0 * float(t1.success.mean()),
            "test2_queries": int(len(t2)), "test2_success_pct": 100.0 * float(t2.success.mean()),
            "test2_checks_mean": float(t2.checks.mean()), "test2_checks_median": float(t2.checks.median()),
            "test2_samples_mean": float(t2.samples.mean()), "test2_vertices_mean": float(t2.vertices.mean()),
            "test2_path_length_median_rad": float(ok2.path_length_rad.median()) if len(ok2) else None,
            "test2_tool_path_median_m": float(ok2.tool_path_m.median()) if len(ok2) else None,
            "stopped_by_time": int((d.terminated_by == "time").sum()),
            "wall_test2_median_s": float(t2.wall_time_s.median()), "wall_test2_mean_s": float(t2.wall_time_s.mean()),
            "wall_test2_max_s": float(t2.wall_time_s.max()),
            "wall_us_per_check": 1e6 * float(d.wall_time_s.sum()) / max(int(d.checks.sum()), 1),
        })
    return table


RANK_MEASURE = ("Test 2 success (higher first), then Test 1 run success (higher first), then mean validity "
                "checks per Test 2 query (fewer first; a failed query counts the checks it spent), then the name")


def rank(table: list[dict]) -> dict:
    """The deterministic ranking (:data:`RANK_MEASURE`): no measured time enters it.

    Returns the order, each planner's rank (1 = best), best and worst, and for information
    the order by median wall time (``wall_order_by_median``, which varies with the machine).
    """
    if not table:
        return {}
    order = sorted(table, key=lambda r: (-r["test2_success_pct"], -r["test1_success_pct"], r["test2_checks_mean"],
                                         r["planner"]))
    names = [r["planner"] for r in order]
    return {"measure": RANK_MEASURE, "order": names, "rank": {n: k + 1 for k, n in enumerate(names)},
            "best": names[0], "worst": names[-1],
            "wall_order_by_median": [r["planner"] for r in sorted(table, key=lambda r: r["wall_test2_median_s"])]}


def paper_comparison(table: list[dict], ranking: Mapping, paper: Mapping) -> list[dict]:
    """Per planner, in our rank order: our rank and numbers beside the paper's text."""
    t = {r["planner"]: r for r in table}
    out = []
    for n in ranking.get("order", []):
        r = t[n]
        role = "best" if n == paper["best"] else ("worst" if n == paper["worst"] else None)
        out.append({"planner": n, "rank": ranking["rank"][n], "paper_role": role,
                    "test1_success_pct": r["test1_success_pct"], "paper_test1_success_pct": r["paper_test1_success_pct"],
                    "test2_success_pct": r["test2_success_pct"], "paper_test2_success_pct": r["paper_test2_success_pct"],
                    "test2_checks_mean": r["test2_checks_mean"], "wall_test2_median_s": r["wall_test2_median_s"]})
    return out


def paths_document(rows: list[dict], queries: Mapping, q_home: np.ndarray, world: World, seed: int) -> dict:
    """The solved joint-space paths of every query (schema in the module docstring)."""
    X = {s: q["X"] for s, q in queries.items()}
    return {
        "schema": PATHS_SCHEMA, "arm": world.kin.arm.name, "units": "rad",
        "joints": [f"q{i + 1}" for i in range(world.kin.n)], "seed": int(seed), "ompl_version": ompl_version(),
        "home_posture_rad": np.asarray(q_home).tolist(),
        "paths": [{"test": r["test"], "planner": r["planner"], "side": r["side"], "run": r["run"],
                   "cut_point": r["cut_point"], "kind": r["kind"], "query_seed": r["query_seed"],
                   "success": bool(r["success"]), "q_start_rad": np.asarray(r["q_start"]).tolist(),
                   "q_goal_rad": np.asarray(r["q_goal"]).tolist(), "cut_point_m": X[r["side"]][r["cut_point"]].tolist(),
                   "waypoints_rad": r["Q"].tolist()} for r in rows],
    }


def query_rows(rows: list[dict]) -> list[dict]:
    """The per-query table (no arrays)."""
    return [{k: v for k, v in r.items() if k not in ("Q", "q_start", "q_goal")} for r in rows]


def planning_study(section: Mapping[str, Any], seed: int) -> tuple[dict, list[dict], list[dict], dict]:
    """Tests 1 and 2 for every configured planner, natively.

    Returns the result (JSON), the per-planner table, the per-query rows and the paths document.
    """
    t0 = time.perf_counter()
    c = section["planning"]
    world = build_world(section)
    q_home = home_posture(world, np.array(c["home_point_m"]), seed)
    queries = select_queries(world, section, seed)
    world.native()   # compile (or load) the validity check before the first query
    log.info("native OMPL %s, planners %s", ompl_version(), ", ".join(c["planners"]))
    rows = []
    for p in c["planners"]:
        for test in (test1, test2):
            rr = test(world, p, q_home, queries, c, seed)
            for r in rr:
                r["n_goals"] = len(queries[r["side"]]["q_goal"])
            rows += rr
        d = [r for r in rows if r["planner"] == p]
        log.info("%s: %d queries, %d solved, %d validity checks, %.3f s", p, len(d), sum(r["success"] for r in d),
                 sum(r["checks"] for r in d), sum(r["wall_time_s"] for r in d))
    table = planner_table(rows, c["planners"], c["paper"])
    ranking = rank(table)
    result = {
        "ompl": "native C++ (system libompl)", "ompl_version": ompl_version(), "planners": c["planners"],
        "termination": {"max_checks": c["max_checks"], "max_samples": c["max_samples"],
                        "time_limit_s": c["time_limit_s"]},
        "resolution_rad": c["resolution_rad"], "self_collision": c["self_collision"],
        "seeding": "ompl::RNG::setSeed(query_seed(seed, planner, test, side, run, cut_point)) before each query",
        "home_posture_rad": q_home.tolist(),
        "queries": {s: {"n": int(len(q["X"])), "kinds": [KINDS[k] for k in q["kind"]], "X_m": q["X"].tolist(),
                        "q_goal_rad": q["q_goal"].tolist(), "n_candidates": q["n_candidates"],
                        "n_valid": q["n_valid"]} for s, q in queries.items()},
        "table": table, "ranking": ranking,
        "comparison": paper_comparison(table, ranking, c["paper"]),
        "paper": {"best": c["paper"]["best"], "worst": c["paper"]["worst"]},
        "n_queries": len(rows), "stopped_by_time": int(sum(r["terminated_by"] == "time" for r in rows)),
        "wall_planning_s": float(sum(r["wall_time_s"] for r in rows)),
        "runtime_s": time.perf_counter() - t0,
    }
    if result["stopped_by_time"]:
        log.warning("%d queries hit the %s s time cap: their outcome depends on the machine's speed",
                    result["stopped_by_time"], c["time_limit_s"])
    return result, table, query_rows(rows), paths_document(rows, queries, q_home, world, seed)
