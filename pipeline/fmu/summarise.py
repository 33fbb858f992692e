"""``results/fmu_check/summary.json``, the combined pass/fail table and the torque table."""
from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path
from typing import Any

from pipeline.fmu.servo.check import pass_fail_table
from pipeline.fmu.dynamics.check import torque_table
from pipeline.core.summary import Headline, with_primary, write_summary
from pipeline.core.io import read_json

METHOD = """
Each arm becomes a Co-Simulation FMU (FMI 2.0) compiled with gcc from the sources in
fmus/arm_servo: per joint a servo with a capped-velocity position loop and a capped-acceleration
velocity loop, and the tool pose from C code that CasADi generates from the pipeline's own DH
transforms. The FMU is validated with fmpy, its tool pose compared with the pipeline's FK and its
response with an independent scipy integration (the stored reference result). Every planned
trajectory listed in the configured manifests is then co-simulated with fmpy on one instance,
recording joint and tool tracking errors, the error at every pick instant and the first time each
limit flag is raised; a trajectory passes when no flag is raised and every error is within tolerance.
Every study publishes a manifest: apple_pick's picking sequences, tomato_harvest's designed arm picking
seeded bunches, tomato_prune's PRRPR arm pruning seeded branches and vine_prune's OMPL Test 1 paths,
each a chain of jtraj quintics with limit-keeping timing (pipeline.toolkit.motion); the summary has a
row block per study.
Torque verdicts: each arm also becomes an arm_dynamics FMU (FMI 2.0 and 3.0 from fmus/arm_dynamics):
M(q) qdd + C(q, qd) qd + g(q) + friction = tau with the reflected rotor inertia in M, M, h and g generated
as C by CasADi from the pipeline's own recursive Newton-Euler algorithm, a computed-torque (or PD + gravity)
controller tracking the planned q, qd, qdd and each joint's torque saturated at its motor's peak. It is
verified per arm (static postures against the CasADi gravity torques, total energy in free motion, FMI 2.0
against FMI 3.0, fmpy and fmutool validation). Every trajectory is co-simulated through it, started on the
plan; per joint the peak torque demand is compared with the motor's peak torque (first saturation time),
the RMS torque with its rated torque and the peak speed with its maximum; a trajectory passes when no
demand exceeds a peak torque and no joint exceeds its motor's speed.
"""

ASSUMPTIONS = [
    "Joint dynamics are a cascade P position / P velocity servo with the velocity command's "
    "derivative as feedforward and saturation of velocity command and acceleration; the papers "
    "give no drive model (fmus/arm_servo/README.md).",
    "Joint velocity and acceleration limits (config fmu_check.limits) are assumed: Guo et al. 2023 "
    "state only a 1.5 m/s arm speed in the picking test, no joint limits.",
    "Within a communication step the FMU holds the reference as a second-order Taylor expansion "
    "of the (q_ref, qd_ref, qdd_ref) it was given at the step start.",
    "Limit flags are reported at communication-step resolution: the first flagged output time is the "
    "end of the step in which the condition first held.",
    "Torques: rigid bodies, motors and payloads of the arm files' dynamics blocks (construction models for "
    "the paper arms, which publish no inertial data; casadi_models/inertia.py); torque verdicts under the "
    "configured controller (fmu_check.dynamics) started on the trajectory, so they measure the torque the "
    "plan needs (computed torque: the inverse dynamics of the plan), not a drive's transient.",
    "Motor limits are joint-side peak and rated torques and speeds of the arm files' motor rows (assumed "
    "servo classes for the paper arms); the RMS/rated ratio is reported, not a pass criterion (a single "
    "motion is shorter than a motor's thermal time constant).",
    "Pass limits (config fmu_check.tolerances) are assumptions: 2 mm at pick points for a 72 mm apple, "
    "applied alike to the tomato pick and the pruning cut points.",
    "The motions of tomato_harvest, tomato_prune and vine_prune are beyond their papers (none plans "
    "timed motions): jtraj quintics through IK solutions or OMPL path waypoints, timed to keep the joint "
    "and tool limits assumed in each study's motions.limits (config).",
    "Home postures (assumed, no paper gives one): tomato7's zero posture; PRRPR at slide 1 cm, "
    "shoulder 5 deg, telescope 1 cm, roll 90 deg; Prubot the Test 2 start of vine_planning. Transfers "
    "between targets are joint-space quintics, planned around the plant with OMPL where the straight "
    "segment is not free (tomato_harvest: the bunch's main stem; tomato_prune: the branch; codesign: the "
    "task file's obstacles; vine_prune: its planners' segments); every co-simulated path is checked "
    "for its clearance to the manifest's scene (none in the papers).",
]


