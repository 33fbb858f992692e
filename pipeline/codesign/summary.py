"""``results/<run>/codesign/<case>/summary.json``: one per case, the shared shape (study "codesign").

No paper publishes these designs, so every headline row has ``paper: null`` (verdict
``beyond``); the tomato_harvest case is checked against the tomato_harvest study instead
(``tests/test_codesign.py``)."""
from __future__ import annotations

from typing import Any, Mapping

from pipeline.core.summary import Headline, with_primary, write_summary

from .settings import Case

STUDY = "codesign"


def _reach_note(optimum: Mapping, name: str) -> str:
    """How far a design's reached share can be trusted (the escalation's report)."""
    r = optimum.get("reach", {}).get("designs", {}).get(name)
    if not r or r["extra_starts"] is None:
        return "first pass only (no escalation): a lower bound"
    note = (f"{r['extra_starts']} extra IK starts on {r['targets_escalated']} targets; "
            f"{r['excluded']} proven unreachable")
    return note + (f"; {r['unsettled']} unsettled at the budget: a lower bound" if r["unsettled"]
                   else "; every target settled")


def _values(names, values) -> str:
    """'sigma 6.32, total_length 1373' (objective names and values, printed)."""
    return ", ".join(f"{n} {v:.4g}" for n, v in zip(names, values))


def _start_row(case: Case, optimum: Mapping) -> Headline | None:
    st = optimum.get("start")
    if not st:
        return None
    pairs = ", ".join(f"{n} {a:.4g} -> {b:.4g}" for n, a, b in zip(st["objectives"], st["initial"], st["chosen"]))
    verdict = ("the front holds a design at least as good in every objective" if st["front_dominates_or_equals"]
               else "NO front design is at least as good in every objective")
    return Headline("arm file's design vs the chosen design (dominated by the start?)", "-", None,
                    int(st["chosen_dominated_by_initial"]),
                    f"{pairs}; {verdict}; start {'seeded into' if st['seeded'] else 'not in'} the first population"
                    + ("" if st["initial_in_bounds"] else " (clipped into the design bounds)"))


def _self_pairs_note(col: Mapping) -> str:
    """Which self pairs the collision check left out at the design (structural there), if any."""
    ign = col.get("self_pairs_ignored") or []
    if not ign:
        return ""
    return (f"; {len(ign)} self pair{'s' if len(ign) > 1 else ''} not checked at this design (structural: "
            f"{'; '.join(ign)}), {col.get('self_pairs_checked', 0)} checked")


