"""Speed (and agreement) of the arm_dynamics FMU against scipy on the same equations.

The baseline integrates the same plant and PD + gravity controller (fmus/arm_dynamics/README.md,
Eq. 1, 3, 4, 5) with scipy's DOP853 (rtol 1e-10), evaluating M, h and g through the CasADi
Functions of casadi_models.dynamics one communication step at a time with the same input hold.
Prints wall times, their ratio and the largest joint difference, measured in this process
(no absolute thresholds):
  .venv/bin/python benchmarks/fmu_dynamics.py
"""
from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from casadi_models import load_arm
from casadi_models.dynamics import build_dynamics
from pipeline.fmu.dynamics.check import DynamicsFMU
from pipeline.fmu.dynamics.model import DynamicsSettings, build_dynamics_fmu, dynamics_parameters
from pipeline.fmu.dynamics.verify import quintic

ARM = "apple6"
SETTINGS = DynamicsSettings("pd_gravity", omega=20.0, zeta=1.0, h_max=1e-3)
STEP = 0.01


def scipy_pd_gravity(arm, dyn, t, q, qd, qdd, q0) -> np.ndarray:
    """Joint positions at t of the plant under PD + gravity, scipy DOP853 step by step."""
    n = arm.n
    J = np.diag(dyn.mass_matrix(q0))
    kp, kd = SETTINGS.omega ** 2, 2 * SETTINGS.zeta * SETTINGS.omega
    peak = np.array([m.peak_torque for m in arm.dynamics.motors])
    x = np.concatenate([q0, np.zeros(n)])
    out = [x[:n].copy()]
    for k in range(t.size - 1):
        def f(s, x, k=k):
            r = q[k] + qd[k] * s + 0.5 * qdd[k] * s ** 2
            rd = qd[k] + qdd[k] * s
            qq, vv = x[:n], x[n:]
            tau = np.clip(J * (kp * (r - qq) + kd * (rd - vv)) + dyn.gravity(qq), -peak, peak)
            M = dyn.mass_matrix(qq)
            h = dyn.rnea(qq, vv, np.zeros(n))  # arm files' friction is zero for apple6
            return np.concatenate([vv, np.linalg.solve(M, tau - h)])
        x = solve_ivp(f, (0.0, t[k + 1] - t[k]), x, method="DOP853", rtol=1e-10, atol=1e-12).y[:, -1]
        out.append(x[:n].copy())
    return np.array(out)


def main() -> None:
    arm = load_arm(ARM)
    dyn = build_dynamics(arm, coriolis=False)
    q0, q1 = np.array([0.1, 0.3, -0.4, 0.2, 0.5, 0.1]), np.array([0.9, -0.2, 0.2, -0.1, 0.9, 1.0])
    t, q, qd, qdd = quintic(q0, q1, 1.0, STEP)
    with tempfile.TemporaryDirectory() as tmp:
        path = build_dynamics_fmu(ARM, Path(tmp) / "arm_dynamics.fmu", SETTINGS)
        with DynamicsFMU(path) as fmu:
            start = dynamics_parameters(arm, SETTINGS, q0=q0)
            times = []
            for _ in range(5):
                t0 = time.perf_counter()
                sim = fmu.simulate(t, q, qd, qdd, start, STEP)
                times.append(time.perf_counter() - t0)
    t_fmu = min(times)
    t0 = time.perf_counter()
    ref = scipy_pd_gravity(arm, dyn, t, q, qd, qdd, q0)
    t_scipy = time.perf_counter() - t0
    diff = np.abs(sim.signals["q"] - ref).max()
    print(f"{ARM}, PD + gravity on a 1 s quintic, communication step {STEP} s, FMU h_max {SETTINGS.h_max} s")
    print(f"FMU co-simulation (fmpy, reused instance): {t_fmu * 1e3:8.2f} ms")
    print(f"scipy DOP853 with CasADi M, h, g:          {t_scipy * 1e3:8.2f} ms")
    print(f"ratio scipy / FMU: {t_scipy / t_fmu:.1f}x; largest joint difference {diff:.2e} rad "
          f"(tracking error {np.abs(ref - q).max():.2e} rad)")


if __name__ == "__main__":
    main()
