"""Timings never decide a verdict on their own: the timing rows of every study (ik's PSO time per
IK solve, vine_prune's Test 2 planner times) carry no tolerance; only ratios of two timings
from the same job do, so a machine 3 times slower or faster, or a busy one, gives the same
verdicts."""
from __future__ import annotations

import copy
import subprocess
import sys

import pytest

from pipeline.ik.baselines import headlines as ik_headlines
from pipeline.ik.baselines import table3
from pipeline.reporting.overview import overview
from pipeline.vine_prune.summary import RATIO_ROW, _planning_rows

TIMING_KEYS = ("duration_s", "cpu_s", "cpu_s_per_pose")


def _scaled(x, factor: float):
    """``x`` with every timing field (``wall_*``, durations, CPU times) multiplied by ``factor``."""
    if isinstance(x, dict):
        return {k: (_times(v, factor) if (k.startswith("wall_") or k in TIMING_KEYS) else _scaled(v, factor))
                for k, v in x.items()}
    if isinstance(x, list):
        return [_scaled(v, factor) for v in x]
    return x


def _times(v, factor):
    if isinstance(v, list):
        return [_times(t, factor) for t in v]
    return v * factor if isinstance(v, (int, float)) else v


def _verdicts(rows) -> dict[str, str | None]:
    return {h.quantity: h.verdict for h in rows}


@pytest.fixture(scope="module")
def ik_result():
    from casadi_models.kinematics import kinematics

    # Two real poses at two caps (about a second of CPU): the same timing fields as a run.
    return {"rows": [], "arms": [], "table3": table3(kinematics("tomato7"), 2, [50, 200], seed=3, log=lambda *a: None)}


def _planning(wall_best: float, wall_worst: float) -> dict:
    def row(name, median, paper_t1):
        return {"planner": name, "test1_success_pct": 100.0, "paper_test1_success_pct": paper_t1, "test1_runs": 2,
                "test2_success_pct": 90.0, "test2_queries": 11, "test2_checks_mean": 1500.0,
                "wall_test2_median_s": median, "wall_test2_mean_s": 1.3 * median, "wall_us_per_check": 40.0}

    table = [row("LazyRRT", wall_best, 100.0), row("RRTConnect", 0.5 * wall_best, 100.0),
             row("KPIECE", wall_worst, 50.0)]
    order = ["RRTConnect", "LazyRRT", "KPIECE"]
    return {"table": table, "ompl_version": "1.6.0", "paper": {"best": "LazyRRT", "worst": "KPIECE"},
            "termination": {"max_checks": 100000, "max_samples": 20000},
            "ranking": {"order": order, "rank": {n: i + 1 for i, n in enumerate(order)}, "best": order[0],
                        "worst": order[-1], "wall_order_by_median": order}}


def test_ik_timing_rows_keep_their_verdicts_on_a_machine_3x_slower_or_faster(ik_result):
    base = _verdicts(ik_headlines(ik_result))
    absolute = next(q for q in base if q.startswith("PSO time per IK solve, 200"))
    ratio = next(q for q in base if q.startswith("PSO time per IK solve ratio"))
    assert base[absolute] is None      # no tolerance: an absolute time measures the machine
    assert base[ratio] in ("agrees", "differs")
    for factor in (3.0, 1 / 3.0):
        assert _verdicts(ik_headlines(_scaled(copy.deepcopy(ik_result), factor))) == base


def test_vine_planner_time_rows_keep_their_verdicts_on_a_machine_3x_slower_or_faster():
    for best, worst in ((0.01, 0.04), (0.01, 0.01), (0.2, 0.03)):   # agrees, differs, differs
        pl = _planning(best, worst)
        base = _verdicts(_planning_rows(pl))
        times = [q for q in base if q.startswith("Test 2 median planner time")]
        assert len(times) == 3 and all(base[q] is None for q in times if not q.startswith(RATIO_ROW))
        assert base[next(q for q in times if q.startswith(RATIO_ROW))] in ("agrees", "differs")
        for factor in (3.0, 1 / 3.0):
            assert _verdicts(_planning_rows(_scaled(pl, factor))) == base


def test_vine_ratio_row_is_left_out_without_both_paper_planners():
    pl = _planning(0.01, 0.04)
    pl["table"] = [r for r in pl["table"] if r["planner"] != "KPIECE"]
    pl["ranking"] = {**pl["ranking"], "order": ["RRTConnect", "LazyRRT"], "worst": "LazyRRT"}
    rows = _planning_rows(pl)   # no error for a tolerance without its row
    assert not any(h.quantity.startswith(RATIO_ROW) for h in rows)


def _busy_loop():
    return subprocess.Popen([sys.executable, "-c", "while True: pass"])


def test_overview_verdicts_are_the_same_on_an_idle_and_a_busy_machine():
    """The whole chain: real Table 3 timings -> ik headline rows -> the overview, once with the
    machine as it is and once with a busy-loop process beside it on every core."""
    import os

    from casadi_models.kinematics import kinematics

    kin = kinematics("tomato7")

    def summaries():
        t3 = table3(kin, 3, [50, 200], seed=4, log=lambda *a: None)
        rows = ik_headlines({"rows": [], "arms": [], "table3": t3})
        return {"ik": {"headline": [h.as_dict() for h in rows]}}

    idle = overview(summaries(), ["ik"])
    loops = [_busy_loop() for _ in range(len(os.sched_getaffinity(0)))]
    try:
        busy = overview(summaries(), ["ik"])
    finally:
        for p in loops:
            p.kill()
            p.wait()
    assert [(r["quantity"], r["verdict"]) for r in busy["rows"]] == [(r["quantity"], r["verdict"]) for r in idle["rows"]]
    assert busy["counts"] == idle["counts"]
