"""The cost estimate bin/run prints before a run (pipeline/workflow/cost.py): jobs read from a dry
run, each priced from the calibration runs by its rule's work, confirmation above the threshold."""
from __future__ import annotations

import copy
import io

import pytest

from pipeline.workflow.precheck import load_config
from pipeline.workflow import cost
from pipeline.workflow.cost import Estimate, Job, confirm, estimate, jobs_from_dry_run, work

DRY_RUN = """Building DAG of jobs...
Job stats:
job           count
fk_check          2

[Fri Dec 18 16:57:01 2026]
rule ik_benchmark:
    input: casadi_models/arms/tomato7.yaml
    output: results/smoke/ik/benchmark.csv
    log: results/smoke/logs/ik/benchmark.log
    jobid: 100
    threads: 2
Shell command: None

[Fri Dec 18 16:57:01 2026]
localrule fk_check:
    input: casadi_models/arms/ur5e.yaml
    log: results/smoke/logs/fk_check/ur5e.log
    jobid: 3
    wildcards: arm=ur5e
Shell command: None

rule codesign_optimise:
    log: results/smoke/logs/codesign/a.log, results/smoke/logs/codesign/b.log
    wildcards: case=sweet_pepper, extra=x
rule all:
    input: results/smoke/ik/benchmark.csv
    jobid: 0
This was a dry-run (flag -n). The order of jobs does not reflect the order of execution.
"""


@pytest.fixture(scope="module")
def smoke():
    return load_config("config/config.yaml", "config/smoke.yaml")


@pytest.fixture(scope="module")
def full():
    return load_config("config/config.yaml")


def test_jobs_are_read_from_a_dry_run_without_rule_all():
    jobs = jobs_from_dry_run(DRY_RUN)
    assert jobs == [Job("ik_benchmark", {}, "results/smoke/logs/ik/benchmark.log"),
                    Job("fk_check", {"arm": "ur5e"}, "results/smoke/logs/fk_check/ur5e.log"),
                    Job("codesign_optimise", {"case": "sweet_pepper", "extra": "x"}, "results/smoke/logs/codesign/a.log")]


def test_work_grows_from_the_smoke_to_the_full_config(smoke, full):
    for rule in cost.WORK:
        wc = {"case": "tomato_harvest"} if rule.startswith("codesign") else {}
        assert work(rule, full, wc) >= work(rule, smoke, wc), rule


def test_work_follows_the_sizes_it_names(full):
    big = copy.deepcopy(full)
    big["vine_prune"]["optimisation"]["n_gen"] *= 10
    big["codesign"]["cases"][1]["optimiser"]["pop_size"] *= 4
    ratio = work("vine_optimisation", big, {}) / work("vine_optimisation", full, {})
    assert 5 < ratio <= 10
    assert work("codesign_optimise", big, {"case": "sweet_pepper"}) == pytest.approx(
        4 * work("codesign_optimise", full, {"case": "sweet_pepper"}))
    assert work("no_such_rule", full, {}) == 1.0


RATES = {"fixed_s": 1.0, "median_job_s": 2.0, "rules": {
    "r": [{"run": "a", "wildcards": {}, "work": 10.0, "cpu_s": 3.0},
          {"run": "b", "wildcards": {}, "work": 110.0, "cpu_s": 13.0}],
    "one": [{"run": "a", "wildcards": {"arm": "x"}, "work": 10.0, "cpu_s": 5.0},
            {"run": "a", "wildcards": {"arm": "y"}, "work": 10.0, "cpu_s": 7.0}],
}}


def test_a_job_is_priced_on_the_line_through_its_two_calibration_points(monkeypatch):
    monkeypatch.setitem(cost.WORK, "r", lambda c, w: c["w"])
    monkeypatch.setitem(cost.WORK, "one", lambda c, w: c["w"])
    price = lambda rule, w, wc=None: cost.job_cpu(Job(rule, wc or {}), {"w": w}, RATES)
    assert price("r", 10) == pytest.approx(3.0) and price("r", 110) == pytest.approx(13.0)
    assert price("r", 60) == pytest.approx(8.0)           # between the runs: interpolated
    assert price("r", 1010) == pytest.approx(103.0)       # beyond: the same line (2 + 0.1 w)
    # one calibration point: the fixed second plus the rest in proportion to the work
    assert price("one", 20, {"arm": "x"}) == pytest.approx(1.0 + 4.0 * 2)
    assert price("one", 10, {"arm": "z"}) == pytest.approx(6.0)   # a new arm: the mean job
    assert price("missing", 1) is None


