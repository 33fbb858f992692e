"""The speed record: every rate the run measured beside the baseline the same job measured,
read from summaries (nothing timed), with the ratio and its interval where one was sized."""
import csv

import pytest

from pipeline.reporting.speed import CSV_COLUMNS, plot, speed_record, write


def _ik():
    eng = {"arm": "apple6", "method": "engine (C LM)", "threads": 2, "n_targets": 1000, "solves_per_s": 20000.0,
           "success_rate": 1.0, "ratio_vs_pso": 2000.0, "ratio_vs_pso_interval": [1800.0, 2300.0],
           "ratio_vs_ipopt": 400.0, "ratio_vs_ipopt_interval": [350.0, 450.0]}
    one = {**eng, "threads": 1, "solves_per_s": 12000.0, "ratio_vs_pso": 1200.0, "ratio_vs_ipopt": 240.0}
    pso = {"arm": "apple6", "method": "PSO", "threads": 1, "n_targets": 93, "solves_per_s": 10.0, "success_rate": 0.0}
    ipo = {"arm": "apple6", "method": "IPOPT (casadi.nlpsol)", "threads": 1, "n_targets": 300, "solves_per_s": 50.0,
           "success_rate": 0.99}
    rtb = {"arm": "apple6", "method": "roboticstoolbox ik_LM (C++)", "threads": 1, "n_targets": 300,
           "solves_per_s": 8000.0, "success_rate": 1.0}
    return {"headline": [], "details": {"rows": [eng, one, pso, ipo, rtb]}}


def test_rows_ratios_and_intervals_come_from_the_summaries(tmp_path):
    summaries = {
        "ik": _ik(),
        "tomato_prune": {"headline": [], "details": {"baseline": {"n_forms": 20, "seconds_per_form_paper": 0.02,
                                                                  "seconds_per_form_ours": 0.0004, "speedup": 50.0}}},
        "vine_prune": {"headline": [{"quantity": "Test 2 median planner time, RRT", "unit": "s", "ours": 0.004,
                                     "paper": 5.0, "note": "native C++. More."},
                                    {"quantity": "Test 2 median planner time ratio, A / B", "unit": "-", "ours": 3.0,
                                     "paper": 2.0, "note": ""}], "details": {}},
        "codesign/mine": {"headline": [], "details": {"case": "mine", "n_evaluations": 120, "optimise_runtime_s": 2.0}},
        "apple_pick": {"headline": [{"quantity": "cycle time per fruit", "unit": "s", "ours": 8.0, "paper": 7.6,
                                     "note": ""}], "details": {}},   # a motion's duration is not a computing rate
    }
    rows = speed_record(summaries)
    ik = [r for r in rows if r["study"] == "ik"]
    assert len(ik) == 6 and ik[0]["measured"] == "ik: IK engine, apple6, 2 threads"
    assert (ik[0]["ratio"], ik[0]["ratio_lo"], ik[0]["ratio_hi"]) == (2000.0, 1800.0, 2300.0)
    rtb = [r for r in ik if r["baseline"].startswith("roboticstoolbox")]
    assert ik[0]["baseline"] == "PSO (Peng et al.)"
    assert [r["ratio"] for r in rtb] == [pytest.approx(2.5), pytest.approx(1.5)] and rtb[0]["ratio_lo"] is None
    tp, = [r for r in rows if r["study"] == "tomato_prune"]
    assert tp["ours"] == pytest.approx(2500.0) and tp["baseline_value"] == pytest.approx(50.0) and tp["ratio"] == 50.0
    vp, = [r for r in rows if r["study"] == "vine_prune"]                         # the ratio row is not a time
    assert vp["ratio"] == pytest.approx(1250.0) and vp["note"].endswith("native C++")
    cd, = [r for r in rows if r["study"] == "codesign/mine"]
    assert cd["ours"] == 60.0 and cd["baseline"] == "" and cd["ratio"] is None
    assert not [r for r in rows if r["study"] == "apple_pick"]
    write(rows, tmp_path / "speed.csv", tmp_path / "speed.json")
    with open(tmp_path / "speed.csv") as f:
        got = list(csv.DictReader(f))
    assert tuple(got[0]) == CSV_COLUMNS and len(got) == len(rows)
    plot(rows, tmp_path / "speed.png")
    assert (tmp_path / "speed.png").stat().st_size > 0
