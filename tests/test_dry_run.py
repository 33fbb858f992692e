"""Dry runs are dry: ``bin/run smoke -n`` (and the other calls that run no job) changes no file
under results/, builds no report, and exits with Snakemake's own status. The one thing reading
the config writes is a design sweep's derived task and arm files (content-keyed, in the build
cache): they are the inputs of the DAG Snakemake plans.

bin/run runs in a copy of the workflow; its results/ holds this checkout's smoke outputs when
there are any (a real run's files, reports included), else a stand-in run folder with a report
pair, so that a dry run that rebuilt the HTML report (the old bin/run did) would be caught."""
from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
from pathlib import Path

import pytest

from pipeline.workflow.cost import is_dry_run, run_mode

ROOT = Path(__file__).resolve().parents[1]
PDF = "results/smoke/report/report.pdf"


def _tree(results: Path) -> dict[str, str]:
    """Every file and folder under ``results`` with its content hash (folders: "dir")."""
    out = {}
    for p in sorted(results.rglob("*")):
        rel = str(p.relative_to(results))
        out[rel] = "dir" if p.is_dir() else hashlib.sha256(p.read_bytes()).hexdigest()
    return out


@pytest.fixture(scope="module")
def workflow(tmp_path_factory) -> Path:
    dest = tmp_path_factory.mktemp("dry") / "wf"
    shutil.copytree(ROOT, dest, ignore=shutil.ignore_patterns(
        "results", ".venv", ".snakemake", ".git", "__pycache__", ".pytest_cache", "*.egg-info"))
    (dest / ".venv").symlink_to(ROOT / ".venv")
    # The copy shares this checkout's .venv: a set-up run from the copy (bin/run calls bin/setup)
    # would point the editable install at the temporary copy. The set-up is not under test here.
    (dest / "bin/setup").write_text("#!/usr/bin/env bash\nexit 0\n")
    if (ROOT / "results/smoke").is_dir():
        shutil.copytree(ROOT / "results/smoke", dest / "results/smoke", ignore=shutil.ignore_patterns("_build"))
    else:
        report = dest / "results/smoke/report"
        report.mkdir(parents=True)
        (report / "report.html").write_text("<html>the last good run's report</html>\n")
        (report / "report.pdf").write_bytes(b"%PDF-1.4 the last good run's report\n")
        (dest / "results/smoke/ik").mkdir()
        (dest / "results/smoke/ik/summary.json").write_text('{"study": "ik"}\n')
    return dest


def _bin_run(wf: Path, *args: str) -> subprocess.CompletedProcess:
    env = dict(os.environ, AGRI_ARM_BUILD_CACHE=str(wf / "build-cache"))
    return subprocess.run(["bash", "bin/run", "smoke", *args], cwd=wf, env=env, capture_output=True, text=True,
                          timeout=600)


def _snakemake(wf: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(wf / ".venv/bin/snakemake"), "--profile", "profiles/local", "--cores", "2",
                           "--configfile", "config/smoke.yaml", *args], cwd=wf, capture_output=True, text=True,
                          timeout=600)


@pytest.fixture(scope="module")
def dry_run(workflow):
    """``dry_run(*args)``: (results/ before, the bin/run call, results/ after) of ``bin/run smoke *args``
    from a results/ without its _build folder; each call made once per module (bin/run plans
    the whole smoke DAG, ~10 CPU-s), so the tests of one call share it."""
    done = {}

    def run(*args: str):
        if args not in done:
            shutil.rmtree(workflow / "results/_build", ignore_errors=True)
            before = _tree(workflow / "results")
            r = _bin_run(workflow, *args)
            done[args] = before, r, _tree(workflow / "results")
        return done[args]
    return run


@pytest.mark.parametrize("args", [["-n"], ["--list-target-rules"]])
def test_a_dry_run_changes_nothing_under_results(dry_run, args):
    before, r, after = dry_run(*args)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    # reading the config writes the smoke sweep's derived task files (content-keyed DAG inputs,
    # always in this workflow's results/_build); nothing else is new, nothing old changed
    new = {k: v for k, v in after.items() if k not in before}
    assert new == _derived_inputs(new) and any(k.startswith("_build/tasks/") for k in new)
    assert {k: v for k, v in after.items() if k in before} == before
    assert "--report" not in r.stdout + r.stderr and "HTML report:" not in r.stdout


