"""Speed of the arm_servo FMU co-simulation against the scipy integration of the same equations.

Prints wall times and ratios measured in this process (no absolute thresholds):
  .venv/bin/python benchmarks/fmu_check.py
"""
from __future__ import annotations

import tempfile
import time
from pathlib import Path

from casadi_models import load_arm
from pipeline.fmu.build import build_fmu
from pipeline.fmu.servo.model import fmu_parameters
from pipeline.fmu.servo.reference import REFERENCE_CASE as CASE
from pipeline.fmu.servo.reference import integrate_scipy, read_reference
from pipeline.fmu.simulate import ServoFMU
from pipeline.toolkit.trajectory import joint_arrays


def best_of(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    df, _ = read_reference()
    t, q, qd, qdd = joint_arrays(df)
    start = fmu_parameters(load_arm(CASE.arm), CASE.servo, q0=q[0], qd0=qd[0])
    with tempfile.TemporaryDirectory() as tmp:
        path = build_fmu(CASE.arm, Path(tmp) / "arm_servo.fmu", CASE.servo)
        path3 = build_fmu(CASE.arm, Path(tmp) / "arm_servo_fmi3.fmu", CASE.servo, fmi_version=3)
        with ServoFMU(path) as fmu:
            t_fmu = best_of(lambda: fmu.simulate(t, q, qd, qdd, start, CASE.step), 5)
            t_fresh = best_of(lambda: ServoFMU(path).close(), 5)
        with ServoFMU(path3) as fmu3:
            t_fmu3 = best_of(lambda: fmu3.simulate(t, q, qd, qdd, start, CASE.step), 5)
    t_scipy = best_of(lambda: integrate_scipy(t, q, qd, qdd, CASE.arm, CASE.servo, CASE.step), 2)
    steps = int(round((t[-1] - t[0]) / CASE.step))
    print(f"reference case: {CASE.arm}, {t[-1] - t[0]:.2f} s simulated, {steps} communication steps")
    print(f"FMU co-simulation (fmpy, reused instance): {t_fmu * 1e3:8.2f} ms  ({t_fmu / steps * 1e6:.1f} us/step)")
    print(f"the same through the FMI 3.0 FMU:         {t_fmu3 * 1e3:8.2f} ms  (FMI 3 / FMI 2: {t_fmu3 / t_fmu:.2f}x)")
    print(f"scipy DOP853 of the same equations:       {t_scipy * 1e3:8.2f} ms")
    print(f"extract + instantiate + free one FMU:     {t_fresh * 1e3:8.2f} ms")
    print(f"ratio scipy / FMU: {t_scipy / t_fmu:.1f}x; instantiation / simulation: {t_fresh / t_fmu:.2f}x")


if __name__ == "__main__":
    main()
