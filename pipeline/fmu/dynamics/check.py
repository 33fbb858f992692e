"""Torque verdicts: every planned trajectory co-simulated through its arm's arm_dynamics FMU.

Each trajectory of a study's manifest (the same manifests as the servo check,
:mod:`pipeline.fmu.servo.check`) drives the dynamics FMU, started on the trajectory, with the
configured controller. Per joint the check reports the peak torque demand against the
motor's peak torque (ratio, first saturation time), the RMS torque against its rated
torque and the peak speed against its maximum; a trajectory passes when no joint's demand
exceeds its peak torque and no joint exceeds its motor's speed. As a model check, the
FMU's torques are compared with the CasADi inverse dynamics along the plan
(:meth:`casadi_models.dynamics.Dynamics.inverse_dynamics`), which they equal under
computed-torque control while no joint saturates.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from casadi_models import load_arm
from casadi_models.arm import Arm
from casadi_models.dynamics import Dynamics, build_dynamics, torque_limits, torque_usage
from pipeline.fmu.servo.check import ManifestError, clearance_along, load_reference, read_manifest
from pipeline.fmu.dynamics.model import FLAGS, SIGNALS, DynamicsSettings, dynamics_parameters
from pipeline.fmu.servo.model import POSE_NAMES
from pipeline.fmu.simulate import FMUInstance

log = logging.getLogger("pipeline.fmu.dynamics.check")


@dataclass
class DynResult:
    """Outcome of one co-simulation of the dynamics FMU.

    ``ok`` False: the FMU returned an error (``message``, last time reached ``t_fail`` [s]).
    ``t`` (k,) [s]; ``signals`` name -> (k, n) for q, qd, qdd, tau, tau_cmd, load,
    motor_torque, motor_speed, sat_time (units in :mod:`pipeline.fmu.dynamics.model`);
    ``pose`` (k, 12); ``flags`` tau_sat, speed_limit -> (k, n) bool.
    """

    ok: bool
    message: str = ""
    t_fail: float | None = None
    t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    signals: dict[str, np.ndarray] = field(default_factory=dict)
    pose: np.ndarray = field(default_factory=lambda: np.zeros((0, 12)))
    flags: dict[str, np.ndarray] = field(default_factory=dict)


class DynamicsFMU(FMUInstance):
    """One extracted, instantiated arm_dynamics FMU (FMI 2.0 or 3.0), reused for many simulations."""

    def __init__(self, fmu_path: str | Path):
        super().__init__(fmu_path)
        k = range(1, self.n + 1)
        self.outputs = ([f"{s}{j}" for s in SIGNALS for j in k] + list(POSE_NAMES)
                        + [f"{f}{j}" for f in FLAGS for j in k])

    def simulate(self, t: np.ndarray, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray,
                 start_values: dict[str, float | int], step: float) -> DynResult:
        """Co-simulate reference arrays (k,), (k, n) x 3 from t[0] to t[-1] at communication step ``step`` [s]."""
        res, msg, t_last = self.run(t, q, qd, qdd, start_values, step)
        if res is None:
            return DynResult(ok=False, message=msg, t_fail=t_last)
        cols = lambda v: np.column_stack([res[f"{v}{j}"] for j in range(1, self.n + 1)])  # noqa: E731
        return DynResult(ok=True, t=np.asarray(res["time"], dtype=float), signals={s: cols(s) for s in SIGNALS},
                         pose=np.column_stack([res[p] for p in POSE_NAMES]),
                         flags={f: cols(f).astype(bool) for f in FLAGS})


def _interp(t_new: np.ndarray, t: np.ndarray, A: np.ndarray) -> np.ndarray:
    return np.column_stack([np.interp(t_new, t, A[:, i]) for i in range(A.shape[1])])


def _first_true(t: np.ndarray, F: np.ndarray) -> list[float | None]:
    return [float(t[np.argmax(F[:, i])]) if F[:, i].any() else None for i in range(F.shape[1])]


def assess_torques(sim: DynResult, ref: tuple[np.ndarray, ...], arm: Arm, p: np.ndarray, dyn: Dynamics,
                   settings: DynamicsSettings) -> dict[str, Any]:
    """Per-joint torque and speed usage, the verdict and the model check of one simulation.

    ``ref`` is the planned (t, q, qd, qdd). Torque numbers are joint side [N m, N for a
    prismatic joint]; ``peak_ratio`` is the largest |tau_cmd| / tau_peak (the FMU's
    ``load``, evaluated at every internal sub-step).
    """
    if not sim.ok:
        return {"status": "fmu_error", "passed": False, "reason": f"FMU error at t = {sim.t_fail:.6g} s: {sim.message}",
                "reasons": [f"FMU error: {sim.message}"], "t_fail_s": sim.t_fail}
    t, q, qd, qdd = ref
    S = sim.signals
    rated, peak = torque_limits(arm)
    vmax = np.array([m.max_speed for m in arm.dynamics.motors])
    use = torque_usage(arm, sim.t, S["tau"])
    peak_ratio = S["load"].max(axis=0)
    sat = S["sat_time"][-1]
    first_sat = [float(x) if x >= 0 else None for x in sat]
    speed = np.abs(S["qd"]).max(axis=0)
    prismatic = np.array([j.type == "P" for j in arm.joints])
    err = np.abs(S["q"] - _interp(sim.t, t, q))
    # Model checks. (1) The plant equation: the CasADi inverse dynamics (rotor inertia and
    # friction included) of the FMU's own q, qd, qdd equals its applied torque (roundoff).
    plant = np.abs(dyn.inverse_dynamics(S["q"], S["qd"], S["qdd"], p) - S["tau"]).max(axis=0) / peak
    # (2) The torque demand against the inverse dynamics of the plan at the plan's samples. Not
    # exact: an output at t_k+1 is computed with the reference held from t_k (qdd_ref of t_k),
    # so it differs by about M (qdd_ref(t_k+1) - qdd_ref(t_k)), i.e. O(M x jerk x step).
    good = np.all(np.isfinite(q) & np.isfinite(qd) & np.isfinite(qdd), axis=1)
    tau_id = dyn.inverse_dynamics(q[good], qd[good], qdd[good], p)
    tau_fmu = _interp(t[good], sim.t, S["tau_cmd"])
    id_diff = np.abs(tau_fmu - np.atleast_2d(tau_id)).max(axis=0) / peak
    out = {
        "status": "ok", "duration_s": float(t[-1] - t[0]), "n_steps": int(sim.t.size - 1),
        "controller": settings.controller,
        "joint_units": ["N" if P else "N m" for P in prismatic],
        "peak_torque": (peak_ratio * peak).tolist(), "peak_limit": peak.tolist(), "peak_ratio": peak_ratio.tolist(),
        "rms_torque": use["rms"].tolist(), "rated_torque": rated.tolist(), "rms_ratio": use["rms_ratio"].tolist(),
        "peak_speed": speed.tolist(), "max_speed": vmax.tolist(), "speed_ratio": (speed / vmax).tolist(),
        "first_saturation_s": first_sat,
        "first_speed_limit_s": _first_true(sim.t, sim.flags["speed_limit"]),
        "max_peak_ratio": float(peak_ratio.max()), "max_rms_ratio": float(use["rms_ratio"].max()),
        "max_speed_ratio": float((speed / vmax).max()),
        "max_joint_error_rad": float(err[:, ~prismatic].max()) if (~prismatic).any() else None,
        "max_joint_error_m": float(err[:, prismatic].max()) if prismatic.any() else None,
        "plant_difference_ratio": float(plant.max()),
        "id_difference_ratio": float(id_diff.max()),
        "saturated": any(x is not None for x in first_sat),
    }
    out["reasons"] = _reasons(out)
    out["passed"] = not out["reasons"]
    out["reason"] = "; ".join(out["reasons"]) or "within every motor's peak torque and speed"
    return out


def _reasons(r: dict[str, Any]) -> list[str]:
    why = []
    over = [(i + 1, x) for i, x in enumerate(r["peak_ratio"]) if x > 1.0]
    if over:
        j, x = max(over, key=lambda h: h[1])
        times = [(i + 1, tt) for i, tt in enumerate(r["first_saturation_s"]) if tt is not None]
        first = min(times, key=lambda h: h[1]) if times else None
        why.append(f"torque demand beyond the peak torque on joint(s) {[h[0] for h in over]} (worst joint {j}: "
                   f"{x:.3g} x peak" + (f"; first saturation joint {first[0]} at t = {first[1]:.3f} s)" if first else ")"))
    fast = [(i + 1, tt) for i, tt in enumerate(r["first_speed_limit_s"]) if tt is not None]
    if fast:
        j, tt = min(fast, key=lambda h: h[1])
        why.append(f"motor speed beyond its maximum on joint(s) {[h[0] for h in fast]}, first joint {j} at t = {tt:.3f} s")
    return why


def check_torques(manifest: str | Path, fmu_paths: dict[str, str], settings: DynamicsSettings,
                  step: float) -> tuple[dict[str, Any], dict[str, DynResult]]:
    """Co-simulate every trajectory of ``manifest`` through its arm's dynamics FMU.

    ``fmu_paths`` maps arm name -> dynamics FMU. Returns (record, simulations by name).
    """
    m = read_manifest(manifest)
    if m["arm"] not in fmu_paths:
        raise ManifestError(f"{manifest}: field 'arm': {m['arm']!r} has no dynamics FMU; built arms: "
                            f"{sorted(fmu_paths)} (config fmu_check.dynamics.arms)")
    arm = load_arm(m["arm"])
    try:
        p = arm.design_vector(m["design"])
    except ValueError as exc:
        raise ManifestError(f"{manifest}: field 'design': {exc}") from None
    dyn = build_dynamics(arm, coriolis=False)
    results, sims = [], {}
    with DynamicsFMU(fmu_paths[m["arm"]]) as fmu:
        for tr in m["trajectories"]:
            ref = load_reference(tr, arm, manifest)
            t, q, qd, qdd = ref
            # Started on the trajectory; a non-finite start is left to the FMU's input check.
            start = dynamics_parameters(arm, settings, p, q0=np.nan_to_num(q[0]), qd0=np.nan_to_num(qd[0]))
            sim = fmu.simulate(t, q, qd, qdd, start, step)
            res = assess_torques(sim, ref, arm, p, dyn, settings)
            col = tr.get("collision", m.get("collision"))  # a trajectory's own scene, else the manifest's
            if sim.ok and col is not None:   # along the simulated (dynamic) path
                c = clearance_along(sim.t, sim.signals["q"], arm, p, col)
                c.pop("clearance_m")
                res["clearance"] = c
                if c["first_contact_t_s"] is not None:
                    res["reasons"].append(f"enters obstacle {c['first_contact_obstacle']} (with its margin) with "
                                          f"{c['first_contact_body']} at t = {c['first_contact_t_s']:.3f} s")
                    res["passed"], res["reason"] = False, "; ".join(res["reasons"])
            res.update(name=tr["name"], file=tr["file"], description=tr.get("description", ""))
            log.info("%s/%s: %s (%s)", m["study"], tr["name"], "PASS" if res["passed"] else "FAIL", res["reason"])
            results.append(res)
            sims[tr["name"]] = sim
    return {"study": m["study"], "arm": m["arm"], "design": m["design"], "manifest": str(manifest),
            "communication_step_s": step, "controller": settings.controller, "natural_frequency_rad_s": settings.omega,
            "damping_ratio": settings.zeta, "trajectories": results}, sims


def worst_trajectory(check: dict[str, Any]) -> dict[str, Any] | None:
    """The co-simulated trajectory beyond a limit (else any) with the largest peak torque ratio (None if none ran)."""
    ok = [r for r in check["trajectories"] if r["status"] == "ok"]
    return max(ok, key=lambda r: (not r["passed"], r["max_peak_ratio"])) if ok else None


def torque_table(checks: list[dict[str, Any]]) -> pd.DataFrame:
    """One row per (study, trajectory, joint): peak and RMS torque against the motor's limits (SI units),
    the joint's verdict and its trajectory's (with the trajectory's reason)."""
    rows = []
    for c in checks:
        arm = load_arm(c["arm"])
        for r in c["trajectories"]:
            if r["status"] != "ok":
                rows.append({"study": c["study"], "trajectory": r["name"], "arm": c["arm"], "joint": None,
                             "joint_passed": False, "trajectory_passed": False, "trajectory_reason": r["reason"]})
                continue
            for i in range(arm.n):
                rows.append({
                    "study": c["study"], "trajectory": r["name"], "arm": c["arm"], "joint": i + 1,
                    "torque_unit": r["joint_units"][i],
                    "peak_torque": r["peak_torque"][i], "peak_limit": r["peak_limit"][i],
                    "peak_ratio": r["peak_ratio"][i], "rms_torque": r["rms_torque"][i],
                    "rated_torque": r["rated_torque"][i], "rms_ratio": r["rms_ratio"][i],
                    "speed_ratio": r["speed_ratio"][i], "first_saturation_s": r["first_saturation_s"][i],
                    # the joint's own verdict, beside the trajectory's (a joint within its limits
                    # on a trajectory that fails at another joint is not "passed" without a word)
                    "joint_passed": r["peak_ratio"][i] <= 1.0 and r["first_speed_limit_s"][i] is None,
                    "trajectory_passed": bool(r["passed"]), "trajectory_reason": r["reason"],
                })
    return pd.DataFrame(rows)


def simulated_torques(sims: dict[str, DynResult], arm: Arm) -> pd.DataFrame:
    """Long table of every successful simulation: trajectory, t, q, tau, tau_cmd, load per joint."""
    parts = []
    for name, s in sims.items():
        if not s.ok:
            continue
        cols = {"trajectory": name, "t": s.t}
        for v in ("q", "tau", "tau_cmd", "load"):
            cols.update({f"{v}{i + 1}": s.signals[v][:, i] for i in range(arm.n)})
        for f in FLAGS:
            cols.update({f"{f}{i + 1}": s.flags[f][:, i] for i in range(arm.n)})
        parts.append(pd.DataFrame(cols))
    return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame({"trajectory": [], "t": []})
