"""The steps of study codesign, one function per rule, for one case: sample the task, reach
and optimise the design, plan motions of the chosen design through a seeded sample of
reached targets, co-simulate them through the FMU. Everything comes from the case's arm
file, task file and settings; the toolkit does the work."""
from __future__ import annotations

import dataclasses
import logging
import math
import time
from typing import Any, Mapping

import numpy as np
import pandas as pd

from casadi_models import kinematics, load_arm
from casadi_models.ik import IKOptions, PoseTarget, solve_ik
from casadi_models.kinematics import Kinematics
from pipeline.toolkit.sampling import rng_from, seed_from
from pipeline.toolkit.objectives import CONSTRAINTS, TORQUE_NAMES, Evaluator, MotionSet, objective
from pipeline.toolkit.optimisation import OptimisationResult, choose_weighted, dominates, run_nsga2, weakly_dominates
from pipeline.toolkit.collision import arm_robot_model, closest
from pipeline.toolkit.collision_reach import collision_check, collision_free_many, collision_report, min_clearance
from pipeline.toolkit.planning import collision_block, planned_waypoints, segment_clearance
from pipeline.toolkit.reach import DesignRun, Reach, elbow_limit, spherical_wrist_filter
from pipeline.toolkit.tasks import (SampledTask, Task, evaluate_task_many, in_keep_out, load_task, resolve_task_path,
                                    sample_task, sampled_stems)
from pipeline.toolkit.motion import (Limits, Motion, TorqueInfeasible, Waypoint, approach_and_back, backed_off,
                                     build_manifest, inside_limits, limits_from_arm, segment_durations, torque_check,
                                     torque_report, torque_timing)

from .settings import TORQUE_SKIPPED, Case, has_motors

log = logging.getLogger("pipeline.codesign")
STUDY = "codesign"
SIZE_KEYS = ("n", "n_models", "n_plants", "per_plant")


# --------------------------------------------------------------------------- task
def case_task(case: Case) -> Task:
    """The case's task file with its ``task_sizes`` applied."""
    task = load_task(resolve_task_path(case.task))
    unknown = sorted(set(case.task_sizes) - {s.name for s in task.sets})
    if unknown:
        raise ValueError(f"config codesign.cases[{case.name}].task_sizes: unknown set(s) {unknown}; "
                         f"sets of {case.task}: {[s.name for s in task.sets]}")
    sets = []
    for s in task.sets:
        g = dict(s.generator)
        for k, v in case.task_sizes.get(s.name, {}).items():
            if k not in g:
                raise ValueError(f"config codesign.cases[{case.name}].task_sizes.{s.name}.{k}: the set's "
                                 f"generator {g['kind']} has no {k}")
            g[k] = int(v)
        sets.append(dataclasses.replace(s, generator=g))
    return dataclasses.replace(task, sets=tuple(sets))


def task_study(case: Case, seed: int) -> tuple[SampledTask, dict]:
    """Seeded targets of the case (stream ``(seed, *namespace, "task_space")``)."""
    t0 = time.perf_counter()
    task = case_task(case)
    st = sample_task(task, rng_from(seed, *case.namespace, "task_space"))
    counts = {s.name: int(np.sum(st.set_index == i)) for i, s in enumerate(task.sets)}
    X = st.T[:, :3, 3]
    result = {"case": case.name, "task": case.task, "task_name": task.name, "source": task.source,
              "frame": task.frame, "n_targets": int(len(st.T)), "targets_per_set": counts,
              "kinds": {s.name: s.kind for s in task.sets},
              "extent_base_m": {a: [float(X[:, k].min()), float(X[:, k].max())] for k, a in enumerate("xyz")},
              "targets_in_keep_out": int(np.sum(in_keep_out(task, X) >= 0)),
              "height_above_ground_m": task.height_above_ground, "runtime_s": time.perf_counter() - t0}
    log.info("%s: %d targets from %s", case.name, len(st.T), case.task)
    return st, result


TCOLS = [f"T{i}{j}" for i in range(3) for j in range(4)]


