"""Interrupted runs resume (profiles' rerun-incomplete, pipeline.core.resume's stale-lock check)
and a failing job leaves the other results of the run in place, on a tiny workflow in a
temporary folder driven by the real profiles/local."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from pipeline.core.resume import live_snakemake, lock_files, main as resume_main

ROOT = Path(__file__).resolve().parents[1]

# a -> b (slow, writes a partial output first) -> c; a -> d (may fail). runs.log records
# every job that ran, so a test can tell what a rerun redid.
SNAKEFILE = r'''
rule all:
    input: "c.txt", "d.txt"
rule a:
    output: "a.txt"
    shell: "echo a >> runs.log; echo a > {output}"
rule b:
    input: "a.txt"
    output: "b.txt"
    shell: "echo b >> runs.log; echo partial > {output}; touch started_b; sleep ${{SLEEP_B:-0}}; echo b > {output}"
rule c:
    input: "b.txt"
    output: "c.txt"
    shell: "echo c >> runs.log; cat {input} > {output}"
rule d:
    input: "a.txt"
    output: "d.txt"
    shell: "echo d >> runs.log; [ -z \"${{FAIL_D:-}}\" ]; echo d > {output}"
'''


@pytest.fixture
def wf(tmp_path: Path) -> Path:
    (tmp_path / "Snakefile").write_text(SNAKEFILE)
    return tmp_path


def _cmd() -> list[str]:
    return [sys.executable, "-m", "snakemake", "--profile", str(ROOT / "profiles/local"), "--cores", "2"]


def _run(wf: Path, **env) -> subprocess.CompletedProcess:
    return subprocess.run(_cmd(), cwd=wf, env=dict(os.environ, **env), capture_output=True, text=True, timeout=120)


def _start_and_interrupt(wf: Path, sig: int) -> int:
    """Start the workflow, wait until the slow job b runs, send ``sig`` to the whole run."""
    # A process started with SIGINT ignored (as a pytest-xdist worker may be) passes the
    # ignore on to its children, and Snakemake would never see the Ctrl-C: restore it.
    p = subprocess.Popen(_cmd(), cwd=wf, env=dict(os.environ, SLEEP_B="30"), stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL, start_new_session=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.time() + 60
    while not (wf / "started_b").exists():
        assert time.time() < deadline and p.poll() is None, "job b never started"
        time.sleep(0.1)
    os.killpg(p.pid, sig)  # Ctrl-C in a terminal signals the whole foreground group
    return p.wait(timeout=60)


def _jobs(wf: Path) -> list[str]:
    return (wf / "runs.log").read_text().split()


def test_after_ctrl_c_a_plain_rerun_resumes_only_the_unfinished_jobs(wf):
    assert _start_and_interrupt(wf, signal.SIGINT) != 0
    done_before = _jobs(wf)
    assert "b" in done_before and "c" not in done_before
    r = _run(wf)
    assert r.returncode == 0, r.stderr[-2000:]
    redone = _jobs(wf)[len(done_before):]
    assert "a" not in redone and "b" in redone and "c" in redone  # a was finished, b was not
    assert (wf / "c.txt").read_text() == "b\n"  # not the partial output of the interrupted b


def test_after_sigkill_the_stale_lock_is_found_and_the_run_resumes(wf, capsys):
    assert _start_and_interrupt(wf, signal.SIGKILL) == -signal.SIGKILL
    assert lock_files(wf) and not live_snakemake(wf)
    assert resume_main([str(wf)]) == 3
    assert "stale Snakemake lock" in capsys.readouterr().err
    r = _run(wf)
    assert r.returncode != 0 and "LockException" in r.stderr  # what bin/run's --unlock is for
    unlock = subprocess.run(_cmd() + ["--unlock"], cwd=wf, capture_output=True, text=True, timeout=60)
    assert unlock.returncode == 0 and not lock_files(wf) and resume_main([str(wf)]) == 0
    n = len(_jobs(wf))
    r = _run(wf)
    assert r.returncode == 0, r.stderr[-2000:]
    assert "a" not in _jobs(wf)[n:] and (wf / "c.txt").read_text() == "b\n"


def test_a_live_run_is_not_taken_for_a_stale_lock(wf, capsys):
    p = subprocess.Popen(_cmd(), cwd=wf, env=dict(os.environ, SLEEP_B="30"), stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        deadline = time.time() + 60
        while not (wf / "started_b").exists():
            assert time.time() < deadline and p.poll() is None
            time.sleep(0.1)
        assert resume_main([str(wf)]) == 2
        err = capsys.readouterr().err
        assert "still running" in err and f"pid {p.pid}" in err
    finally:
        os.killpg(p.pid, signal.SIGTERM)
        p.wait(timeout=60)


def test_a_failing_job_leaves_the_other_results_of_the_run(wf):
    r = _run(wf)
    assert r.returncode == 0, r.stderr[-2000:]
    good = {f: (wf / f).read_text() for f in ("a.txt", "b.txt", "c.txt")}
    r = subprocess.run(_cmd() + ["--forcerun", "d"], cwd=wf, env=dict(os.environ, FAIL_D="1"),
                       capture_output=True, text=True, timeout=120)
    assert r.returncode != 0
    # Snakemake removes the failed job's own (partial) outputs; every other result stays.
    assert not (wf / "d.txt").exists()
    assert {f: (wf / f).read_text() for f in good} == good
    r = _run(wf)  # fixed: the rerun redoes d only
    assert r.returncode == 0 and (wf / "d.txt").read_text() == "d\n"
    assert _jobs(wf)[-1] == "d" and _jobs(wf).count("a") == 1
