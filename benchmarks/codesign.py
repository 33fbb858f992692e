"""Design evaluations per second on tomato_harvest's 1600 posture-free targets (full config):
today's cold evaluation (tomato_harvest's ``evaluate_design`` as on main before the co-design
loop, :func:`today_evaluate`: every design from the mid-range posture, full restarts in every
band, the sampled wrist pre-filter) and the same cold evaluation after the move (identical
verdicts, faster pre-filter and packing) against the co-design loop's warm evaluation
(:class:`pipeline.toolkit.objectives.Evaluator` with ``warm_start``: each design starts from
the nearest evaluated design's postures and gives up early in the bands that design needed
no solution in), on the same sequence of designs in one process; and that warm evaluation with
and without the reach escalation of the targets the first pass misses (codesign reach.escalation,
on by default; off is today's loop). The sequence is the one a
seeded NSGA-II run (cold) visits. Prints both rates, their ratio and the agreement of the
per-target verdicts (reached or not) and of sigma and reachability.

    .venv/bin/python benchmarks/codesign.py                     # pop 40 x 4 generations
    .venv/bin/python benchmarks/codesign.py --pop 20 --gens 3
"""
from __future__ import annotations

import argparse
import math
import time

import numpy as np

from casadi_models import kinematics
from pipeline.codesign.settings import case as case_settings
from pipeline.codesign.settings import section_with_defaults
from pipeline.codesign.study import evaluator, task_study
from pipeline.workflow.precheck import load_config
from pipeline.toolkit.optimisation import NSGA2Settings, run_nsga2
from pipeline.tomato_harvest.settings import settings as tomato_settings
from pipeline.tomato_harvest.study import ik_seed, task_space_study
from pipeline.tomato_harvest.reachability import arm_length_mm, evaluate_design
from pipeline.toolkit.reach import Reach
from pipeline.toolkit.stems import poses
from casadi_models.ik import AxisFreeTarget, solve_ik
from pipeline.tomato_harvest.reachability import ik_options


def today_wrist_feasible(T, d, band, elbow_limit, step=math.radians(1.0)):
    """main's tomato_harvest.reachability.wrist_feasible before the co-design loop (the baseline)."""
    d1, d3, d5, d7 = d
    rmax = d3 + d5
    rmin = math.sqrt(max(d3 * d3 + d5 * d5 + 2 * d3 * d5 * math.cos(min(elbow_limit, math.pi)), 0.0))
    n = max(1, int(math.ceil(2 * band / step)))
    eps = np.linspace(-band, band, n + 1)
    margin = d7 * (2 * band / n if band > 0 else 0.0) / 2
    X, Z, O = T[:, :3, 0], T[:, :3, 2], T[:, :3, 3] - [0.0, 0.0, d1]
    a = np.sin(eps)[None, :, None] * X[:, None] + np.cos(eps)[None, :, None] * Z[:, None]
    r = np.linalg.norm(O[:, None] - d7 * a, axis=2)
    return np.any((r >= rmin - margin) & (r <= rmax + margin), axis=1)