def targets_table(st: SampledTask) -> pd.DataFrame:
    """The targets as a table: set index, the 3 x 4 tool frame entries [m], generator columns."""
    df = pd.DataFrame(st.T[:, :3, :].reshape(len(st.T), 12), columns=TCOLS)
    df.insert(0, "set_index", st.set_index)
    return pd.concat([df, st.extra.reset_index(drop=True)], axis=1)


def read_targets(df: pd.DataFrame, case: Case) -> SampledTask:
    T = np.tile(np.eye(4), (len(df), 1, 1))
    T[:, :3, :] = df[TCOLS].to_numpy().reshape(-1, 3, 4)
    extra = df.drop(columns=["set_index", *TCOLS])
    return SampledTask(T, df["set_index"].to_numpy(int), case_task(case), extra)


# --------------------------------------------------------------------------- reach + optimise
def ik_options(case: Case, threads: int = 0, restarts: int | None = None) -> IKOptions:
    r = case.reach
    return IKOptions(tol_pos_m=r.tol_pos_m, tol_rot_rad=math.radians(r.tol_rot_deg), max_iter=r.max_iter,
                     restarts=r.restarts if restarts is None else restarts, threads=threads)


def prefilter_for(case: Case, kin: Kinematics, exact: bool = False):
    """The case's pre-filter per design (``exact``: the closed-form version, for warm evaluations)."""
    pre = case.reach.prefilter
    if not pre:
        return None
    names = kin.arm.design_names

    def make(p: np.ndarray):
        v = lambda k: float(p[names.index(pre[k])])  # noqa: E731
        return spherical_wrist_filter(v("shoulder"), v("upper"), v("fore"), v("tool"),
                                      elbow_limit(kin, p, pre["elbow_joint"]), exact=exact)
    return make


def motion_limits(case: Case, kin: Kinematics, limits: Mapping[str, Any]) -> Limits:
    """The FMU check's joint speed and acceleration ``limits`` scaled by the case's motion margin."""
    return limits_from_arm(kin.arm, (limits["revolute"]["velocity"], limits["revolute"]["acceleration"]),
                           (limits["prismatic"]["velocity"], limits["prismatic"]["acceleration"]), None,
                           case.motion.margin)


def motion_set(case: Case, kin: Kinematics, n_targets: int, seed: int, limits: Mapping[str, Any]) -> MotionSet | None:
    """The torque objectives' motion set of the case (target order from stream
    ``(seed, *namespace, "torque_set")``); None for an arm file without motors."""
    dyn = kin.arm.dynamics
    if dyn is None or not dyn.motors:
        return None
    order = rng_from(seed, *case.namespace, "torque_set").permutation(n_targets)
    m = case.motion
    return MotionSet(kin, order, m.n_targets, m.segment_min_s, m.dt_s, motion_limits(case, kin, limits), m.torque)


def evaluator(case: Case, kin: Kinematics, st: SampledTask, seed: int, threads: int = 0,
              warm_start: bool | None = None, limits: Mapping[str, Any] | None = None) -> Evaluator:
    """Cached reach of designs of the case (IK seed ``(seed, *namespace, "ik")``, the same for
    every design: common random numbers); with the FMU check's joint ``limits`` also the
    torque objectives' motion set (:func:`motion_set`)."""
    warm = case.reach.warm_start if warm_start is None else warm_start
    s_ik, opts, pre = seed_from(seed, *case.namespace, "ik"), ik_options(case, threads), prefilter_for(case, kin, warm)
    esc = case.reach.escalation if case.reach.escalation.max_starts > 0 else None

    def run(p, q0, hint, near: Reach | None) -> DesignRun:
        q_prev = gave_up = None
        if near is not None and not warm:
            q_prev = near.q  # the cold first pass stays the design's own; escalation starts from the neighbour's
        if near is not None and warm and near.starts is not None:
            gave_up = ~near.reachable & ~near.excluded & (near.starts > 0)  # escalated there in vain
        return DesignRun(kin.arm.design_vector(p), pre(p) if pre else None, q0, hint, q_prev, gave_up)

    check = collision_check(kin, st, case.reach.collision_tries) if case.reach.collision else None
    s_col = seed_from(seed, *case.namespace, "collision")

    def checked(ps, rs: list[Reach]) -> list[Reach]:
        if check is None:
            return rs
        return collision_free_many(check, kin, st, rs, [kin.arm.design_vector(p) for p in ps], s_col, opts)

    def reach(p, q0, hint, near: Reach | None = None) -> Reach:
        return checked([p], evaluate_task_many(kin, st, [run(p, q0, hint, near)], s_ik, opts, esc))[0]

    def reach_many(ps, q0s, hints, nears) -> list[Reach]:
        return checked(ps, evaluate_task_many(kin, st, [run(*a) for a in zip(ps, q0s, hints, nears)], s_ik, opts, esc))

    ms = None if limits is None else motion_set(case, kin, len(st.T), seed, limits)
    ev = Evaluator(kin, reach, warm, motion_set=ms, previous_postures=esc is not None,
                   reach_many=reach_many if case.reach.batch else None)
    ev.collision = check
    return ev


