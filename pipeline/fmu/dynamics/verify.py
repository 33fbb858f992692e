"""Verification of one arm's arm_dynamics FMUs (FMI 2.0 and 3.0 from the same sources).

- ``fmpy.validate_fmu`` and the FMU Manipulation Toolbox's ``fmutool -check`` of both;
- static postures: holding a posture (computed torque, at rest on the reference), the
  FMU's torque equals the CasADi gravity torques g(q, p), at the nominal design and at
  the corners of the design box (the design is an FMU parameter: no rebuild);
- passive free motion (no control, no friction): total energy (kinetic + potential, by
  :meth:`casadi_models.dynamics.Dynamics.energy` of the FMU's states) is conserved;
- a quintic under computed torque: FMI 2.0 and FMI 3.0 outputs identical.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from fmpy.validation import validate_fmu

from casadi_models import load_arm
from casadi_models.arm import Arm
from casadi_models.dynamics import Dynamics, build_dynamics
from pipeline.fmu.dynamics.check import DynamicsFMU, DynResult
from pipeline.fmu.dynamics.model import DynamicsSettings, dynamics_parameters
from pipeline.fmu.servo.verify import fmutool_check
from pipeline.toolkit.sampling import rng_from, sample_joints

log = logging.getLogger("pipeline.fmu.dynamics.verify")


@dataclass(frozen=True)
class VerifySettings:
    """Sizes and stated tolerances of the verification (config ``fmu_check.dynamics.verify``).

    ``n_static`` postures per design; ``static_tolerance_rel``: largest |tau - g| relative to
    max(1, max |g|); ``energy_duration_s`` of free motion, communication step ``step_s``;
    ``energy_tolerance_rel``: largest |E(t) - E(0)| relative to the largest kinetic energy.
    """

    n_static: int
    static_tolerance_rel: float
    energy_duration_s: float
    energy_tolerance_rel: float
    step_s: float

    @classmethod
    def from_config(cls, section: dict[str, Any]) -> "VerifySettings":
        v = section["dynamics"]["verify"]
        return cls(n_static=v["n_static"], static_tolerance_rel=v["static_tolerance_rel"],
                   energy_duration_s=v["energy_duration_s"], energy_tolerance_rel=v["energy_tolerance_rel"],
                   step_s=section["communication_step_s"])


def hold(fmu: DynamicsFMU, arm: Arm, q: np.ndarray, settings: DynamicsSettings, p: np.ndarray | None = None,
         step: float = 1e-3) -> DynResult:
    """Hold posture ``q`` (n,) for one step under computed torque, starting at rest on it.

    The peak torques are lifted (1e9): a posture of a long design may need more than its motors
    give, and a saturated joint would sag during the step; here the model is checked, not the motors.
    """
    t = np.array([0.0, step])
    Q = np.repeat(np.asarray(q, float)[None, :], 2, axis=0)
    start = dynamics_parameters(arm, settings.with_controller("computed_torque"), p, q0=q)
    start.update({f"tau_peak{k + 1}": 1e9 for k in range(arm.n)})
    return fmu.simulate(t, Q, np.zeros_like(Q), np.zeros_like(Q), start, step)


def static_error(fmu: DynamicsFMU, arm: Arm, dyn: Dynamics, settings: DynamicsSettings, n: int,
                 seed: int) -> float:
    """Largest |FMU torque - g(q, p)| / max(1, max |g|) over ``n`` seeded postures per design."""
    rng = rng_from(seed, "fmu_dynamics_static", arm.name)
    lo, hi = arm.design_bounds
    worst = 0.0
    for p in [arm.p0] + ([lo, hi] if lo.size else []):
        for q in sample_joints(arm, n, rng, p):
            sim = hold(fmu, arm, q, settings, p)
            if not sim.ok:
                raise RuntimeError(f"dynamics FMU of {arm.name} failed holding {q.tolist()}: {sim.message}")
            g = dyn.gravity(q, p)
            err = np.abs(sim.signals["tau"] - g[None, :]).max() / max(1.0, float(np.abs(g).max()))
            worst = max(worst, float(err))
    return worst


def passive_energy(fmu: DynamicsFMU, arm: Arm, dyn: Dynamics, settings: DynamicsSettings, q0: np.ndarray,
                   duration: float, step: float) -> dict[str, float]:
    """Free motion from rest at ``q0`` (no control, no friction): energy drift [J] and its ratio."""
    t = np.arange(0.0, duration + 0.5 * step, step)
    Q = np.repeat(q0[None, :], t.size, axis=0)
    Z = np.zeros_like(Q)
    start = dynamics_parameters(arm, settings.with_controller("passive"), q0=q0, friction=False)
    sim = fmu.simulate(t, Q, Z, Z, start, step)
    if not sim.ok:
        raise RuntimeError(f"dynamics FMU of {arm.name} failed in free motion: {sim.message}")
    E = dyn.energy(sim.signals["q"], sim.signals["qd"])
    total = E.sum(axis=1)
    drift = float(np.abs(total - total[0]).max())
    return {"drift_J": drift, "max_kinetic_J": float(E[:, 0].max()), "initial_J": float(total[0]),
            "drift_ratio": drift / max(float(E[:, 0].max()), 1e-12), "duration_s": float(t[-1])}


def quintic(q0: np.ndarray, q1: np.ndarray, T: float, step: float) -> tuple[np.ndarray, ...]:
    """t, q, qd, qdd of a rest-to-rest quintic from q0 to q1 in T seconds sampled every ``step``."""
    t = np.arange(0.0, T + 0.5 * step, step)
    x = t / T
    s = 10 * x ** 3 - 15 * x ** 4 + 6 * x ** 5
    sd = (30 * x ** 2 - 60 * x ** 3 + 30 * x ** 4) / T
    sdd = (60 * x - 180 * x ** 2 + 120 * x ** 3) / T ** 2
    d = np.asarray(q1, float) - np.asarray(q0, float)
    return t, q0 + np.outer(s, d), np.outer(sd, d), np.outer(sdd, d)


def fmi_difference(fmu2: DynamicsFMU, fmu3: DynamicsFMU, arm: Arm, settings: DynamicsSettings,
                   q0: np.ndarray, q1: np.ndarray, step: float) -> float:
    """Largest difference of any output between the FMI 2.0 and 3.0 FMUs on one quintic."""
    t, q, qd, qdd = quintic(q0, q1, 1.0, step)
    start = dynamics_parameters(arm, settings.with_controller("computed_torque"), q0=q0)
    a, b = fmu2.simulate(t, q, qd, qdd, start, step), fmu3.simulate(t, q, qd, qdd, start, step)
    if not (a.ok and b.ok):
        raise RuntimeError(f"dynamics FMU of {arm.name} failed on the quintic: {a.message or b.message}")
    diffs = [np.abs(a.signals[k] - b.signals[k]).max() for k in a.signals]
    diffs += [np.abs(a.pose - b.pose).max(), np.abs(a.t - b.t).max()]
    diffs += [float((a.flags[k] != b.flags[k]).any()) for k in a.flags]
    return float(max(diffs))


def verify_dynamics_fmu(fmu_path: str | Path, fmu3_path: str | Path, arm_name: str, settings: DynamicsSettings,
                        vs: VerifySettings, seed: int) -> dict[str, Any]:
    """Every check of the module docstring on one arm's two FMUs, as a JSON-ready record."""
    arm = load_arm(arm_name)
    dyn = build_dynamics(arm, coriolis=False)
    rng = rng_from(seed, "fmu_dynamics_verify", arm.name)
    q0, q1 = sample_joints(arm, 2, rng)
    rec: dict[str, Any] = {"arm": arm_name, "fmu": str(fmu_path), "fmu3": str(fmu3_path)}
    rec["validate_fmu_problems"] = validate_fmu(str(fmu_path)) + validate_fmu(str(fmu3_path))
    rec["fmutool_check"] = {"fmi2": fmutool_check(fmu_path), "fmi3": fmutool_check(fmu3_path)}
    with DynamicsFMU(fmu_path) as f2, DynamicsFMU(fmu3_path) as f3:
        rec["static_error_rel"] = static_error(f2, arm, dyn, settings, vs.n_static, seed)
        rec["energy"] = passive_energy(f2, arm, dyn, settings, q0, vs.energy_duration_s, vs.step_s)
        rec["fmi2_vs_fmi3_max_difference"] = fmi_difference(f2, f3, arm, settings, q0, q1, vs.step_s)
    rec["tolerance"] = {"static_rel": vs.static_tolerance_rel, "energy_rel": vs.energy_tolerance_rel}
    checks = {
        "validate_fmu": not rec["validate_fmu_problems"],
        "fmutool": rec["fmutool_check"]["fmi2"]["passed"] and rec["fmutool_check"]["fmi3"]["passed"],
        "static": rec["static_error_rel"] <= vs.static_tolerance_rel,
        "energy": rec["energy"]["drift_ratio"] <= vs.energy_tolerance_rel,
        "fmi2_equals_fmi3": rec["fmi2_vs_fmi3_max_difference"] == 0.0,
    }
    rec["checks"] = checks
    rec["passed"] = all(checks.values())
    log.info("%s: %s (static %.3g, energy drift %.3g, FMI2 vs FMI3 %.3g)", arm_name,
             "passed" if rec["passed"] else f"FAILED {[k for k, v in checks.items() if not v]}",
             rec["static_error_rel"], rec["energy"]["drift_ratio"], rec["fmi2_vs_fmi3_max_difference"])
    return rec
