"""Design evaluations per second on tomato_harvest's 1600 posture-free targets (full config).

On the same sequence of designs (the one a seeded NSGA-II run visits, cold), in one process:

* today's cold evaluation (tomato_harvest's ``evaluate_design`` before the co-design loop,
  :func:`today_evaluate`: every design from the mid-range posture, full restarts in every band,
  the sampled wrist pre-filter) and the same cold evaluation after the move (identical verdicts);
* today's loop (:func:`today_loop`, a frozen copy of the co-design loop's first pass as it was
  before the reach escalation and generation batching: each design warm-started from the
  nearest evaluated design's postures with the early exit, one design after another, one
  engine call per band and restart group);
* the loop's default (codesign ``reach.escalation`` and ``reach.batch`` on): the targets a
  first pass misses get more starts (max_starts of the case), and each NSGA-II generation's
  designs share engine calls (:meth:`pipeline.toolkit.objectives.Evaluator.batch`), warm starts
  from earlier generations; and the same one design after another (batch off).

Prints each rate, its ratio to today's loop, and the agreement of the per-target verdicts
(reached or not) against the cold solve beside the IK's own noise floor. All of these are
kinematic (``reach.collision.check`` off); last, the codesign default with the collision check
on (the task file's obstacles and self-collision, further postures for the colliding targets,
:mod:`pipeline.toolkit.collision_reach`) beside it without, in the same run. Each co-design
evaluation is timed ``--repeat`` times with fresh evaluators (same results: seeded); the best
time is reported (timeit's estimator of the code's cost: on this shared 2-core VM single timings
of the same code varied by +-20 %), the median beside it. The cold solves are timed once.

    .venv/bin/python benchmarks/codesign.py                     # pop 40 x 4 generations
    .venv/bin/python benchmarks/codesign.py --pop 20 --gens 3
"""
from __future__ import annotations

import argparse
import math
import time
from dataclasses import replace

import numpy as np

from casadi_models import kinematics
from pipeline.codesign.settings import case as case_settings
from pipeline.codesign.settings import section_with_defaults
from pipeline.codesign.study import evaluator, task_study
from pipeline.codesign.study import ik_options as codesign_ik_options
from pipeline.workflow.precheck import load_config
from pipeline.toolkit.optimisation import NSGA2Settings, run_nsga2
from pipeline.tomato_harvest.settings import settings as tomato_settings
from pipeline.tomato_harvest.study import ik_seed, task_space_study
from pipeline.tomato_harvest.reachability import arm_length_mm, evaluate_design
from pipeline.toolkit.objectives import Evaluator
from pipeline.toolkit.reach import PostureFree, Reach, elbow_limit
from pipeline.toolkit.sampling import seed_from
from pipeline.toolkit.stems import poses
from casadi_models.ik import AxisFreeTarget, PackedTarget, solve_ik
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


def today_exact_filter(shoulder_z, upper, fore, tool, elbow_limit):
    """The closed-form wrist pre-filter of the loop before batching (one band per call)."""
    rmax = upper + fore
    rmin = math.sqrt(max(upper * upper + fore * fore + 2 * upper * fore * math.cos(min(elbow_limit, math.pi)), 0.0))

    def feasible_exact(T, band):
        X, Z, O = T[:, :3, 0], T[:, :3, 2], T[:, :3, 3] - [0.0, 0.0, shoulder_z]
        ox, oz = np.einsum("ni,ni->n", O, X), np.einsum("ni,ni->n", O, Z)
        R, psi = np.hypot(ox, oz), np.arctan2(ox, oz)
        ends = np.stack([R * np.cos(-band - psi), R * np.cos(band - psi)], axis=1)
        pmax, pmin = ends.max(axis=1), ends.min(axis=1)
        pmax = np.where(np.abs(psi) <= band, R, pmax)
        pmin = np.where(np.abs(np.mod(psi, 2 * math.pi) - math.pi) <= band, -R, pmin)
        c = np.einsum("ni,ni->n", O, O) + tool * tool
        r2lo, r2hi = c - 2 * tool * pmax, c - 2 * tool * pmin
        return (r2hi >= rmin * rmin - 1e-9) & (r2lo <= rmax * rmax + 1e-9)
    return feasible_exact