def design_row(case: Case, ev: Evaluator, p: np.ndarray) -> dict[str, Any]:
    """Design [mm], every objective of the case, reachability and solved share."""
    r: Reach = ev(p)
    row = {f"{k}_mm": round(float(v) * 1e3, 6) for k, v in zip(ev.kin.arm.design_names, p)}
    row.update({n: objective(n).fn(ev, p) for n in case.objectives})
    row.update(reachability=r.reachability, solved_share=float(np.mean(r.solved)), sigma_deg=r.sigma_deg)
    if r.clearance is not None:
        row.update(collision_free_reachability=r.collision_free_reachability, min_clearance_m=min_clearance(r))
    if ev.motion_set is not None:
        tq = ev.torques(p)
        row.update({f"motion_set_{k}": v for k, v in tq.items()})
    return row


def optimise_study(case: Case, seed: int, st: SampledTask, threads: int = 0,
                   limits: Mapping[str, Any] | None = None) -> tuple[OptimisationResult, dict]:
    """NSGA-II over the arm file's design variables, the chosen design, the initial design.

    ``limits`` (the FMU check's joint speed and acceleration limits) time the motion set of the
    torque objectives (``peak_torque``, ``energy``, ``torque_feasible``); without them those
    objectives are refused and the design rows carry no torque numbers."""
    t0 = time.perf_counter()
    kin = kinematics(case.arm)
    arm = kin.arm
    used = sorted(set(case.objectives) & set(TORQUE_NAMES) | {n for n, _ in case.constraints if n in TORQUE_NAMES})
    if used and limits is None:
        raise ValueError(f"codesign case {case.name}: {used} need the joint limits (fmu_check.limits) to time the motion set")
    ev = evaluator(case, kin, st, seed, threads, limits=limits)
    objs = [objective(n) for n in case.objectives]
    senses = [o.sense for o in objs]

    def evaluate(p: np.ndarray):
        return [o.fn(ev, p) for o in objs], [CONSTRAINTS[n](ev, p, v) for n, v in case.constraints]

    initial = design_row(case, ev, arm.p0)
    log.info("%s initial design: reachability %.4f", case.name, initial["reachability"])
    lower, upper = arm.design_bounds
    starts = [arm.p0] + [arm.design_vector(d) for d in case.reference_designs.values()]
    seeded = np.array(starts) * 1e3 if case.seed_designs else None
    res = run_nsga2(evaluate, arm.design_names, lower * 1e3, upper * 1e3, case.objectives, senses, case.optimiser,
                    seed_from(seed, *case.namespace, "nsga2"), [n for n, _ in case.constraints], case.weights,
                    initial_mm=seeded, prefetch=ev.batch)
    front = res.front.sort_values(list(reversed(case.objectives))).reset_index(drop=True)
    res = dataclasses.replace(res, front=front)
    k = choose_weighted(front, case.objectives, senses, case.weights, case.objectives[0])
    chosen = front.loc[k, [f"{n}_mm" for n in arm.design_names]].to_numpy(float) * 1e-3
    refs = {name: design_row(case, ev, arm.design_vector(d)) for name, d in case.reference_designs.items()}
    result = {
        "case": case.name, "arm": case.arm, "objectives": {o.name: {"unit": o.unit, "sense": o.sense} for o in objs},
        "constraints": [{"name": n, "value": v} for n, v in case.constraints],
        "initial": initial, "chosen": design_row(case, ev, chosen), "chosen_row": k,
        "rule": {"rule": "weighted_sum of min-max normalised objectives", "weights": list(case.weights)},
        "front_size": len(front), "n_evaluations": len(res.evaluated), "generations": int(res.history.generation.max()),
        "converged_at": res.converged_at, "optimiser": dataclasses.asdict(case.optimiser),
        "warm_start": case.reach.warm_start, "bounds_mm": {n: [float(lower[i] * 1e3), float(upper[i] * 1e3)]
                                                          for i, n in enumerate(arm.design_names)},
        "reference_designs": refs, "runtime_s": time.perf_counter() - t0,
    }
    result["start"] = start_comparison(case, ev, evaluate, front, result["chosen"], initial, senses)
    result["reach"] = reach_report(case, ev, {"initial": arm.p0, "chosen": chosen,
                                              **{n: arm.design_vector(d) for n, d in case.reference_designs.items()}})
    if ev.motion_set is not None:
        result["motion_set"] = {"n_targets": case.motion.n_targets, "torque_limit": case.motion.torque.which,
                                "samples_per_segment": case.motion.torque.samples,
                                "timing": "kinematic limits only (fmu_check.limits x motion.margin)"}
    return res, result


