"""Compare every results/<run>/<study>/summary.json of two runs, apart from measured timings.

    python compare.py [--subset] LOCAL_DIR CLUSTER_DIR [RUN]   (workflow folders; exit 1 on a difference)

RUN (e.g. smoke) limits the comparison to results/RUN/. ``--subset``: the cluster ran only
some targets, so every summary it wrote must be among the local run's and equal to it (at
least one); without it both runs must hold the same summaries. Timings (runtimes, solves per
second, speed-ups, load averages, fields named ``wall_*``) differ from run to run on a
shared machine; every computed result must be identical. A timing row keeps its quantity
without what is in parentheses, so a row naming whichever planner was fastest on that run
cannot fail a correct run (vine_prune now names planners fixed by config; this stays as
a guard).
"""
import json
import re
import sys
from pathlib import Path

# wall_*, cpu_s*: measured times; _time_..._s, _by_time: older planner timings and rankings by them;
# median_s_*, *_timed: a baseline's measured median-time interval and how many solves it took to
# reach it (pipeline/ik/baselines.py sized_run: the counted targets are not timings)
TIMING_KEY = re.compile(r"runtime|versions|^cpu_s|_per_s$|_per_s_|_us$|^ratio_vs|^speed_ratio|duration_s|seconds|speedup|^load_|^wall_"
                        r"|_time_\w*_s$|_by_time$|^median_s_|_timed$")


def is_timing_row(row: dict) -> bool:
    """A headline row whose value is a measured time or speed."""
    return row["unit"] in ("s", "1/s") or re.fullmatch(r"(forms|solves|designs|queries)/s", row["unit"]) is not None \
        or "speed-up" in row["quantity"] or "faster" in row["note"] \
        or "the paper's time" in row["note"] or "load average" in row["note"] \
        or ("time" in row["quantity"] and "ratio" in row["quantity"])  # a ratio of two timings


def strip(x, key=""):
    """The summary without timing entries (timing headline rows keep quantity, unit, paper)."""
    if isinstance(x, dict):
        if {"quantity", "unit", "ours", "note"} <= set(x) and is_timing_row(x):
            return {"quantity": re.sub(r"\s*\([^)]*\)", "", x["quantity"]), "unit": x["unit"], "paper": x["paper"]}
        return {k: strip(v, k) for k, v in x.items() if not TIMING_KEY.search(k)}
    return [strip(v) for v in x] if isinstance(x, list) else x


def main(local: Path, cluster: Path, run: str = "*", subset: bool = False) -> int:
    a = sorted(p.relative_to(local) for p in local.glob(f"results/{run}/**/summary.json"))
    b = sorted(p.relative_to(cluster) for p in cluster.glob(f"results/{run}/**/summary.json"))
    if (not set(b) <= set(a) if subset else a != b) or not b:
        print(f"summaries differ: {[str(x) for x in a]} (local) vs {[str(x) for x in b]} (cluster)")
        return 1
    differ = [str(p) for p in b if strip(json.loads((local / p).read_text()))
              != strip(json.loads((cluster / p).read_text()))]
    print(f"{len(b)} summaries{f' (of {len(a)} local)' if subset else ''}; differing apart from timings: {differ or 'none'}")
    return 1 if differ else 0


if __name__ == "__main__":
    args = sys.argv[1:]
    sub = "--subset" in args
    args = [x for x in args if x != "--subset"]
    sys.exit(main(Path(args[0]), Path(args[1]), *args[2:3], subset=sub))
