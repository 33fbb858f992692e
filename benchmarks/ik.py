"""IK benchmark: the engine against Peng et al.'s PSO, per-pose IPOPT and roboticstoolbox.

Draws the same reachable full-pose targets (FK of seeded random joint vectors within the
limits) for tomato7 and apple6 and prints, from one run in one process, solves/s, median
us per solve, success rate (true errors below 1e-5 m and 1e-5 rad) and speed ratios to
PSO and IPOPT; then Peng et al.'s Table 3 (PSO time and fitness against the iteration cap).

    .venv/bin/python benchmarks/ik.py                 # full size (config/config.yaml)
    .venv/bin/python benchmarks/ik.py --config config/smoke.yaml
"""
from __future__ import annotations

import argparse
import json

from pipeline.workflow.precheck import load_config
from pipeline.ik.baselines import run_benchmark

COLUMNS = ("arm", "method", "threads", "solves_per_s", "median_us", "success_rate", "ratio_vs_pso", "ratio_vs_ipopt")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", action="append", default=[], help="config override file(s)")
    ap.add_argument("--json", help="also write the raw result here")
    args = ap.parse_args()
    cfg = load_config("config/config.yaml", *args.config)
    out = run_benchmark(cfg["ik"]["arms"], cfg["ik"], cfg["seed"])
    print(f"load average before {out['load_before']}, after {out['load_after']} on {out['cores']} cores")
    print(" | ".join(COLUMNS))
    for r in out["rows"]:
        print(" | ".join(f"{r[c]:.4g}" if isinstance(r[c], float) else str(r[c]) for c in COLUMNS))
    print("Table 3: max_iterations | duration_s (ours, paper) | mean fitness (ours, paper)")
    for r in out["table3"]:
        print(f"{r['max_iterations']} | {r['duration_s']:.4g}, {r['paper_duration_s']} | "
              f"{r['fitness_mean']:.4g}, {r['paper_fitness']}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(out, fh, indent=2)


if __name__ == "__main__":
    main()