def test_estimate_sums_jobs_and_prices_unknown_rules_as_a_median_job(monkeypatch):
    monkeypatch.setitem(cost.WORK, "r", lambda c, w: c["w"])
    est = estimate([Job("r"), Job("r"), Job("unknown")], {"w": 60}, RATES)
    assert est.total_s == pytest.approx(2 * 8.0 + 2.0)
    assert est.by_rule["r"] == (2, pytest.approx(16.0)) and est.unpriced == ("unknown",)
    text = "\n".join(est.lines())
    assert "3 jobs, about 18 CPU-s" in text and "unknown" in text


class _Tty(io.StringIO):
    def isatty(self):
        return True


@pytest.mark.parametrize("total_h, yes, stdin, ci, expect", [
    (0.5, False, None, "", True),            # below the threshold: no question
    (2.0, True, None, "", True),             # --yes
    (2.0, False, "y\n", "", True),           # a terminal: asked, yes
    (2.0, False, "\n", "", False),           # a terminal: asked, default no
    (2.0, False, None, "true", True),        # no terminal, CI=true: runs
    (2.0, False, None, "", False),           # no terminal, not CI: refused, naming --yes
])
def test_confirmation_above_the_threshold(monkeypatch, total_h, yes, stdin, ci, expect):
    monkeypatch.setenv("CI", ci)
    monkeypatch.delenv(cost.THRESHOLD_ENV, raising=False)
    out = io.StringIO()
    src = _Tty(stdin) if stdin is not None else io.StringIO()
    assert confirm(Estimate(3600 * total_h, {}), yes, stdin=src, out=out) is expect
    if not expect and stdin is None:
        assert "--yes" in out.getvalue() and cost.THRESHOLD_ENV in out.getvalue()


def test_the_threshold_is_set_by_its_environment_variable(monkeypatch):
    monkeypatch.setenv(cost.THRESHOLD_ENV, "0.25")
    monkeypatch.setenv("CI", "")
    assert not confirm(Estimate(1000.0, {}), False, stdin=io.StringIO(), out=io.StringIO())
    monkeypatch.setenv(cost.THRESHOLD_ENV, "1")
    assert confirm(Estimate(1000.0, {}), False, stdin=io.StringIO(), out=io.StringIO())


def test_job_cpu_line_of_a_log_is_read(tmp_path):
    from pipeline.core.logs import redirect_log

    log = tmp_path / "job.log"
    with redirect_log(log):
        sum(range(10**5))
    c = cost.job_log_cpu(log)
    assert c is not None and c > 0
    assert cost.job_log_cpu(tmp_path / "missing.log") is None


# --- the shipped calibration (pipeline/workflow/cost_rates.json) ----------------------------

def _jobs_of(rates, run: str) -> list[Job]:
    return [Job(rule, r["wildcards"]) for rule, recs in rates["rules"].items() for r in recs if r["run"] == run]


@pytest.fixture(scope="module")
def rates():
    return cost.load_rates()


def test_each_calibration_run_is_priced_at_its_measured_cpu_time(rates):
    for run, files in (("smoke", ["config/config.yaml", "config/smoke.yaml"]),
                       ("quarter", ["config/config.yaml", "config/quarter.yaml"])):
        est = estimate(_jobs_of(rates, run), load_config(*files), rates)
        assert est.total_s == pytest.approx(rates["jobs_cpu_s"][run], rel=0.1), run


def test_the_full_config_is_estimated_within_a_factor_2_of_its_measured_cpu_time(rates, full):
    # The quarter run has every job of the full DAG (same arms, cases and studies). A full run
    # on this machine (docs/usage.md, Run times, 2026-12-22) took 956 CPU-s summed over its jobs
    # (job logs; 22.4 CPU-min on 2026-12-18, before issue 26's changes).
    est = estimate(_jobs_of(rates, "quarter"), full, rates)
    assert 956 / 2 <= est.total_s <= 956 * 2
    assert est.total_s < cost.threshold_s()      # the shipped full config runs without asking


def test_sizes_at_the_schema_caps_ask_first(rates, full, monkeypatch):
    monkeypatch.setenv("CI", "")
    monkeypatch.delenv(cost.THRESHOLD_ENV, raising=False)
    big = copy.deepcopy(full)
    big["vine_prune"]["optimisation"].update(pop_size=100_000, n_gen=100_000)
    est = estimate(_jobs_of(rates, "quarter"), big, rates)
    assert est.total_s > 100 * 3600
    out = io.StringIO()
    assert not confirm(est, False, stdin=io.StringIO(), out=out) and "--yes" in out.getvalue()
