"""Cluster execution: profiles parse, threads reach the IK engine, and a fake batch
scheduler (tests/fake_cluster/) driven by the cluster-generic executor gives the same
results as a local run."""
from __future__ import annotations

import csv
import importlib.util
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from casadi_models.codegen import default_cache_dir
from casadi_models.ik import MIN_TARGETS_PER_THREAD, env_threads, threads_for
from pipeline.core.logs import redirect_log

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
HAS_GENERIC = importlib.util.find_spec("snakemake_executor_plugin_cluster_generic") is not None
HAS_SLURM = importlib.util.find_spec("snakemake_executor_plugin_slurm") is not None
needs_generic = pytest.mark.skipif(not HAS_GENERIC, reason='pip install -e ".[cluster]" (cluster-generic plugin)')
needs_slurm = pytest.mark.skipif(not HAS_SLURM, reason='pip install -e ".[cluster]" (slurm plugin)')
# The fake-cluster end-to-end runs (two workflow runs, the suite's longest fixture) are
# `slow`: .ci/run runs the same sub-DAG on a real Slurm and compares it with its local run
# (tests/slurm/run_smoke.sh); they run with --run-slow (nightly CI job).

# A small sub-DAG with cluster jobs (one of them OpenMP IK with threads from the workflow
# profile) and localrules; the whole smoke workflow takes over a minute per run here.
TARGET = "results/smoke/apple_pick/summary.json"
CLUSTER_RULES = {"apple_workspace", "apple_ik_check", "apple_trajectories"}
LOCAL_RULES = {"apple_checks", "apple_summary"}


# --- threads -------------------------------------------------------------------------

def test_engine_threads_follow_omp_num_threads(monkeypatch):
    N = 64 * MIN_TARGETS_PER_THREAD
    monkeypatch.setenv("OMP_NUM_THREADS", "3")
    assert env_threads() == 3 and threads_for(0, N) == 3
    assert threads_for(5, N) == 5  # an explicit request wins
    assert threads_for(0, MIN_TARGETS_PER_THREAD) == 1  # small batches stay serial
    monkeypatch.setenv("OMP_NUM_THREADS", "2,1")  # OpenMP's nested list: first level
    assert threads_for(0, N) == 2
    monkeypatch.delenv("OMP_NUM_THREADS")
    assert env_threads() is None and threads_for(0, N) == min(len(os.sched_getaffinity(0)), 64)


@pytest.mark.parametrize("bad", ["0", "many", "-2", "2000"])
def test_bad_omp_num_threads_is_an_error(monkeypatch, bad):
    monkeypatch.setenv("OMP_NUM_THREADS", bad)
    with pytest.raises(ValueError, match=r"OMP_NUM_THREADS = .*\[1, 1024\]"):
        threads_for(0, 10_000)


def test_rule_log_records_threads(tmp_path, monkeypatch):
    monkeypatch.setenv("OMP_NUM_THREADS", "7")
    log = tmp_path / "job.log"
    with redirect_log(log):
        print("work")
    first = log.read_text().splitlines()[0]
    assert "OMP_NUM_THREADS=7" in first and f"{len(os.sched_getaffinity(0))} CPUs available" in first


# --- profiles ------------------------------------------------------------------------

def _snakemake(args: list[str], cwd: Path, env: dict | None = None, timeout: int = 300):
    return subprocess.run(SNAKEMAKE + args, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)


# slurm: `slow`, as .ci/run's real-Slurm step runs part of the smoke DAG through profiles/slurm
# with the workflow profile (tests/slurm/run_smoke.sh); nothing in CI's fast job uses generic.
@pytest.mark.parametrize("profile", [
    pytest.param("slurm", marks=[needs_slurm, pytest.mark.slow]), pytest.param("generic", marks=needs_generic)])
def test_cluster_profile_dry_run_parses(profile):
    r = _snakemake(["--profile", f"profiles/{profile}", "-n", "--forceall", "--quiet", "rules"], ROOT)
    assert r.returncode == 0, r.stderr[-3000:]
    assert f"profiles {'profiles/' + profile} and workflow specific profile profiles/default" in r.stderr


# --- fake cluster end to end ---------------------------------------------------------

def _copy_workflow(dest: Path) -> Path:
    """The workflow's files without results/, .venv/ or .snakemake/."""
    shutil.copytree(ROOT, dest, ignore=shutil.ignore_patterns(
        "results", ".venv", ".snakemake", ".git", "__pycache__", ".pytest_cache", "*.egg-info"))
    return dest