def start_comparison(case: Case, ev: Evaluator, evaluate, front: pd.DataFrame, chosen: Mapping[str, Any],
                     initial: Mapping[str, Any], senses: list[str]) -> dict[str, Any]:
    """The arm file's design against the front and the chosen design (objectives in their own
    senses; a design violating a constraint is beaten by every feasible one)."""
    arm = ev.kin.arm
    lower, upper = arm.design_bounds
    names = list(case.objectives)
    f_start = [initial[n] for n in names]
    g_start = evaluate(arm.p0)[1]
    feasible = all(g <= 0 for g in g_start)
    F = front[names].to_numpy(float)
    covers = [k for k in range(len(F)) if weakly_dominates(F[k], f_start, senses)]
    f_chosen = [chosen[n] for n in names]
    return {"objectives": names, "initial": f_start, "chosen": f_chosen, "initial_feasible": feasible,
            "initial_in_bounds": bool(np.all((arm.p0 >= lower - 1e-12) & (arm.p0 <= upper + 1e-12))),
            "seeded": case.seed_designs,
            "front_rows_at_least_as_good": len(covers),
            "front_dominates_or_equals": bool(covers) or not feasible,
            "chosen_dominated_by_initial": feasible and dominates(f_start, f_chosen, senses)}


def reach_report(case: Case, ev: Evaluator, designs: Mapping[str, np.ndarray]) -> dict[str, Any]:
    """Per named design: reached share, the extra IK starts the escalation spent, the targets
    not reached yet not excluded (unsettled: then the share is a lower bound)."""
    out = {"escalation": dataclasses.asdict(case.reach.escalation), "designs": {}}
    for name, p in designs.items():
        r = ev(p)
        out["designs"][name] = {
            "reachability": r.reachability, "extra_starts": None if r.starts is None else int(r.starts.sum()),
            "targets_escalated": None if r.starts is None else int(np.sum(r.starts > 0)),
            "excluded": None if r.excluded is None else int(r.excluded.sum()),
            "unsettled": r.unsettled if r.excluded is not None else None,
            "lower_bound": r.excluded is None or r.unsettled > 0}
        if r.clearance is not None:
            out["designs"][name]["collision"] = collision_report(ev.collision, r, p)
    return out


def chosen_vector(case: Case, optimum: Mapping[str, Any]) -> np.ndarray:
    arm = load_arm(case.arm)
    return np.array([optimum["chosen"][f"{n}_mm"] for n in arm.design_names]) * 1e-3