def _worst(quantity: str, unit: str, rows: list[dict[str, Any]], key: str) -> Headline:
    """Largest ``key`` over ``rows`` with the trajectory it comes from in the note (ours None if no rows)."""
    have = [r for r in rows if r.get(key) is not None]
    if not have:
        return Headline(quantity, unit, None, None, "")
    r = max(have, key=lambda r: r[key])
    return Headline(quantity, unit, None, r[key], f"worst: {r['name']}")


def study_rows(check: dict[str, Any]) -> list[Headline]:
    """Headline rows of one study's check: trajectories passed and its worst tool errors."""
    study, rows = check["study"], check["trajectories"]
    ok = [r for r in rows if r["status"] == "ok"]
    passed = sum(bool(r["passed"]) for r in rows)
    worst = _worst(f"{study}: max tool position error during motion", "m", ok, "max_tool_position_error_m")
    pick = _worst(f"{study}: max tool position error at pick/cut points", "m", ok, "max_pick_position_error_m")
    dur = sum(r.get("duration_s", 0.0) for r in ok)
    note = f"of {len(rows)} trajectories of arm {check['arm']} ({dur:.1f} s of motion)"
    failed = [f"{r['name']} ({r.get('reasons', [r['reason']])[0]})" for r in rows if not r["passed"]]
    if failed:
        note += f"; failed: {'; '.join(failed)}"
    out = [Headline(f"{study}: trajectories passed", "count", None, float(passed), note), worst, pick]
    cl = [r for r in ok if (r.get("clearance") or {}).get("min_clearance_m") is not None]
    if cl:   # the manifest's scene (collision block): the simulated path's clearance
        r = min(cl, key=lambda r: r["clearance"]["min_clearance_m"])
        c = r["clearance"]
        out.append(Headline(f"{study}: smallest clearance along the simulated paths", "m", None, c["min_clearance_m"],
                            f"worst: {r['name']}, {c['min_clearance_body']} to {c['min_clearance_obstacle']} at "
                            f"t = {c['min_clearance_t_s']:.2f} s (surface distance less the margin; < 0 fails)"))
    return [h for h in out if h.ours is not None]


def torque_rows(check: dict[str, Any]) -> list[Headline]:
    """Headline rows of one study's torque check: trajectories within the motors' limits, worst ratio."""
    study, rows = check["study"], check["trajectories"]
    ok = [r for r in rows if r["status"] == "ok"]
    passed = sum(bool(r["passed"]) for r in rows)
    note = f"of {len(rows)} trajectories of arm {check['arm']}, {check['controller'].replace('_', ' ')} control"
    failed = [f"{r['name']} ({r['reasons'][0]})" for r in rows if not r["passed"]]
    if failed:
        note += f"; beyond a limit: {'; '.join(failed)}"
    out = [Headline(f"{study}: trajectories within motor torque and speed limits", "count", None, float(passed), note)]
    if ok:
        r = max(ok, key=lambda r: r["max_peak_ratio"])
        j = int(max(range(len(r["peak_ratio"])), key=lambda i: r["peak_ratio"][i]))
        out.append(Headline(f"{study}: max torque demand / motor peak torque", "ratio", None, r["max_peak_ratio"],
                            f"worst: {r['name']}, joint {j + 1} ({r['peak_torque'][j]:.4g} of "
                            f"{r['peak_limit'][j]:.4g} {r['joint_units'][j]})"))
    return out


def _worst_joint(quantity: str, rows: list[dict[str, Any]], key: str, per_joint: str) -> Headline:
    """Largest ``key`` ratio over ``rows`` with trajectory and joint in the note."""
    if not rows:
        return Headline(quantity, "ratio", None, None, "")
    r = max(rows, key=lambda r: r[key])
    j = int(max(range(len(r[per_joint])), key=lambda i: r[per_joint][i]))
    return Headline(quantity, "ratio", None, r[key], f"worst: {r['name']}, joint {j + 1}")


