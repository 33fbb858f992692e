"""``results/<run>/codesign/<case>/summary.json``: one per case, the shared shape (study "codesign").

No paper publishes these designs, so every headline row has ``paper: null`` (verdict
``beyond``); the tomato_harvest case is checked against the tomato_harvest study instead
(``tests/test_codesign.py``)."""
from __future__ import annotations

from typing import Any, Mapping

from pipeline.core.summary import Headline, write_summary

from .settings import Case

STUDY = "codesign"


def headline(case: Case, task: Mapping, optimum: Mapping, motion: Mapping, fmu: Mapping) -> list[Headline]:
    ini, ch = optimum["initial"], optimum["chosen"]
    rows = [
        Headline("targets", "-", None, task["n_targets"], f"from {case.task} ({task['source']})"),
        Headline("reachability of the initial design (arm file)", "%", None, 100 * ini["reachability"]),
        Headline("reachability of the chosen design", "%", None, 100 * ch["reachability"],
                 f"weighted sum of normalised objectives, weights {list(case.weights)}"),
    ]
    for n, meta in optimum["objectives"].items():
        rows.append(Headline(f"{n} of the chosen design", meta["unit"], None, ch[n], f"{meta['sense']}imised"))
    for c in optimum["constraints"]:
        if c["name"] == "torque_feasible" and "motion_set_peak_torque" in ch:
            rows.append(Headline("peak torque / motor limit of the chosen design's motion set", "-", None,
                                 ch["motion_set_peak_torque"], f"constraint torque_feasible: <= {c['value']:g}; "
                                 f"home <-> {ch['motion_set_n_motions']} targets at kinematic timing"))
    rows += [
        Headline("NSGA-II generations run", "-", None, optimum["generations"],
                 f"converged at generation {optimum['converged_at']} (beta rule)" if optimum["converged_at"]
                 else f"generation cap {optimum['optimiser']['n_gen']} reached"),
        Headline("motion duration through the sampled targets", "s", None, motion["duration_s"],
                 f"{motion['n_targets']} targets, quintic segments within {motion['margin']:g} of the joint limits"
                 + (f" and {motion['torque']['margin']:g} of the motors' {motion['torque']['which']} torques"
                    if motion["torque"]["timing"] and not motion["torque"]["infeasible"] else "")),
        Headline("peak joint torque of the motion / motor limit", "-", None, motion["torque"]["peak_ratio"],
                 f"joint {motion['torque']['peak_joint']} at t = {motion['torque']['peak_t_s']:.2f} s, "
                 f"{motion['torque']['which']} torque limits of {case.arm}"),
        Headline("mechanical energy of the motion", "J", None, motion["torque"]["energy_J"],
                 "int sum |tau qd| dt over the trajectory table (no regeneration)"),
        Headline("FMU co-simulated trajectories passed", "-", None,
                 sum(1 for t in fmu["trajectories"] if t["passed"]),
                 "; ".join(f"{t['name']}: {t['reason']}" for t in fmu["trajectories"])),
    ]
    return rows


def assumptions(case: Case, task: Mapping, motion: Mapping) -> list[str]:
    out = [f"Task file {case.task}: {task['source']}.",
           f"Random streams keyed by {list(case.namespace)} (task space, IK restarts, NSGA-II, motion sample).",
           "Posture-free reach: a target is solved in the first search band that admits an IK solution; "
           "reached = solved within the task's acceptable bound (pipeline/toolkit/reach.py).",
           f"IK: {case.reach.restarts} seeded restarts, {case.reach.max_iter} iterations, "
           f"{case.reach.tol_pos_m * 1e3:g} mm / {case.reach.tol_rot_deg:g} deg tolerances; "
           f"warm starts {'on' if case.reach.warm_start else 'off'}.",
           "Motions: home = zero posture clipped to the limits; targets visited nearest first, each "
           "pre-approach -> target -> pre-approach; the FMU check's joint limits scaled by the margin.",
           f"Joint torques: inverse dynamics of {case.arm}'s inertial data (construction model, payload "
           f"{motion['torque']['payload_kg']:g} kg) against its motors' {case.motion.torque.which} torques; "
           + (f"segments lengthened until every torque is within {case.motion.torque.margin:g} of its limit."
              if case.motion.torque.use else "timing by the kinematic limits only (torque_limits.use false).")]
    if motion["tool_samples_in_keep_out"]:
        out.append(f"The planned tool path enters keep-out volume(s) {motion['keep_out_hit']} at "
                   f"{motion['tool_samples_in_keep_out']} samples: motions are not collision-planned (reported, not fixed).")
    return out


def write_case_summary(path, case: Case, run_name: str, seed: int, task: Mapping, optimum: Mapping,
                       motion: Mapping, fmu: Mapping) -> dict[str, Any]:
    runtime = sum(float(x.get("runtime_s", 0.0)) for x in (task, optimum, motion, fmu))
    details = {"case": case.name, "arm": case.arm, "task": task, "initial": optimum["initial"],
               "chosen": optimum["chosen"], "reference_designs": optimum["reference_designs"],
               "front_size": optimum["front_size"], "n_evaluations": optimum["n_evaluations"],
               "motion": {k: motion[k] for k in ("n_targets", "duration_s", "kinematic_duration_s",
                                                 "tool_samples_in_keep_out", "torque")},
               "motion_set": optimum.get("motion_set"),
               "fmu": [{k: t.get(k) for k in ("name", "passed", "reason", "max_tool_position_error_m")}
                       for t in fmu["trajectories"]]}
    alerts = [f"{t['name']} failed the FMU check: {t['reason']}" for t in fmu["trajectories"] if not t["passed"]]
    tq = motion["torque"]
    if tq["infeasible"]:
        alerts.append(f"torque-aware timing refused (kinematic timing kept): {tq['infeasible']}")
    if tq["peak_ratio"] > 1:
        alerts.append(f"the motion needs {tq['peak_ratio']:.3g} x the {tq['which']} torque of joint {tq['peak_joint']}")
    if optimum["optimiser"].get("beta") is not None and not optimum["converged_at"]:
        alerts.append(f"NSGA-II reached its generation cap ({optimum['optimiser']['n_gen']}) before the beta rule "
                      f"(beta = {optimum['optimiser']['beta']:g}) was met")
    return write_summary(path, study=STUDY, config_name=run_name, seed=seed, runtime_s=runtime,
                         headline=headline(case, task, optimum, motion, fmu), details=details,
                         assumptions=assumptions(case, task, motion), alerts=alerts,
                         method=(f"Case {case.name}: arm {case.arm} and task {case.task} as data. Seeded targets from "
                                 "the task file; posture-free reachability through the batched IK engine; NSGA-II over "
                                 f"the arm file's design variables minimising/maximising {list(case.objectives)}; "
                                 "quintic motions of the chosen design through a seeded sample of reached targets, "
                                 "co-simulated through the arm_servo FMU."))