# --------------------------------------------------------------------------- motions
def _pre_approach(kin: Kinematics, st: SampledTask, q_t: np.ndarray, i: int, p: np.ndarray, seed: int,
                  opts: IKOptions) -> np.ndarray | None:
    """Target ``i``'s pre-approach posture (its reached tool frame backed off along its z by the set's
    offset, solved from ``q_t`` without restarts: the same branch); None if the set has no offset
    or IK does not find it."""
    off = st.task.sets[st.set_index[i]].pre_approach
    if off <= 0:
        return None
    pre = backed_off(kin.fk(q_t, p), off)
    res = solve_ik(kin, PoseTarget(pre[None]), p=p, q0=q_t, seed=seed, options=dataclasses.replace(opts, restarts=0))
    return res.q[0] if res.success[0] else None


def pick_targets(kin: Kinematics, st: SampledTask, r: Reach, p: np.ndarray, pool: np.ndarray, n: int, rng,
                 seed: int, opts: IKOptions) -> tuple[np.ndarray, list[dict]]:
    """``n`` targets of ``pool`` in a seeded order whose pre-approach postures clear the task's
    obstacles (each target's own stem too) and the arm's own bodies, when the case checks
    collisions: a target's collision-free posture does not make the posture backed off from it
    free, and a motion through a colliding pre-approach fails its FMU check. Targets skipped for
    it are noted; if too few pass, the rest is filled from the others in the same order (noted)."""
    order = rng.permutation(pool)
    if r.clearance is None:
        return np.sort(order[:n]), []
    robot = arm_robot_model(kin, st.task.base_pose, p=p)
    scene, stems = st.task.scene(), sampled_stems(st)
    good, bad = [], []
    for i in order:
        if len(good) == n:
            break
        q_t = (r.q if r.q_free is None else r.q_free)[i]
        q_pre = _pre_approach(kin, st, q_t, int(i), p, seed, opts)
        if q_pre is None:
            good.append(i)
            continue
        G = None if stems is None else stems[[i]]
        c = closest(robot, scene, q_pre[None], p, bool(robot.self_pairs), G)
        (good if c["clearance"][0] >= 0 else bad).append(i)
    notes = []
    if bad:
        notes.append({"note": f"{len(bad)} sampled targets skipped: their pre-approach posture collides "
                              f"(targets {sorted(int(b) for b in bad)})"})
    if len(good) < n and bad:
        fill = bad[:n - len(good)]
        good += fill
        notes.append({"note": f"too few targets with a free pre-approach posture: {len(fill)} colliding ones kept"})
    return np.sort(np.array(good, dtype=int)), notes


def plan_waypoints(kin: Kinematics, st: SampledTask, r: Reach, p: np.ndarray, picks: np.ndarray,
                   seed: int, opts: IKOptions) -> tuple[list[Waypoint], list[dict]]:
    """Home -> (pre-approach -> target -> pre-approach) per target, nearest first -> home.

    The pre-approach posture backs the reached tool frame off along its own z by the set's
    offset, solved from the target's posture (no restarts: it stays on the same branch)."""
    lo, hi = kin.arm.joint_limits(p)
    home = np.clip(np.zeros(kin.n), lo, hi)
    way, notes = [Waypoint("home", home)], []
    here = kin.fk(home, p)[:3, 3]
    left = list(picks)
    while left:
        i = left.pop(int(np.argmin([np.linalg.norm(st.T[k, :3, 3] - here) for k in left])))
        q_t, off = (r.q if r.q_free is None else r.q_free)[i], st.task.sets[st.set_index[i]].pre_approach
        info = {"target": int(i), "position_base_m": np.round(st.T[i, :3, 3], 12).tolist()}
        if off > 0:
            q_pre = _pre_approach(kin, st, q_t, int(i), p, seed, opts)
            if q_pre is not None:
                way += approach_and_back(f"T{i}", q_pre, q_t, pre_label=f"Pr{i}", info=info)
                here = st.T[i, :3, 3]
                continue
            notes.append({"target": int(i), "note": "pre-approach posture not found; direct approach"})
        way.append(Waypoint(f"T{i}", q_t, event=True, info=info))
        here = st.T[i, :3, 3]
    way.append(Waypoint("home", home))
    return inside_limits(way, lo, hi), notes