def test_a_dry_run_prints_the_cost_estimate(dry_run):
    _, r, _ = dry_run("-n")
    assert r.returncode == 0
    assert "[run] cost estimate:" in r.stdout + r.stderr


def _derived_inputs(tree: dict[str, str]) -> dict[str, str]:
    """The design sweeps' derived task and arm files of a tree (pipeline/workflow/sweeps.py) and
    the rule scripts' import lists (pipeline/core/provenance.py): the content-keyed build cache
    that every Snakemake start reads."""
    return {k: v for k, v in tree.items()
            if k.startswith(("_build/tasks", "_build/arms", "_build/imports")) or k == "_build"}


def test_a_failing_dry_run_exits_with_snakemakes_status_and_writes_nothing(workflow):
    shutil.rmtree(workflow / "results/_build", ignore_errors=True)
    before = _tree(workflow / "results")
    bad = "results/smoke/no_rule_makes_this.txt"
    want = _snakemake(workflow, "-n", bad).returncode
    r = _bin_run(workflow, "-n", bad)
    assert want != 0 and r.returncode == want
    after = _tree(workflow / "results")
    # the smoke sweep's derived task files, content-keyed, land in results/_build (the DAG's
    # inputs, written when the config is read); nothing else
    new = {k: v for k, v in after.items() if k not in before}
    assert new == _derived_inputs(new) and any(k.startswith("_build/tasks/") for k in new)
    assert {k: v for k, v in after.items() if k in before} == before


# --- which calls run jobs (Snakemake's own argument parser) ---------------------------------

@pytest.mark.parametrize("args", [
    ["-n"], ["--dry-run"], ["--dryrun"], ["-np"], ["-pn"], ["--summary"], ["-S"], ["--detailed-summary"],
    ["--list-rules"], ["-l"], ["--list-target-rules"], ["--lt"], ["--list-changes", "code"], ["--lc", "params"],
    ["--list-input-changes"], ["--list-params-changes"], ["--list-untracked"], ["--lint"], ["--lint", "json"],
    ["--dag"], ["--rulegraph"], ["--filegraph"], ["--d3dag"], ["--report"], ["--report", "x.html"], ["--unlock"],
    ["--touch"], ["-t"], ["--cleanup-metadata", "a.txt"], ["--delete-all-output"], ["--delete-temp-output"],
    ["--print-compilation"], ["--containerize"], ["--export-cwl", "wf.cwl"], ["--archive", "a.tar.gz"],
    ["--executor", "dryrun"], ["--conda-create-envs-only"], ["--help"], ["--version"], ["--no-such-flag"],
    ["--cores", "2", "-n", "results/smoke/ik/summary.json"],
])
def test_calls_that_run_no_job_are_dry(args):
    assert run_mode(["--profile", "profiles/local", *args], [PDF]) == "dry"


@pytest.mark.parametrize("args, mode", [
    ([], "full"), (["--cores", "2"], "full"), (["--forceall"], "full"), (["-F", "-p"], "full"), ([PDF], "full"),
    (["--configfile", "config/smoke.yaml"], "full"), (["results/smoke/ik/summary.json"], "partial"),
    (["--until", "ik_benchmark"], "partial"), (["--omit-from", "report_pdf"], "partial"),
    (["--allowed-rules", "fk_check"], "partial"), (["--batch", "all=1/2"], "partial"),
    ([PDF, "--until", "ik_benchmark"], "partial"),
])
def test_runs_are_full_or_partial(args, mode):
    assert run_mode(args, [PDF]) == mode


def test_is_dry_run_only_for_n():
    assert is_dry_run(["-n"]) and is_dry_run(["-pn", "--cores", "2"]) and not is_dry_run(["--summary"])