def _drop_runtimes(x):
    if isinstance(x, dict):
        return {k: _drop_runtimes(v) for k, v in x.items() if k not in ("runtime_s", "versions")}
    if isinstance(x, list):
        return [_drop_runtimes(v) for v in x]
    return x


def _data_files(results: Path) -> dict[str, Path]:
    return {str(p.relative_to(results)): p for p in results.rglob("*")
            if p.is_file() and p.parts[len(results.parts)] not in ("logs", "benchmarks", "_build")}


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory):
    """The target run locally and through the fake scheduler, in two copies of the workflow.

    Returns the two runs' folders (results/smoke) and the jobs the fake scheduler got.
    Compiled code comes from the repository's content-keyed cache (results/_build or
    $AGRI_ARM_BUILD_CACHE), shared with the other tests and the smoke run."""
    base = tmp_path_factory.mktemp("cluster")
    env = dict(os.environ, AGRI_ARM_BUILD_CACHE=str(default_cache_dir()), FAKE_CLUSTER_DIR=str(base / "fake"))
    env.pop("OMP_NUM_THREADS", None)
    common = [TARGET, "--configfile", "config/smoke.yaml"]  # target first: --configfile takes a list
    local = _copy_workflow(base / "local")
    r = _snakemake(common + ["--profile", "profiles/local", "--cores", "2"], local, env)
    assert r.returncode == 0, r.stderr[-3000:]
    fake = ROOT / "tests/fake_cluster"
    cluster = _copy_workflow(base / "cluster")
    r = _snakemake(common + ["--profile", "profiles/generic", "--jobs", "3", "--local-cores", "2",
                    "--cluster-generic-submit-cmd",
                    f"{fake}/submit.sh {{threads}} {{resources.mem_mb}} {{resources.runtime}} {{rule}}",
                    "--cluster-generic-status-cmd", f"{fake}/status.sh",
                    "--cluster-generic-cancel-cmd", f"{fake}/cancel.sh",
                    "--seconds-between-status-checks", "1", "--latency-wait", "5"], cluster, env)
    assert r.returncode == 0, r.stderr[-3000:]
    with open(base / "fake/submitted.tsv") as fh:
        submitted = list(csv.reader(fh, delimiter="\t"))
    return local / "results" / "smoke", cluster / "results" / "smoke", submitted


@needs_generic
@pytest.mark.slow
def test_fake_cluster_runs_the_cluster_rules_as_jobs_with_profile_resources(two_runs):
    _, _, submitted = two_runs
    by_rule = {row[1]: row for row in submitted}
    assert set(by_rule) == CLUSTER_RULES and len(submitted) == len(CLUSTER_RULES)
    assert not LOCAL_RULES & set(by_rule)
    # profiles/default: apple_ik_check gets 2 threads, every rule 1000 MB and 10 min here.
    assert by_rule["apple_ik_check"][2:] == ["2", "1000", "10"]
    assert by_rule["apple_workspace"][2:] == ["1", "1000", "10"]


@needs_generic
@pytest.mark.slow
def test_fake_cluster_ik_job_uses_the_threads_it_asked_for(two_runs):
    _, cluster, _ = two_runs
    first = (cluster / "logs/apple_pick/apple_ik_check.log").read_text().splitlines()[0]
    assert "OMP_NUM_THREADS=2" in first
    assert f"{min(2, os.cpu_count())} CPUs available" in first  # taskset by submit.sh


@needs_generic
@pytest.mark.slow
def test_fake_cluster_results_equal_local_results(two_runs):
    local, cluster, _ = two_runs
    a, b = _data_files(local), _data_files(cluster)
    assert set(a) == set(b) and "apple_pick/summary.json" in a
    sa, sb = (json.loads((d / "apple_pick/summary.json").read_text()) for d in (local, cluster))
    assert _drop_runtimes(sa) == _drop_runtimes(sb)
    for name in a:
        if name.endswith(".csv"):
            assert a[name].read_bytes() == b[name].read_bytes(), name


# --- issue 10: a real Slurm --------------------------------------------------------------