def dynamics_rows(torques: list[dict[str, Any]], dyn_verifies: list[dict[str, Any]]) -> list[Headline]:
    """Headline rows of the torque verdicts over every study, and of the dynamics FMUs' verification."""
    rows = [dict(r, name=f"{c['study']}/{r['name']}") for c in torques for r in c["trajectories"]]
    ok = [r for r in rows if r["status"] == "ok"]
    passed = [r for r in rows if r["passed"]]
    failed = [f"{r['name']} ({r['reasons'][0]})" for r in rows if not r["passed"]]
    # The model check is exact only while no joint saturates (a saturated joint leaves the plan).
    free = [r for r in ok if not r["saturated"]]
    out = [
        Headline("trajectories within motor torque and speed limits (dynamics FMU)", "count", None,
                 float(len(passed)), (f"of {len(rows)} co-simulated. "
                                      + (f"Beyond a limit: {'; '.join(failed)}." if failed else "")).strip()),
        _worst_joint("max torque demand / motor peak torque, all trajectories", ok, "max_peak_ratio", "peak_ratio"),
        _worst_joint("max RMS torque / motor rated torque, all trajectories", ok, "max_rms_ratio", "rms_ratio"),
        _worst_joint("max joint speed / motor maximum speed, all trajectories", ok, "max_speed_ratio", "speed_ratio"),
        _worst("dynamics FMU: applied torque vs CasADi inverse dynamics of its own q, qd, qdd, "
               "max difference / peak torque", "ratio", ok, "plant_difference_ratio"),
        _worst("dynamics FMU: torque demand vs CasADi inverse dynamics of the plan (unsaturated "
               "trajectories), max difference / peak torque", "ratio", free, "id_difference_ratio"),
    ]
    if out[-1].ours is not None:  # say what the second model check measures
        out[-1] = replace(out[-1], note=out[-1].note + "; an output at t_k+1 uses the reference held from t_k, so "
                          "this is about M x (change of qdd_ref in one communication step), not a model error")
    if dyn_verifies:
        worst = lambda key: max(dyn_verifies, key=key)  # noqa: E731
        v = worst(lambda v: v["static_error_rel"])
        out.append(Headline("dynamics FMU: held torque vs CasADi gravity torques, max relative difference", "ratio",
                            None, v["static_error_rel"], f"{len(dyn_verifies)} arms, worst {v['arm']}; tolerance "
                            f"{v['tolerance']['static_rel']:g}"))
        v = worst(lambda v: v["energy"]["drift_ratio"])
        out.append(Headline("dynamics FMU: energy drift in free motion / max kinetic energy", "ratio", None,
                            v["energy"]["drift_ratio"], f"{len(dyn_verifies)} arms, worst {v['arm']} "
                            f"({v['energy']['drift_J']:.3g} J over {v['energy']['duration_s']:g} s); tolerance "
                            f"{v['tolerance']['energy_rel']:g}"))
        v = worst(lambda v: v["fmi2_vs_fmi3_max_difference"])
        out.append(Headline("dynamics FMU: FMI 2.0 vs FMI 3.0, max output difference", "SI", None,
                            v["fmi2_vs_fmi3_max_difference"], f"{len(dyn_verifies)} arms"))
    return [h for h in out if h.ours is not None]


def _load(paths) -> list[dict[str, Any]]:
    return [read_json(p) for p in paths]