def headline(case: Case, task: Mapping, optimum: Mapping, motion: Mapping, fmu: Mapping) -> list[Headline]:
    ini, ch = optimum["initial"], optimum["chosen"]
    rows = [
        Headline("targets", "-", None, task["n_targets"], f"from {case.task} ({task['source']})"),
        Headline("reachability of the initial design (arm file)", "%", None, 100 * ini["reachability"],
                 _reach_note(optimum, "initial")),
        Headline("reachability of the chosen design", "%", None, 100 * ch["reachability"],
                 f"weighted sum of normalised objectives, weights {', '.join(f'{w:g}' for w in case.weights)}; "
                 + _reach_note(optimum, "chosen")),
    ]
    for label, name, d in (("initial design (arm file)", "initial", ini), ("chosen design", "chosen", ch)):
        col = optimum.get("reach", {}).get("designs", {}).get(name, {}).get("collision")
        if col is None:
            continue
        blocked = ", ".join(f"{k}: {v}" for k, v in sorted(col["blocked_by"].items(), key=lambda kv: -kv[1]))
        clear = ("" if col["min_clearance_m"] is None else
                 f"; smallest clearance of the reached targets' best postures {col['min_clearance_m']:.4g} m "
                 "(surface distance less the margin; negative: a reached target still collides)")
        rows.append(Headline(f"collision-free reachability of the {label}", "%", None,
                             100 * col["collision_free_reachability"],
                             f"{col['collision_free']} of {col['reached']} reached targets with a posture clearing "
                             f"every obstacle of {case.task} by its margin" + clear
                             + (f"; still colliding, closest obstacle: {blocked}" if blocked else "")
                             + _self_pairs_note(col)))
    start = _start_row(case, optimum)
    if start is not None:
        rows.append(start)
    for n, meta in optimum["objectives"].items():
        rows.append(Headline(f"{n} of the chosen design", meta["unit"], None, ch[n], f"{meta['sense']}imised"))
    for c in optimum["constraints"]:
        if c["name"] == "torque_feasible" and "motion_set_peak_torque" in ch:
            rows.append(Headline("peak torque / motor limit of the chosen design's motion set", "-", None,
                                 ch["motion_set_peak_torque"], f"constraint torque_feasible: <= {c['value']:g}; "
                                 f"home <-> {ch['motion_set_n_motions']} targets at kinematic timing"))
    rows.append(Headline("NSGA-II generations run", "-", None, optimum["generations"],
                         f"converged at generation {optimum['converged_at']} (beta rule)" if optimum["converged_at"]
                         else f"generation cap {optimum['optimiser']['n_gen']} reached"))
    tq = motion["torque"]
    if motion.get("empty"):
        rows.append(Headline("motion duration through the sampled targets", "s", None, 0.0, motion["empty"]))
    else:
        rows.append(Headline("motion duration through the sampled targets", "s", None, motion["duration_s"],
                             f"{motion['n_targets']} targets, quintic segments within {motion['margin']:g} of the "
                             "joint limits" + (f" and {tq['margin']:g} of the motors' {tq['which']} torques"
                                               if tq["timing"] and not tq["infeasible"] else "")))
    pl = motion.get("planning", {})
    if "trajectory_min_clearance_m" in pl:
        at = pl["trajectory_min_clearance_at"]
        rows.append(Headline("minimum clearance along the planned motion", "m", None, pl["trajectory_min_clearance_m"],
                             f"{at['body']} to {at['obstacle']} at t = {at['t_s']:.2f} s (reference trajectory; the FMU "
                             f"check reports it along the simulated path); {pl.get('planned', 0)} of "
                             f"{len(pl['segments'])} segments planned around obstacles"))
    if "skipped" not in tq:
        rows += [
            Headline("peak joint torque of the motion / motor limit", "-", None, tq["peak_ratio"],
                     f"joint {tq['peak_joint']} at t = {tq['peak_t_s']:.2f} s, {tq['which']} torque limits of {case.arm}"),
            Headline("mechanical energy of the motion", "J", None, tq["energy_J"],
                     "int sum |tau qd| dt over the trajectory table (no regeneration)"),
        ]
    rows.append(Headline("FMU co-simulated trajectories passed", "-", None,
                         sum(1 for t in fmu["trajectories"] if t["passed"]),
                         "; ".join(f"{t['name']}: {t['reason']}" for t in fmu["trajectories"])
                         or "no trajectory to co-simulate"))
    return rows


PRIMARY_RULE = ("Primary: the reachability of the arm file's design and of the chosen design, the chosen design's "
                "objectives, its torque margin and the FMU verdict of its motion. Not primary: the target count "
                "(an input), the start comparison, the generation count, the motion's duration and energy.")


def primary(optimum: Mapping) -> tuple[str, ...]:
    """Primary rows of a case, most important first (pipeline.core.summary.with_primary)."""
    return ("reachability of the initial design", "reachability of the chosen design",
            *(f"{n} of the chosen design" for n in optimum["objectives"]),
            "peak torque / motor limit of the chosen design's motion set", "peak joint torque of the motion",
            "FMU co-simulated trajectories passed")


