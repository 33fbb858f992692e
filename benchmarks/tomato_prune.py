"""Posture-optimal IK benchmark (tomato_prune): the batched slide grid + golden section against
the paper's penalty + golden section + Powell solver, on the same seeded branch forms, in one
process. Prints forms/s of each, the speed ratio and how often each finds the better posture.
Then the CasADi posture NLP built from the arm file (issue 15) against the closed form on every
direction of ``--nlp-points`` cut points, solved by IPOPT and by the batched SQP in generated C
(same driver, same starts): agreement (same reachable verdict, largest angle and joint
differences), speed ratios (SQP over IPOPT, both against the closed form) and the time
extrapolated to the full 210,000 forms; also one sweep and 2 threads.

    .venv/bin/python benchmarks/tomato_prune.py                 # 200 forms for the paper's solver
    .venv/bin/python benchmarks/tomato_prune.py --forms 50 --nlp-points 10
"""
from __future__ import annotations

import argparse
import time

import numpy as np

from casadi_models.arm_files import load_arm
from pipeline.workflow.precheck import load_config
from pipeline.toolkit.sampling import rng_from
from casadi_models.posture_nlp import build_posture_nlp, solve_forms
from pipeline.tomato_prune.baseline import paper_posture
from pipeline.tomato_prune.casadi_check import agreement
from pipeline.tomato_prune.geometry import prrpr_geometry
from pipeline.tomato_prune.posture import assemble, axis_cost, solve_posture
from pipeline.tomato_prune.study import forms, paper_design, study_settings, task_space_study


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--forms", type=int, default=200, help="forms solved by the paper's method")
    ap.add_argument("--batch", type=int, default=210_000, help="forms solved by the batched method")
    ap.add_argument("--nlp-points", type=int, default=20, help="cut points (x 210 directions) for the CasADi NLP")
    args = ap.parse_args()
    cfg = load_config("config/config.yaml")
    section = cfg["tomato_prune"]
    s = study_settings(section)
    g, (d1max, d4max) = prrpr_geometry(load_arm(s.arm)), paper_design(s)
    D, l = forms(task_space_study(section, cfg["seed"]))
    idx = rng_from(cfg["seed"], "benchmark/tomato_prune").choice(len(D), size=args.forms, replace=False)
    t0 = time.perf_counter()
    d1 = np.array([paper_posture(g, D[i], l[i], d1max, d4max, s.baseline_penalty) for i in idx])
    t_paper = (time.perf_counter() - t0) / len(idx)
    b = assemble(g, D[idx], l[idx], d1, axis_cost(g, D[idx], l[idx], d1, d4max), s.alpha_band)
    n = min(args.batch, len(D))
    t0 = time.perf_counter()
    r_all = solve_posture(g, D[:n], l[:n], d1max, d4max, s.alpha_band, s.d1_step, s.iterations)
    t_ours = (time.perf_counter() - t0) / n
    r = solve_posture(g, D[idx], l[idx], d1max, d4max, s.alpha_band, s.d1_step, s.iterations)
    diff = r.beta - b.beta
    print(f"paper's solver : {1 / t_paper:10.0f} forms/s ({args.forms} forms)")
    print(f"batched (ours) : {1 / t_ours:10.0f} forms/s ({n} forms, reachable {100 * r_all.reachable.mean():.2f} %)")
    print(f"speed ratio ours/paper: {t_paper / t_ours:.0f}x")
    print(f"ours better by > 0.1 deg: {np.mean(diff > 0.1):.1%}; paper better by > 0.1 deg: {np.mean(diff < -0.1):.1%}; "
          f"same reachable verdict: {np.mean(r.reachable == b.reachable):.1%}")
    nlp_benchmark(s, section, cfg["seed"], g, d1max, d4max, args.nlp_points, len(D))


def nlp_benchmark(s, section, seed, g, d1max, d4max, n_points, n_full) -> None:
    """CasADi posture NLP (arm file FK) against the closed form on the same forms: IPOPT (one
    call per form) and the batched SQP in generated C, same driver and starts."""
    task = task_space_study(section, seed)
    P, L = task["points"][:n_points], task["directions"]
    D, l = np.repeat(P, len(L), axis=0), np.tile(L, (len(P), 1))
    p = np.array([d1max, d4max])
    t0 = time.perf_counter()
    cf = solve_posture(g, D, l, d1max, d4max, s.alpha_band, s.d1_step, s.iterations)
    t_cf = time.perf_counter() - t0
    band = tuple(np.degrees(s.alpha_band))
    print(f"\nCasADi posture NLP on {len(D)} forms ({n_points} cut points x {len(L)} directions); "
          f"closed form {len(D) / t_cf:.0f} forms/s")
    c = s.casadi
    variants = [("ipopt", "ipopt", c.sweeps, 1), ("sqp", "sqp", c.sweeps, 1), ("sqp, one sweep", "sqp", 1, 1),
                ("sqp, 2 threads", "sqp", c.sweeps, 2)]
    t_ipopt = None
    for name, method, sweeps, threads in variants:
        nlp = build_posture_nlp(s.arm, tol=c.ipopt_tol, tol_pos=c.tol_pos, method=method, threads=threads)
        t0 = time.perf_counter()
        r = solve_forms(nlp, P, L, p, c.n_cold, rng_from(seed, "tomato_prune/nlp"), threads, sweeps)
        t = time.perf_counter() - t0
        t_ipopt = t if method == "ipopt" else t_ipopt
        a = agreement(cf, r, band)
        print(f"  {name:15s}: {len(D) / t:6.0f} forms/s, {r.solves / len(D):.2f} starts/form; "
              f"{t / t_ipopt:.3f} of IPOPT's time ({t_ipopt / t:.1f}x), {t / t_cf:.2f} of the closed form's; "
              f"210,000 forms ~{t / len(D) * n_full / 60:.1f} min; same verdict {a['same_verdict']:.2%}, "
              f"closed form better by > 0.1 deg on {a['share_closed_form_better_0p1deg']:.2%} (max "
              f"{a['closed_form_better_deg_max']:.2f} deg), NLP better by at most {a['nlp_better_deg_max']:.1e} deg, "
              f"same joints (1e-4) where the angles agree {a['share_same_joints_1e-4']:.1%} (largest "
              f"{max(a['joint_diff_max_isolated_optimum'], default=0):.1e})")


if __name__ == "__main__":
    main()
