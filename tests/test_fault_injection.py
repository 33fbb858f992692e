"""Fault injection: bin/run killed with SIGKILL at a seeded random job boundary, then run again
with the same command, ends with the same summaries as a run that was never interrupted.

A cheap part of the smoke DAG (apple_pick's five jobs, two of them cluster-sized, up to its
summary.json) runs in a copy of the workflow, killed (the whole process group, as a lost
terminal or an OOM kill would) when the seeded k-th job has finished, with jobs still running,
and resumed by the same bin/run command (stale lock removed by pipeline/core/resume.py,
unfinished outputs rerun by the profile's rerun-incomplete). The uninterrupted reference is
computed in the same copy afterwards: the jobs that had finished before the kill ran to their
end untouched, so every job that had not (the ones the kill cut short or never started) is
forced to run again, without interruption, from those outputs (``--forcerun``); a resume that
kept a cut-short job's partial output would give another summary than that run (or none).
Compiled code comes from the shared content-keyed cache (results/_build), as in the smoke run.
"""
from __future__ import annotations

import importlib.util
import json
import os
import random
import re
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pytest

from casadi_models.codegen import default_cache_dir

ROOT = Path(__file__).resolve().parents[1]
TARGET = "results/smoke/apple_pick/summary.json"
RULES = ("apple_workspace", "apple_ik_check", "apple_trajectories", "apple_checks", "apple_summary")
N_JOBS = len(RULES)   # one job each
SEED = 20261218       # which boundary the run is killed at
TIMEOUT_S = 900

spec = importlib.util.spec_from_file_location("compare", ROOT / "tests/fake_cluster/compare.py")
compare = importlib.util.module_from_spec(spec)
spec.loader.exec_module(compare)


def _copy_workflow(dest: Path) -> Path:
    """The workflow's files (its .venv linked, not copied) without results or Snakemake state."""
    shutil.copytree(ROOT, dest, ignore=shutil.ignore_patterns(
        "results", ".venv", ".snakemake", ".git", "__pycache__", ".pytest_cache", "*.egg-info"))
    (dest / ".venv").symlink_to(ROOT / ".venv")
    # The copy shares this checkout's .venv: a set-up run from the copy (bin/run calls bin/setup)
    # would point the editable install at the temporary copy. The set-up is not under test here.
    (dest / "bin/setup").write_text("#!/usr/bin/env bash\nexit 0\n")
    return dest


def _env() -> dict:
    # compiled code from the shared cache, as tests/test_cluster.py and the smoke run: not under test here
    env = dict(os.environ, AGRI_ARM_BUILD_CACHE=str(default_cache_dir()), PYTHONUNBUFFERED="1")
    env.pop("OMP_NUM_THREADS", None)
    return env


def _command() -> list[str]:
    return ["bash", "bin/run", "smoke", TARGET]


def _finished(log: Path) -> int:
    found = re.findall(r"^(\d+) of \d+ steps", log.read_text(errors="replace"), re.M) if log.exists() else []
    return int(found[-1]) if found else 0


def _run_killed_at(wf: Path, env: dict, k: int) -> None:
    """Start bin/run, SIGKILL its whole process group once ``k`` jobs have finished."""
    log = wf / "killed_run.log"
    with open(log, "w") as fh:
        p = subprocess.Popen(_command(), cwd=wf, env=env, stdout=fh, stderr=subprocess.STDOUT, start_new_session=True)
    deadline = time.time() + TIMEOUT_S
    while _finished(log) < k:
        assert p.poll() is None, f"the run ended before job {k}:\n{log.read_text()[-3000:]}"
        assert time.time() < deadline, "the run took too long"
        time.sleep(0.2)
    os.killpg(p.pid, signal.SIGKILL)
    p.wait(timeout=60)


def _summary(wf: Path) -> dict:
    return compare.strip(json.loads((wf / TARGET).read_text()))


def _finished_rules(log: Path) -> set[str]:
    """The rules whose jobs ran to their end in a run's log."""
    return set(re.findall(r"^Finished jobid: \d+ \(Rule: (\w+)\)", log.read_text(errors="replace"), re.M))


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    env = _env()
    killed = _copy_workflow(tmp_path_factory.mktemp("fault") / "killed")
    # a boundary before the last job (the summary) can start, so that it is certainly left to the resume
    k = random.Random(SEED).randint(1, N_JOBS - 2)
    _run_killed_at(killed, env, k)
    lock_left = any((killed / ".snakemake/locks").glob("*.lock"))
    summary_after_kill = (killed / TARGET).exists()
    done_before_kill = _finished_rules(killed / "killed_run.log")
    r = subprocess.run(_command(), cwd=killed, env=env, capture_output=True, text=True, timeout=TIMEOUT_S)
    resumed = _summary(killed) if r.returncode == 0 else None
    # The uninterrupted run: every job that had not finished before the kill, run again from the
    # finished ones' outputs (--forcerun also reruns what depends on them), without interruption.
    unfinished = [rule for rule in RULES if rule not in done_before_kill]
    straight = None
    if r.returncode == 0:
        s = subprocess.run([str(killed / ".venv/bin/snakemake"), "--profile", "profiles/local", "--cores", "2", TARGET,
                            "--forcerun", *unfinished, "--configfile", "config/smoke.yaml"],
                           cwd=killed, env=env, capture_output=True, text=True, timeout=TIMEOUT_S)
        assert s.returncode == 0, s.stdout[-2000:] + s.stderr[-3000:]
        assert set(re.findall(r"^(?:local)?rule (\w+):", s.stdout + s.stderr, re.M)) == set(unfinished)
        straight = _summary(killed)
    return {"killed": killed, "k": k, "lock_left": lock_left, "summary_after_kill": summary_after_kill,
            "done_before_kill": done_before_kill, "resume": r, "resumed": resumed, "straight": straight}


def test_sigkill_leaves_a_stale_lock_and_no_summary(runs):
    assert runs["lock_left"], "SIGKILL should leave Snakemake's lock (the case pipeline/core/resume.py handles)"
    assert not runs["summary_after_kill"], f"killed after job {runs['k']} of {N_JOBS}: the summary is the last job"


def test_the_same_command_resumes_and_gives_the_uninterrupted_summary(runs):
    r = runs["resume"]
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-3000:]
    assert "stale Snakemake lock" in r.stderr
    assert len(runs["done_before_kill"]) >= runs["k"]  # the reference reran only the others
    assert runs["resumed"] == runs["straight"]


def test_resumed_run_reruns_only_what_the_kill_left_unfinished(runs):
    # Jobs finished before the kill are not run again: their outputs keep the first run's times.
    out = runs["resume"].stdout + runs["resume"].stderr
    ran_again = set(re.findall(r"^(?:local)?rule (\w+):", out, re.M))
    assert len(ran_again) <= N_JOBS - runs["k"] and "apple_summary" in ran_again