def assumptions(case: Case, task: Mapping, motion: Mapping) -> list[str]:
    e = case.reach.escalation
    out = [f"Task file {case.task}: {task['source']}.",
           f"Random streams keyed by {' / '.join(case.namespace)} (task space, IK restarts, NSGA-II, motion sample).",
           "Posture-free reach: a target is solved in the first search band that admits an IK solution; "
           "reached = solved within the task's acceptable bound (pipeline/toolkit/reach.py).",
           f"IK: {case.reach.restarts} seeded restarts, {case.reach.max_iter} iterations, "
           f"{case.reach.tol_pos_m * 1e3:g} mm / {case.reach.tol_rot_deg:g} deg tolerances; "
           f"warm starts {'on' if case.reach.warm_start else 'off'}.",
           (f"Reach escalation: a target the first pass misses gets up to {e.max_starts} more IK starts (postures of "
            f"its {e.neighbours} nearest solved targets, the previous design's, then seeded random ones"
            + (", each turned about the arm's base axis towards the target" if e.align_base else "")
            + "); a target beyond the design's largest reach or rejected by the pre-filter is proven unreachable. "
            "Where targets stay unsettled at the budget, the reached share is a lower bound."
            if e.max_starts > 0 else "No reach escalation (reach.escalation.max_starts 0): the reached share is a "
            "lower bound."),
           (f"Collision-free reach: the arm's capsules ({_collision_source(case)}) against the task file's obstacles "
            f"and each other (non-adjacent bodies); a reached target whose posture collides gets up to "
            f"{case.reach.collision_tries} further postures (seeded random starts)."
            if case.reach.collision else "No collision check (reach.collision.check false): kinematic reach only."),
           "Motions: home = zero posture clipped to the limits; targets visited nearest first, each "
           "pre-approach -> target -> pre-approach; the FMU check's joint limits scaled by the margin."]
    if case.sweep:
        sw = case.sweep
        base = "; ".join(f"{k} file {sw[f'base_{k}']}" for k in ("task", "arm") if sw.get(f"base_{k}"))
        over = "; ".join(f"{where}: " + ", ".join(f"{f} = {v!r}" for f, v in fields.items())
                         for where, fields in (sw.get("overrides") or {}).items())
        out.append(f"Case of design sweep {sw['name']}" + (f", derived from the {base}" if base else "")
                   + (f"; overrides {over}" if over else "") + ".")
    tq = motion["torque"]
    if "skipped" in tq:
        out.append(f"Joint torques skipped: {tq['skipped']}.")
    else:
        out.append(f"Joint torques: inverse dynamics of {case.arm}'s inertial data (construction model, payload "
                   f"{tq['payload_kg']:g} kg) against its motors' {case.motion.torque.which} torques; "
                   + (f"segments lengthened until every torque is within {case.motion.torque.margin:g} of its limit."
                      if case.motion.torque.use else "timing by the kinematic limits only (torque_limits.use false)."))
    pl = motion.get("planning", {})
    out.append("Motions: every straight joint-space segment is checked against the task's obstacles (with margins) "
               "and, where it enters one, planned around it with the native OMPL driver "
               f"({pl.get('planner', 'RRTConnect')}), shortcut, then timed by the same limits."
               if pl.get("use") else "Motions are straight joint-space segments (motion.planning.use false): "
               "their clearance is reported, not planned.")
    if motion["tool_samples_in_keep_out"]:
        out.append(f"The tool path enters keep-out volume(s) {motion['keep_out_hit']} at "
                   f"{motion['tool_samples_in_keep_out']} samples (a volume the planner's capsules may touch "
                   "within the margin, or a segment the planner did not solve).")
    return out


def _collision_source(case: Case) -> str:
    from casadi_models.arm_files import load_arm
    return f"{case.arm}: {load_arm(case.arm).collision_model().source}"


