"""vine_prune planner benchmark: native OMPL (C++ planners, C validity check) against the previous
route (OMPL 2.0.1 wheel, a Python callback per validity check) on the same Test 2 queries, in one
process. Prints per planner the total planner time of each route, their ratio, and microseconds per
validity check (the two routes run different OMPL versions, 1.5.2 and 2.0.1, so their searches, and
the checks they spend, differ; the per-check ratio isolates the cost of the check).

    .venv/bin/python benchmarks/planning.py                    # config/config.yaml's Test 2 queries
    .venv/bin/python benchmarks/planning.py --max-checks 5000 --repeats 3
"""
from __future__ import annotations

import argparse
import logging

import numpy as np

from pipeline.workflow.precheck import load_config
from pipeline.toolkit.ompl_native import PLANNERS
from pipeline.vine_prune.ompl_python import available_planners, plan_python
from pipeline.vine_prune.planning import build_world, home_posture, plan, query_seed, select_queries


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default="config/config.yaml")
    ap.add_argument("--max-checks", type=int, default=None, help="validity-check budget (default: the config's)")
    ap.add_argument("--repeats", type=int, default=1, help="seeded repeats of every query")
    args = ap.parse_args()
    logging.basicConfig(level=logging.WARNING)
    cfg = load_config(args.config)
    section, seed = cfg["vine_prune"], cfg["seed"]
    c = dict(section["planning"])
    if args.max_checks:
        c["max_checks"] = args.max_checks
    world = build_world(section)
    q_home = home_posture(world, np.array(c["home_point_m"]), seed)
    queries = [(side, k, qg) for side, q in select_queries(world, section, seed).items()
               for k, qg in enumerate(q["q_goal"])]
    lo, hi = world.kin.arm.joint_limits()
    wheel = available_planners(list(PLANNERS))
    world.native()
    print(f"{len(queries)} Test 2 queries x {args.repeats} repeats, budget {c['max_checks']} checks / "
          f"{c['max_samples']} samples (native), seed {seed}")
    print(f"{'planner':<11}{'native s':>10}{'python s':>10}{'ratio':>8}{'native us/chk':>15}{'python us/chk':>15}"
          f"{'ratio/chk':>11}{'solved n/py':>13}")
    for p in PLANNERS:
        nat = {"t": 0.0, "checks": 0, "ok": 0}
        py = {"t": 0.0, "checks": 0, "ok": 0}
        for run in range(args.repeats):
            for side, k, qg in queries:
                s = query_seed(seed, p, 2, side, run, k)
                r = plan(world, p, q_home, qg, c, s)
                nat["t"] += r["wall_time_s"]; nat["checks"] += r["checks"]; nat["ok"] += r["success"]
                if wheel[p]:
                    r = plan_python(world.clearance, world.self_collision, p, lo, hi, q_home, qg, c, s)
                    py["t"] += r["time_s"]; py["checks"] += r["checks"]; py["ok"] += r["success"]
        us_n = 1e6 * nat["t"] / max(nat["checks"], 1)
        if wheel[p]:
            us_p = 1e6 * py["t"] / max(py["checks"], 1)
            print(f"{p:<11}{nat['t']:>10.3f}{py['t']:>10.3f}{py['t'] / nat['t']:>8.0f}{us_n:>15.2f}{us_p:>15.2f}"
                  f"{us_p / us_n:>11.0f}{nat['ok']:>7}/{py['ok']:<5}")
        else:
            print(f"{p:<11}{nat['t']:>10.3f}{'n/a':>10}{'n/a':>8}{us_n:>15.2f}{'n/a':>15}{'n/a':>11}"
                  f"{nat['ok']:>7}/-    (not in the OMPL 2.0.1 wheel)")


if __name__ == "__main__":
    main()