def summarise(checks: list[str], verifies: list[str], reference: str | None, skipped: list[str], out_json: str,
              out_table: str, config_name: str, seed: int, torques: list[str] = (),
              dynamics_verifies: list[str] = (), out_torques: str | None = None,
              torque_skipped: dict[str, str] | None = None) -> dict[str, Any]:
    """Write the pass/fail and torque tables and the summary from the per-study checks (servo and
    torques) and the per-arm verifications (servo and dynamics FMUs).

    ``reference`` is None in a run without the scipy reference check (a run of codesign cases
    only, config ``studies``); ``torque_skipped`` maps the FMU studies without a torque verdict
    to the reason (a kinematics-only arm), stated in the summary."""
    checks_d, ver_d = _load(checks), _load(verifies)
    ref = read_json(reference) if reference else None
    torque_skipped = dict(torque_skipped or {})
    torques_d, dyn_d = _load(torques), _load(dynamics_verifies)
    table = pass_fail_table(checks_d)
    Path(out_table).parent.mkdir(parents=True, exist_ok=True)
    table.to_csv(out_table, index=False, float_format="%.6g")
    ttable = torque_table(torques_d)
    if out_torques is not None:
        ttable.to_csv(out_torques, index=False, float_format="%.6g")
    rows = [dict(r, name=f"{c['study']}/{r['name']}") for c in checks_d for r in c["trajectories"]]
    ok = [r for r in rows if r["status"] == "ok"]
    passed = [r for r in rows if r["passed"]]
    failed = [f"{r['name']} ({r.get('reasons', [r['reason']])[0]})" for r in rows if not r["passed"]]
    note_none = "" if rows else "no trajectory manifest available yet: " + ", ".join(skipped)
    headline = [
        Headline("trajectories passed", "count", None, float(len(passed)),
                 (f"of {len(rows)} co-simulated. " + (f"Failed: {'; '.join(failed)}. " if failed else "")
                  + note_none).strip()),
        _worst("max joint tracking error (revolute), all trajectories", "rad", ok, "max_joint_error_rad"),
        _worst("max joint tracking error (revolute), passed trajectories", "rad", passed, "max_joint_error_rad"),
        _worst("max tool position error during motion", "m", ok, "max_tool_position_error_m"),
        _worst("max tool position error at pick points", "m", ok, "max_pick_position_error_m"),
        Headline("FMU vs scipy reference, max joint difference", "rad", None, ref["fmu_vs_reference"]["q"] if ref else None,
                 f"tolerance {ref['tolerance']['q']:g} rad" if ref else ""),
        Headline("FMU FK vs pipeline FK, max pose difference", "m", None,
                 max((v["fk_max_error"] for v in ver_d), default=None), f"{len(ver_d)} arms"),
    ]
    headline = [h for h in headline if h.ours is not None]  # rows without a value yet (no trajectories)
    headline += [h for c in checks_d for h in study_rows(c)]
    dyn = dynamics_rows(torques_d, dyn_d)
    if torque_skipped and dyn and dyn[0].quantity.startswith("trajectories within"):
        dyn[0] = replace(dyn[0], note=(dyn[0].note + " No torque verdict for " + "; ".join(
            f"{k}: {v}" for k, v in torque_skipped.items()) + ".").strip())
    headline += dyn
    headline += [h for c in torques_d for h in torque_rows(c)]
    details = {
        "trajectories": table.astype(object).where(table.notna(), None).to_dict(orient="records"),
        "torques": ttable.astype(object).where(ttable.notna(), None).to_dict(orient="records"),
        "dynamics_verification": {v["arm"]: {k: v[k] for k in ("static_error_rel", "energy", "fmi2_vs_fmi3_max_difference",
                                                               "validate_fmu_problems", "checks", "passed")}
                                  for v in dyn_d},
        "dynamics_fmus": {v["arm"]: v["fmu"] for v in dyn_d},
        "verification": {v["arm"]: {k: v[k] for k in ("validate_fmu_problems", "fk_max_error", "passed")} for v in ver_d},
        "reference": ref,
        "skipped_manifests": skipped,
        **({"skipped_torque_checks": torque_skipped} if torque_skipped else {}),
        "fmus": {v["arm"]: v["fmu"] for v in ver_d},
    }
    if ref is None:
        del details["reference"]  # no reference check in this run
    runtime = sum(c.get("runtime_s", 0.0) for c in checks_d + ver_d + torques_d + dyn_d)
    # Failed co-simulations, trajectories beyond a motor's limit and failed FMU verifications go
    # to the reports' overview.
    alerts = [f"trajectory {f} failed the FMU check" for f in failed]
    alerts += [f"FMU of {v['arm']} failed its verification" for v in ver_d if not v["passed"]]
    alerts += [f"trajectory {c['study']}/{r['name']} exceeds a motor limit: {r['reasons'][0]}"
               for c in torques_d for r in c["trajectories"] if not r["passed"]]
    alerts += [f"dynamics FMU of {v['arm']} failed its verification: "
               f"{[k for k, ok in v['checks'].items() if not ok]}" for v in dyn_d if not v["passed"]]
    return write_summary(out_json, study="fmu_check", config_name=config_name, seed=seed, runtime_s=runtime,
                         headline=with_primary(headline, PRIMARY, strict=False), details=details,
                         assumptions=ASSUMPTIONS, method=METHOD, alerts=alerts, primary_rule=PRIMARY_RULE)


# Primary rows, most important first (pipeline.core.summary.with_primary).
PRIMARY_RULE = ("Primary: the trajectories passed over all studies, the worst tool error, the trajectories within "
                "the motors' limits and the two FMU verifications (against scipy and the pipeline's FK). Not "
                "primary: the per-study and per-trajectory rows (each study's own section shows them) and the "
                "dynamics FMU's numerical self-checks.")
PRIMARY = ("trajectories passed$", "max tool position error during motion$",
           "trajectories within motor torque and speed limits (dynamics FMU)", "FMU vs scipy reference",
           "FMU FK vs pipeline FK")