def motion_study(case: Case, seed: int, st: SampledTask, optimum: Mapping[str, Any], limits: Mapping[str, Any],
                 threads: int = 0) -> tuple[dict, dict[str, pd.DataFrame], dict]:
    """Quintic motions of the chosen design through a seeded sample of its reached targets
    (:mod:`pipeline.toolkit.motion`), each segment stretched to keep ``margin`` of the FMU
    check's joint speed and acceleration limits. Returns the FMU manifest, its trajectory
    table (``<case>.csv``, by name) and the result."""
    t0 = time.perf_counter()
    kin = kinematics(case.arm)
    p = kin.arm.design_vector(chosen_vector(case, optimum))
    r = evaluator(case, kin, st, seed, threads, warm_start=False)(p)
    reached = np.flatnonzero(r.reachable)
    if reached.size == 0:
        reason = (f"the chosen design reaches none of the {len(st.T)} targets"
                  + (f" ({int(r.excluded.sum())} beyond its largest reach or excluded by the pre-filter)"
                     if r.excluded is not None else "") + "; no motion to plan")
        log.warning("%s: %s", case.name, reason)
        return empty_motion(case, kin, p, reason, t0)
    free = np.flatnonzero(r.collision_free)
    pool_note = None
    if free.size:
        reached = free   # the collision-free reached targets, at their free postures
    elif r.clearance is not None:
        pool_note = {"note": f"none of the {reached.size} reached targets has a collision-free posture; "
                             "the motion goes through colliding postures"}
        log.warning("%s: %s", case.name, pool_note["note"])
    rng = rng_from(seed, *case.namespace, "motion")
    s_ik, opts = seed_from(seed, *case.namespace, "motion_ik"), ik_options(case, threads)
    picks, pick_notes = pick_targets(kin, st, r, p, reached, min(case.motion.n_targets, reached.size), rng, s_ik, opts)
    way, notes = plan_waypoints(kin, st, r, p, picks, s_ik, opts)
    notes = ([pool_note] if pool_note else []) + pick_notes + notes
    way, planning = plan_motion(case, kin, st, p, way, seed)
    m = case.motion
    lim = motion_limits(case, kin, limits)
    Q = np.stack([w.q for w in way])
    kinematic = segment_durations(Q, m.segment_min_s, m.dt_s, lim)
    durations, infeasible = kinematic, None
    if m.torque.use:
        try:
            durations = segment_durations(Q, m.segment_min_s, m.dt_s, lim, torque=torque_timing(kin.arm, m.torque, p))
        except TorqueInfeasible as e:  # flagged in the summary; the motion keeps its kinematic timing
            infeasible = str(e)
            log.warning("%s: %s", case.name, e)
    motion = Motion(case.name, f"{case.name}: chosen design through {len(picks)} seeded reached targets", tuple(way),
                    durations)
    # named like its FMU-check folder (fmu_check/codesign_<case>/), so the check's summary has a row per case
    robot = arm_robot_model(kin, st.task.base_pose, p=p)
    collision = collision_block(robot, st.task.scene())
    manifest, tables = build_manifest(f"{STUDY}_{case.name}", case.arm, dict(zip(kin.arm.design_names, p)), [motion],
                                      m.dt_s, extra={"case": case.name, "collision": collision})
    df = tables[case.name]
    Qt = df[[f"q{i + 1}" for i in range(kin.n)]].to_numpy()
    X = kin.positions(Qt, p)
    inside = in_keep_out(st.task, X)
    along = closest(robot, st.task.scene(), Qt, p, bool(robot.self_pairs))
    k_min = int(np.argmin(along["clearance"]))
    planning["trajectory_min_clearance_m"] = float(along["clearance"][k_min])
    planning["trajectory_min_clearance_at"] = {"t_s": float(df["t"].iloc[k_min]), "body": str(along["body"][k_min]),
                                               "obstacle": str(along["obstacle"][k_min])}
    result = {"case": case.name, "n_targets": int(len(picks)), "targets": picks.tolist(), "n_via_points": len(way),
              "duration_s": motion.duration, "segment_durations_s": motion.durations.tolist(), "margin": m.margin,
              "tool_samples_in_keep_out": int(np.sum(inside >= 0)),
              "keep_out_hit": sorted({st.task.keep_out[k]["name"] for k in inside[inside >= 0]}),
              "kinematic_duration_s": float(kinematic.sum()), "planning": planning,
              "torque": ({**torque_report(df, torque_check(kin.arm, m.torque, p)), "timing": m.torque.use,
                          "margin": m.torque.margin, "infeasible": infeasible} if has_motors(kin.arm)
                         else {"skipped": TORQUE_SKIPPED.format(arm=kin.arm.name, path=kin.arm.path),
                               "timing": False, "infeasible": None}),
              "notes": notes, "runtime_s": time.perf_counter() - t0}
    log.info("%s: motion through %d targets, %.2f s, %d tool samples in keep-out volumes",
             case.name, len(picks), motion.duration, result["tool_samples_in_keep_out"])
    return manifest, tables, result