def _fake_sinfo(tmp_path: Path, lines: str) -> dict:
    """PATH with an `sinfo` printing ``lines`` (its args in sinfo.args)."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    (bin_dir / "sinfo").write_text(f'#!/bin/sh\necho "$@" > {tmp_path}/sinfo.args\nprintf "{lines}"\n')
    (bin_dir / "sinfo").chmod(0o755)
    return dict(os.environ, PATH=f"{bin_dir}:{os.environ['PATH']}")


def test_slurm_max_threads_is_the_largest_node_of_the_default_partition(tmp_path):
    env = _fake_sinfo(tmp_path, "big 64\\nsmall* 2\\nsmall* 8+\\n")
    r = subprocess.run(["bash", str(ROOT / "profiles/slurm/max-threads.sh")], env=env, capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.strip() == "8"


def test_slurm_max_threads_follows_the_profile_partition(tmp_path):
    prof = tmp_path / "slurm"
    shutil.copytree(ROOT / "profiles/slurm", prof)
    cfg = prof / "config.yaml"
    cfg.write_text(cfg.read_text().replace('# slurm_partition: "my_partition"', 'slurm_partition: "gpu"  # site'))
    env = _fake_sinfo(tmp_path, "4\\n16\\n")
    r = subprocess.run(["bash", str(prof / "max-threads.sh")], env=env, capture_output=True, text=True)
    assert r.stdout.strip() == "16" and "-p gpu" in (tmp_path / "sinfo.args").read_text()


def test_slurm_profile_works_without_accounting_and_keeps_job_logs():
    from pipeline.core.yamlio import load_yaml
    prof = load_yaml(ROOT / "profiles/slurm/config.yaml")
    assert prof["slurm-status-command"] == "squeue" and prof["slurm-keep-successful-logs"] is True
    assert prof["rerun-incomplete"] is True
    # squeue forgets a finished job after MinJobAge (default 300 s); the plugin needs 3x the first wait.
    assert 3 * prof["slurm-init-seconds-before-status-checks"] <= 300


def test_compare_ignores_planner_names_of_timing_rows_but_not_results(tmp_path):
    spec = importlib.util.spec_from_file_location("compare", ROOT / "tests/fake_cluster/compare.py")
    compare = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(compare)

    def summary(fastest, success, by_time):
        return {"headline": [
            {"quantity": f"Test 2 median time, fastest ({fastest})", "unit": "s", "paper": 5, "ours": 0.01, "note": ""},
            {"quantity": "Test 2 success, best planner (RRTConnect)", "unit": "%", "paper": 100, "ours": success,
             "note": ""}],
            "details": {"ranking": {"best_by_time": by_time, "best_by_checks": "RRTConnect"}}}

    a = summary("RRTConnect", 100.0, "RRTConnect")
    assert compare.strip(a) == compare.strip(summary("KPIECE", 100.0, "KPIECE"))
    assert compare.strip(a) != compare.strip(summary("RRTConnect", 90.0, "RRTConnect"))
    for d, s in ((tmp_path / "x", a), (tmp_path / "y", summary("RRT", 100.0, "RRT"))):
        (d / "results/smoke/vine_prune").mkdir(parents=True)
        (d / "results/smoke/vine_prune/summary.json").write_text(json.dumps(s))
    assert compare.main(tmp_path / "x", tmp_path / "y", "smoke") == 0


def test_compare_subset_needs_every_cluster_summary_locally_and_equal(tmp_path):
    spec = importlib.util.spec_from_file_location("compare", ROOT / "tests/fake_cluster/compare.py")
    compare = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(compare)
    row = {"quantity": "q", "unit": "mm", "paper": 1.0, "ours": 2.0, "note": ""}
    for study in ("apple_pick", "vine_prune"):
        (tmp_path / f"local/results/smoke/{study}").mkdir(parents=True)
        (tmp_path / f"local/results/smoke/{study}/summary.json").write_text(json.dumps({"headline": [row]}))
    (tmp_path / "cluster/results/smoke/apple_pick").mkdir(parents=True)
    out = tmp_path / "cluster/results/smoke/apple_pick/summary.json"
    out.write_text(json.dumps({"headline": [row]}))
    local, cluster = tmp_path / "local", tmp_path / "cluster"
    assert compare.main(local, cluster, "smoke") == 1  # the cluster lacks vine_prune
    assert compare.main(local, cluster, "smoke", subset=True) == 0
    out.write_text(json.dumps({"headline": [dict(row, ours=3.0)]}))
    assert compare.main(local, cluster, "smoke", subset=True) == 1  # a computed value differs
    out.unlink()
    assert compare.main(local, cluster, "smoke", subset=True) == 1  # nothing to compare