def today_evaluate(kin, T, d, pk, seed, threads):
    """main's tomato_harvest.reachability.evaluate_design before the co-design loop (the baseline)."""
    p = kin.arm.design_vector(d)
    eps, Q = np.full(len(T), np.nan), np.full((len(T), kin.n), np.nan)
    todo = np.arange(len(T))
    lo, hi = kin.arm.joint_limits(p)
    opts, elbow = ik_options(pk, threads), float(max(abs(lo[3]), abs(hi[3])))
    for band in pk.bands:
        try_ = todo[today_wrist_feasible(T[todo], d, band, elbow)]
        if try_.size == 0:
            continue
        res = solve_ik(kin, AxisFreeTarget(T[try_], (0.0, 1.0, 0.0), -band, band), p=p, seed=seed, options=opts)
        ok = res.success
        eps[try_[ok]], Q[try_[ok]] = res.free[ok, 0], res.q[ok]
        todo = np.setdiff1d(todo, try_[ok])
    return Reach(eps, Q, pk.half_width)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pop", type=int, default=40, help="NSGA-II population of the design sequence")
    ap.add_argument("--gens", type=int, default=4, help="generations of the design sequence")
    ap.add_argument("--threads", type=int, default=2)
    args = ap.parse_args()
    cfg = load_config("config/config.yaml")
    seed, sec = cfg["seed"], cfg["tomato_harvest"]
    st = tomato_settings(sec)
    kin = kinematics(st.arm)
    table, _ = task_space_study(sec, seed)
    T, s_ik = poses(table), ik_seed(seed)
    lo, hi = kin.arm.design_bounds
    print(f"{len(T)} posture-free targets, bands {np.degrees(st.picking.bands).round(1).tolist()} deg, "
          f"{args.threads} threads")

    # today's evaluation, inside a seeded NSGA-II: the design sequence and the cold verdicts
    cold, t_cold = [], 0.0

    def f(d):
        nonlocal t_cold
        t0 = time.perf_counter()
        ev = today_evaluate(kin, T, d, st.picking, s_ik, args.threads)
        t_cold += time.perf_counter() - t0
        cold.append((d.copy(), ev))
        return [ev.sigma_deg, arm_length_mm(d)], []

    evaluate_design(kin, T, kin.arm.p0, st.picking, s_ik, args.threads)  # load the compiled engine first
    run_nsga2(f, kin.arm.design_names, lo * 1e3, hi * 1e3, ["sigma", "L"], ["min", "min"],
              NSGA2Settings(args.pop, args.gens), seed)
    n = len(cold)
    t0 = time.perf_counter()
    moved = [evaluate_design(kin, T, d, st.picking, s_ik, args.threads) for d, _ in cold]
    t_moved = time.perf_counter() - t0
    identical = all(np.array_equal(a.phi, b.phi, equal_nan=True) for (_, a), b in zip(cold, moved))

    # the co-design loop's evaluation of the same designs (the tomato_harvest case, warm starts on)
    c = next(c for c in cfg["codesign"]["cases"] if c["name"] == "tomato_harvest")
    c = dict(c, reach=dict(c["reach"], warm_start=True))
    case = case_settings(section_with_defaults({"cases": [c]})["cases"][0], 0)
    sampled, _ = task_study(case, seed)
    assert np.array_equal(sampled.T, T)
    # today's loop settings: no escalation of the targets the first pass misses
    flat = case_settings(section_with_defaults({"cases": [dict(c, reach=dict(c["reach"], escalation={"max_starts": 0}))]})[
        "cases"][0], 0)
    ev_flat = evaluator(flat, kin, sampled, seed, args.threads)
    t0 = time.perf_counter()
    old = [ev_flat(d) for d, _ in cold]
    t_old = time.perf_counter() - t0
    warm = evaluator(case, kin, sampled, seed, args.threads)
    t0 = time.perf_counter()
    new = [warm(d) for d, _ in cold]
    t_new = time.perf_counter() - t0

    # the IK's own noise floor: today's cold evaluation with another restart seed, every 4th design
    other = [(a, today_evaluate(kin, T, d, st.picking, s_ik + 1, args.threads)) for d, a in cold[::4]]
    floor = np.mean([np.mean(a.reachable == b.reachable) for a, b in other])
    floor_reach = max(abs(a.reachability - b.reachability) for a, b in other)
    agree = np.mean([np.mean(a.reachable == b.reachable) for (_, a), b in zip(cold, new)])
    same = np.mean([np.array_equal(a.reachable, b.reachable) for (_, a), b in zip(cold, new)])
    d_reach = max(abs(a.reachability - b.reachability) for (_, a), b in zip(cold, new))
    d_sigma = max(abs(a.sigma_deg - b.sigma_deg) for (_, a), b in zip(cold, new))
    print(f"designs evaluated: {n} (NSGA-II pop {args.pop} x {args.gens} generations, seed {seed})")
    print(f"cold, today's evaluate_design:  {n / t_cold:8.1f} designs/s  ({t_cold:.2f} s)")
    print(f"cold, after the move:           {n / t_moved:8.1f} designs/s  ({t_moved:.2f} s); "
          f"same free angles as today: {identical}")
    print(f"warm + early exit, no escalation (today's loop): {n / t_old:8.1f} designs/s  ({t_old:.2f} s)")
    print(f"warm + early exit + escalation (codesign default, max_starts "
          f"{case.reach.escalation.max_starts}): {n / t_new:8.1f} designs/s  ({t_new:.2f} s); "
          f"ratio to today's loop {t_old / t_new:.2f}x")
    esc_starts = np.mean([r.starts.sum() for r in new])
    gained = np.mean([b.reachability - a.reachability for a, b in zip(old, new)])
    print(f"escalation: {esc_starts:.0f} extra IK starts per design on average; reachability "
          f"{100 * gained:+.3f} %-points on average; unsettled targets per design at the budget: "
          f"mean {np.mean([r.unsettled for r in new]):.1f}, max {max(r.unsettled for r in new)}")
    print(f"speed-up against today: {t_cold / t_new:.2f}x (cold after the move: {t_cold / t_moved:.2f}x)")
    print(f"verdict agreement (reached or not, per target): {100 * agree:.3f} %; designs with identical "
          f"verdicts: {100 * same:.1f} %; largest |reachability difference| {100 * d_reach:.3f} %-points; "
          f"largest |sigma difference| {d_sigma:.4f} deg")
    print(f"noise floor (today's cold solve, restart seed + 1, {len(other)} designs): verdict agreement "
          f"{100 * floor:.3f} %, largest |reachability difference| {100 * floor_reach:.3f} %-points")


if __name__ == "__main__":
    main()