def today_loop(kin, T, spec, seed, names, pre):
    """The co-design loop's evaluator before the reach escalation and batching (frozen copy of
    its first pass: pipeline.toolkit.reach.posture_free at v0.3), warm starts on."""
    packs = [PackedTarget.of(AxisFreeTarget(T, spec.axis, -b, b)) for b in spec.bands]

    def reach(p, q0, hint):
        v = lambda k: float(p[names.index(pre[k])])  # noqa: E731
        prefilter = today_exact_filter(v("shoulder"), v("upper"), v("fore"), v("tool"),
                                       elbow_limit(kin, p, pre["elbow_joint"]))
        phi, Q = np.full(len(T), np.nan), np.full((len(T), kin.n), np.nan)
        band_of = np.full(len(T), -1)
        if q0 is not None:
            lo, hi = kin.arm.joint_limits(p)
            q0 = np.clip(np.where(np.isfinite(q0), q0, (lo + hi) / 2), lo, hi)
        todo = np.arange(len(T))
        for j, band in enumerate(spec.bands):
            try_ = todo[prefilter(T[todo], band)]
            if try_.size == 0:
                continue
            groups = [(try_, spec.options)]
            if hint is not None:
                cheap = (hint[try_] < 0) | (hint[try_] > j)
                groups = [(try_[~cheap], spec.options), (try_[cheap], replace(spec.options, restarts=0))]
            for idx, opts in groups:
                if idx.size == 0:
                    continue
                target = AxisFreeTarget(T[idx], spec.axis, -band, band) if hint is None else packs[j].rows(idx)
                res = solve_ik(kin, target, p=p, q0=None if q0 is None else q0[idx], seed=seed, options=opts)
                ok = res.success
                phi[idx[ok]], Q[idx[ok]], band_of[idx[ok]] = res.free[ok, 0], res.q[ok], j
                todo = np.setdiff1d(todo, idx[ok])
        return Reach(phi, Q, spec.acceptable, spec.unsolved_deviation, band_of)
    return Evaluator(kin, reach, warm_start=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pop", type=int, default=40, help="NSGA-II population of the design sequence")
    ap.add_argument("--gens", type=int, default=4, help="generations of the design sequence")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=3,
                    help="times each co-design evaluation is timed (fresh evaluators); the best is reported, the median beside it")
    ap.add_argument("--max-starts", type=int, default=None,
                    help="escalation budget of extra IK starts per target (default: the case's)")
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
    generations: list[int] = []  # designs per NSGA-II batch, in order
    run_nsga2(f, kin.arm.design_names, lo * 1e3, hi * 1e3, ["sigma", "L"], ["min", "min"],
              NSGA2Settings(args.pop, args.gens), seed, prefetch=lambda X: generations.append(len(X)))
    n = len(cold)
    t0 = time.perf_counter()
    moved = [evaluate_design(kin, T, d, st.picking, s_ik, args.threads) for d, _ in cold]
    t_moved = time.perf_counter() - t0
    identical = all(np.array_equal(a.phi, b.phi, equal_nan=True) for (_, a), b in zip(cold, moved))
    designs = [d for d, _ in cold]
    cut = np.cumsum([0, *generations])
    batches = [designs[a:b] for a, b in zip(cut[:-1], cut[1:])]

    # the co-design loop's evaluation of the same designs (the tomato_harvest case, warm starts on)
    c = next(c for c in cfg["codesign"]["cases"] if c["name"] == "tomato_harvest")
    c = dict(c, reach=dict(c["reach"], warm_start=True, collision={"check": False}))
    if args.max_starts is not None:
        c["reach"]["escalation"] = dict(c["reach"].get("escalation", {}), max_starts=args.max_starts)
    case = case_settings(section_with_defaults({"cases": [c]})["cases"][0], 0)
    sampled, _ = task_study(case, seed)
    assert np.array_equal(sampled.T, T)
    spec = PostureFree(*(lambda s: (s.spec["axis"], s.spec["bands"], s.spec["acceptable"]))(sampled.task.sets[0]),
                       codesign_ik_options(case, args.threads), sampled.task.sets[0].spec["unsolved_deviation"])
    s_loop = seed_from(seed, *case.namespace, "ik")

    medians: dict[int, float] = {}  # id of a result list -> its median time

    def timed(make, batched: bool):
        """The evaluation of ``designs`` by a fresh evaluator ``make()``, ``--repeat`` times: the
        results (the same every time: seeded) and the best time (timeit's estimator of what the
        code costs on an idle machine; the median is kept beside it)."""
        times = []
        for _ in range(args.repeat):
            ev = make()
            t0 = time.perf_counter()
            out = [r for b in batches for r in ev.batch(b)] if batched else [ev(d) for d in designs]
            times.append(time.perf_counter() - t0)
        medians[id(out)] = float(np.median(times))
        return out, min(times)

    def rate(out, t) -> str:
        return (f"{n / t:8.1f} designs/s  ({t:.2f} s, best of {args.repeat}; median "
                f"{n / medians[id(out)]:.1f} designs/s)")

    old, t_old = timed(lambda: today_loop(kin, T, spec, s_loop, kin.arm.design_names, case.reach.prefilter), False)
    flat = case_settings(section_with_defaults({"cases": [dict(c, reach=dict(c["reach"], escalation={"max_starts": 0},
                                                                            batch=False))]})["cases"][0], 0)
    flat_r, t_flat = timed(lambda: evaluator(flat, kin, sampled, seed, args.threads), False)
    same_flat = all(np.array_equal(a.phi, b.phi, equal_nan=True) for a, b in zip(old, flat_r))
    seq, t_seq = timed(lambda: evaluator(case, kin, sampled, seed, args.threads), False)
    new, t_new = timed(lambda: evaluator(case, kin, sampled, seed, args.threads), True)

    # the IK's own noise floor: today's cold evaluation with another restart seed, every 4th design
    other = [(a, today_evaluate(kin, T, d, st.picking, s_ik + 1, args.threads)) for d, a in cold[::4]]
    floor = np.mean([np.mean(a.reachable == b.reachable) for a, b in other])
    floor_reach = max(abs(a.reachability - b.reachability) for a, b in other)
    print(f"designs evaluated: {n} (NSGA-II pop {args.pop} x {args.gens} generations, seed {seed}; "
          f"batches of {generations})")
    print(f"cold, today's evaluate_design:  {n / t_cold:8.1f} designs/s  ({t_cold:.2f} s)")
    print(f"cold, after the move:           {n / t_moved:8.1f} designs/s  ({t_moved:.2f} s); "
          f"same free angles as today: {identical}")
    print(f"today's loop (warm + early exit, no escalation, one by one): {rate(old, t_old)}")
    print(f"  the same settings on today's code: {rate(flat_r, t_flat)} ({t_old / t_flat:.2f}x); "
          f"identical free angles: {same_flat}")
    esc = case.reach.escalation.max_starts
    for label, rs, t in ((f"escalation (max_starts {esc}), one by one", seq, t_seq),
                         (f"escalation (max_starts {esc}) + generation batches (codesign default)", new, t_new)):
        agree = np.mean([np.mean(a.reachable == b.reachable) for (_, a), b in zip(cold, rs)])
        same = np.mean([np.array_equal(a.reachable, b.reachable) for (_, a), b in zip(cold, rs)])
        d_reach = max(abs(a.reachability - b.reachability) for (_, a), b in zip(cold, rs))
        d_sigma = max(abs(a.sigma_deg - b.sigma_deg) for (_, a), b in zip(cold, rs))
        print(f"{label}: {rate(rs, t)}; ratio to today's loop {t_old / t:.2f}x; "
              f"against today's cold solve {t_cold / t:.2f}x")
        print(f"    verdict agreement with the cold solve (reached or not, per target): {100 * agree:.3f} %; "
              f"designs with identical verdicts: {100 * same:.1f} %; largest |reachability difference| "
              f"{100 * d_reach:.3f} %-points; largest |sigma difference| {d_sigma:.4f} deg")
        print(f"    escalation: {np.mean([r.starts.sum() for r in rs]):.0f} extra IK starts per design on average; "
              f"reachability {100 * np.mean([b.reachability - a.reachability for a, b in zip(old, rs)]):+.3f} "
              f"%-points against today's loop; unsettled targets per design at the budget: mean "
              f"{np.mean([r.unsettled for r in rs]):.1f}, max {max(r.unsettled for r in rs)}")
    col = case_settings(section_with_defaults({"cases": [dict(c, reach=dict(c["reach"], collision={"check": True}))]})
                        ["cases"][0], 0)
    evaluator(col, kin, sampled, seed, args.threads)(kin.arm.p0)  # compile the collision check before timing
    with_col, t_col = timed(lambda: evaluator(col, kin, sampled, seed, args.threads), True)
    print(f"codesign default with collisions: {rate(with_col, t_col)} beside {n / t_new:.1f} "
          f"without ({t_col / t_new:.2f}x the time); mean reachability {100 * np.mean([r.reachability for r in with_col]):.2f} %, "
          f"collision-free {100 * np.mean([r.collision_free_reachability for r in with_col]):.2f} %")
    agree_old = np.mean([np.mean(a.reachable == b.reachable) for (_, a), b in zip(cold, old)])
    print(f"today's loop: verdict agreement with the cold solve {100 * agree_old:.3f} %")
    print(f"noise floor (today's cold solve, restart seed + 1, {len(other)} designs): verdict agreement "
          f"{100 * floor:.3f} %, largest |reachability difference| {100 * floor_reach:.3f} %-points")


if __name__ == "__main__":
    main()