def alerts(case: Case, optimum: Mapping, motion: Mapping, fmu: Mapping) -> list[str]:
    out = [f"{t['name']} failed the FMU check: {t['reason']}" for t in fmu["trajectories"] if not t["passed"]]
    if motion.get("empty"):
        out.append(f"no motion planned: {motion['empty']}")
    for f in motion.get("planning", {}).get("failed", []):
        out.append(f"motion segment {f['segment']} ({f['from']} -> {f['to']}) not planned ({f['outcome']}): its straight "
                   f"line keeps clearance {f['straight_clearance_m']:.4g} m")
    tq = motion["torque"]
    if tq.get("infeasible"):
        out.append(f"torque-aware timing refused (kinematic timing kept): {tq['infeasible']}")
    if "skipped" not in tq and tq["peak_ratio"] > 1:
        out.append(f"the motion needs {tq['peak_ratio']:.3g} x the {tq['which']} torque of joint {tq['peak_joint']}")
    if optimum["optimiser"].get("beta") is not None and not optimum["converged_at"]:
        out.append(f"NSGA-II reached its generation cap ({optimum['optimiser']['n_gen']}) before the beta rule "
                   f"(beta = {optimum['optimiser']['beta']:g}) was met")
    st = optimum.get("start")
    if st and not st["front_dominates_or_equals"]:
        out.append("the optimiser lost to the start: no design of the front is at least as good as the arm file's "
                   f"design in every objective ({_values(st['objectives'], st['initial'])})"
                   + ("" if st["initial_in_bounds"] else "; the arm file's design lies outside the design bounds "
                      "(its clipped copy entered the first population)"))
    if st and st["chosen_dominated_by_initial"]:
        out.append("the chosen design is dominated by the arm file's design "
                   f"({_values(st['objectives'], st['chosen'])} against {_values(st['objectives'], st['initial'])})")
    r = optimum.get("reach", {}).get("designs", {}).get("chosen")
    if r and r["unsettled"]:
        k = r["unsettled"]
        out.append(f"reach of the chosen design is a lower bound: {k} target{'s' if k != 1 else ''} neither reached "
                   f"nor proven unreachable after {case.reach.escalation.max_starts} extra IK starts each")
    return out


def write_case_summary(path, case: Case, run_name: str, seed: int, task: Mapping, optimum: Mapping,
                       motion: Mapping, fmu: Mapping) -> dict[str, Any]:
    runtime = sum(float(x.get("runtime_s", 0.0)) for x in (task, optimum, motion, fmu))
    details = {"case": case.name, "arm": case.arm, "task": task, "initial": optimum["initial"],
               "chosen": optimum["chosen"], "reference_designs": optimum["reference_designs"],
               "front_size": optimum["front_size"], "n_evaluations": optimum["n_evaluations"],
               "optimise_runtime_s": optimum.get("runtime_s"),
               "motion": {k: motion.get(k) for k in ("n_targets", "duration_s", "kinematic_duration_s",
                                                     "tool_samples_in_keep_out", "torque", "empty")},
               "start": optimum.get("start"), "reach": optimum.get("reach"),
               "motion_set": optimum.get("motion_set"),
               "fmu": [{k: t.get(k) for k in ("name", "passed", "reason", "max_tool_position_error_m")}
                       for t in fmu["trajectories"]]}
    if case.sweep:  # a case of a design sweep: where its derived files come from
        details["sweep"] = case.sweep
    return write_summary(path, study=STUDY, config_name=run_name, seed=seed, runtime_s=runtime,
                         headline=with_primary(headline(case, task, optimum, motion, fmu), primary(optimum),
                                               strict=False),
                         primary_rule=PRIMARY_RULE, details=details,
                         assumptions=assumptions(case, task, motion), alerts=alerts(case, optimum, motion, fmu),
                         method=(f"Case {case.name}: arm {case.arm} and task {case.task} as data. Seeded targets from "
                                 "the task file; posture-free reachability through the batched IK engine; NSGA-II over "
                                 f"the arm file's design variables minimising/maximising {', '.join(case.objectives)}; "
                                 "quintic motions of the chosen design through a seeded sample of reached targets, "
                                 "co-simulated through the arm_servo FMU."))
