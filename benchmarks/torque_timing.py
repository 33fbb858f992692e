"""Torque-aware timing speed: generated C against symbolic CasADi inverse dynamics, and the
analytic time scaling against the bisection (used only with friction), same run, same motions.

Each variant times ``torque_durations`` on the same seeded waypoints of one arm; all give the
same durations (checked: analytic variants to 1e-12 relative, the bisection to 1e-9), so the
ratios are speed only. Also the co-design motion set of one design (the torque objectives'
cost per NSGA-II evaluation).

    .venv/bin/python benchmarks/torque_timing.py                  # tomato7, 20 segments
    .venv/bin/python benchmarks/torque_timing.py --arm apple6 --segments 50
"""
from __future__ import annotations

import argparse
import time

import numpy as np

from casadi_models import kinematics, load_arm
from casadi_models.dynamics import build_dynamics
from pipeline.toolkit import motion as mo
from pipeline.toolkit.motion import TorqueSettings, limits_from_arm, torque_check, torque_durations
from pipeline.toolkit.objectives import MotionSet
from pipeline.toolkit.reach import Reach


def best_of(fn, repeat: int) -> float:
    t = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        t.append(time.perf_counter() - t0)
    return min(t)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--arm", default="tomato7")
    ap.add_argument("--segments", type=int, default=20)
    ap.add_argument("--samples", type=int, default=101)
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    arm = load_arm(a.arm)
    lo, hi = arm.joint_limits()
    Q = (lo + hi) / 2 + 0.6 * (hi - lo) / 2 * np.random.default_rng(0).uniform(-1, 1, (a.segments + 1, arm.n))
    s = TorqueSettings(True, 0.8, "peak", a.samples)
    gen = torque_check(arm, s)                                           # generated C (timing_dynamics)
    sym = torque_check(arm, s, dyn=build_dynamics(arm, coriolis=False))  # symbolic SX Functions
    T_gen, T_sym = torque_durations(Q, gen), torque_durations(Q, sym)
    assert np.allclose(T_gen, T_sym, rtol=1e-12, atol=0)
    u = np.linspace(0, 1, a.samples)
    q, q1, q2 = mo._unit_segments(Q, u)
    T_bis = mo._bisect_durations(q, q1, q2, gen, a.segments, u)
    assert np.allclose(T_bis, T_gen, rtol=1e-9, atol=0)
    t_gen = best_of(lambda: torque_durations(Q, gen), a.repeat)
    t_sym = best_of(lambda: torque_durations(Q, sym), a.repeat)
    t_bis = best_of(lambda: mo._bisect_durations(q, q1, q2, gen, a.segments, u), a.repeat)
    print(f"{a.arm}: {a.segments} segments x {a.samples} samples ({a.segments * a.samples} inverse-dynamics states)")
    print(f"  analytic, generated C    {t_gen * 1e3:8.2f} ms   (baseline)")
    print(f"  analytic, symbolic SX    {t_sym * 1e3:8.2f} ms   {t_sym / t_gen:6.1f} x slower")
    print(f"  bisection, generated C   {t_bis * 1e3:8.2f} ms   {t_bis / t_gen:6.1f} x slower")
    # the torque objectives' cost per design: K targets -> 2K segments
    kin = kinematics(a.arm)
    K = 5
    r = Reach(phi=np.zeros(K), q=Q[:K], acceptable=np.pi)  # every target reached, at the waypoints' postures
    ms = MotionSet(kin, np.arange(K), K, 1.0, 0.01, limits_from_arm(arm, (2.0, 8.0), (0.5, 2.0), None, 0.8), s)
    assert ms(arm.p0, r)["n_motions"] == K
    t_ms = best_of(lambda: ms(arm.p0, r), a.repeat)
    print(f"  motion set of one design ({K} targets, {2 * K} segments): {t_ms * 1e3:.2f} ms per evaluation")

if __name__ == "__main__":
    main()
