"""Posture-optimal IK benchmark (tomato_prune): the batched slide grid + golden section against
the paper's penalty + golden section + Powell solver, on the same seeded branch forms, in one
process. Prints forms/s of each, the speed ratio and how often each finds the better posture.

    .venv/bin/python benchmarks/tomato_prune.py                 # 200 forms for the paper's solver
    .venv/bin/python benchmarks/tomato_prune.py --forms 50
"""
from __future__ import annotations

import argparse
import time

import numpy as np

from casadi_models.arm import load_arm
from pipeline.config import load_config
from pipeline.sampling import rng_from
from pipeline.tomato_prune.baseline import paper_posture
from pipeline.tomato_prune.geometry import prrpr_geometry
from pipeline.tomato_prune.posture import assemble, axis_cost, solve_posture
from pipeline.tomato_prune.study import forms, paper_design, study_settings, task_space_study


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--forms", type=int, default=200, help="forms solved by the paper's method")
    ap.add_argument("--batch", type=int, default=210_000, help="forms solved by the batched method")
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


if __name__ == "__main__":
    main()