def _target_of(label: str) -> int | None:
    for pre in ("Pr", "T"):
        if label.startswith(pre) and label[len(pre):].isdigit():
            return int(label[len(pre):])
    return None


def plan_motion(case: Case, kin: Kinematics, st: SampledTask, p: np.ndarray, way: list[Waypoint],
                seed: int) -> tuple[list[Waypoint], dict]:
    """The waypoints with the via points of every planned segment (:func:`pipeline.toolkit.planning.plan_path`:
    the straight joint-space segments that enter an obstacle planned around it with OMPL and
    shortcut), and the report: one row per segment, the planner's failures. A segment towards or
    from a target of a stem_sectors set has that target's own stem in its scene (towards the next
    target on a transfer)."""
    robot = arm_robot_model(kin, st.task.base_pose, p=p)
    scene = st.task.scene()
    stems = sampled_stems(st)
    Q = np.stack([w.q for w in way])
    G = None
    if stems is not None:
        G = []
        for a, b in zip(way[:-1], way[1:]):
            i = _target_of(b.label)
            i = _target_of(a.label) if i is None else i
            G.append(None if i is None else stems[i])
    plan = case.motion.plan
    if plan is None:
        rows = [{"segment": k, "straight_clearance_m": segment_clearance(robot, scene, Q[k], Q[k + 1], p, 0.02,
                                                                           None if G is None else G[k])[0],
                 "planned": False} for k in range(len(Q) - 1)]
        return way, {"use": False, "segments": rows, "failed": []}
    out, report = planned_waypoints(robot, scene, way, p, plan, seed_from(seed, *case.namespace, "motion_plan"), G,
                                    st.task.model_stems[0]["name"] if st.task.model_stems else "own")
    log.info("%s: %d of %d segments planned around obstacles, %d failed", case.name, report["planned"],
             len(report["segments"]), len(report["failed"]))
    return out, report


def empty_motion(case: Case, kin: Kinematics, p: np.ndarray, reason: str, t0: float) -> tuple[dict, dict, dict]:
    """A case with no motion to plan: an empty-but-valid FMU manifest (no trajectories, the
    reason under ``empty``), a header-only trajectory table and a result saying why; the FMU
    check of an empty manifest checks nothing and the summary carries the reason as an alert."""
    manifest, _ = build_manifest(f"{STUDY}_{case.name}", case.arm, dict(zip(kin.arm.design_names, p)), [],
                                 case.motion.dt_s, extra={"case": case.name, "empty": reason})
    cols = ["t"] + [f"{k}{i + 1}" for k in ("q", "qd", "qdd") for i in range(kin.n)]
    result = {"case": case.name, "n_targets": 0, "targets": [], "n_via_points": 0, "duration_s": 0.0,
              "segment_durations_s": [], "margin": case.motion.margin, "tool_samples_in_keep_out": 0,
              "keep_out_hit": [], "kinematic_duration_s": 0.0, "empty": reason,
              "planning": {"use": case.motion.plan is not None, "segments": [], "failed": []},
              "torque": {"skipped": reason, "timing": False, "infeasible": None},
              "notes": [], "runtime_s": time.perf_counter() - t0}
    return manifest, {case.name: pd.DataFrame(columns=cols)}, result
