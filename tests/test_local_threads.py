"""Threads of the multi-threaded rules on a local run (pipeline/workflow/threads.py, bin/run)."""
import os
import shutil
import subprocess
from pathlib import Path

import pytest

from pipeline.workflow.threads import ALL_CORES, PROFILE, local_threads, parse_cores

ROOT = Path(__file__).resolve().parents[1]


def _profile(tmp_path, text):
    p = tmp_path / "config.yaml"
    p.write_text(text)
    return p


def test_two_cores_run_every_multi_threaded_rule_on_one_but_the_engine_timing(tmp_path):
    p = _profile(tmp_path, "set-threads:\n  ik_engine: 4\n  a: 2\n  b: 4\n  c: 1\n")
    assert local_threads(2, p) == {"a": 1, "b": 1}
    assert local_threads(1, p) == {"a": 1, "b": 1}
    assert local_threads(4, p) == {"b": 2}           # half the cores: two such jobs side by side
    assert local_threads(8, p) == {}


def test_the_shipped_profile_keeps_the_engine_timing_on_every_core():
    caps = local_threads(2)
    assert caps and all(n == 1 for n in caps.values())
    assert not set(caps) & set(ALL_CORES)
    assert "ik_engine" in PROFILE.read_text()


def _copy_workflow(dest: Path) -> Path:
    """The workflow's files (its .venv linked) without results or Snakemake state: bin/run refuses to
    start while another Snakemake runs in its folder, as the other tests' dry runs in the checkout may."""
    shutil.copytree(ROOT, dest, ignore=shutil.ignore_patterns(
        "results", ".venv", ".snakemake", ".git", "__pycache__", ".pytest_cache", "*.egg-info"))
    (dest / ".venv").symlink_to(ROOT / ".venv")
    (dest / "bin/setup").write_text("#!/usr/bin/env bash\nexit 0\n")  # the set-up is not under test (shared .venv)
    return dest


def test_bin_run_passes_the_caps_and_ends_their_list_before_the_targets(tmp_path):
    """A dry run of a target through bin/run: the target is not taken as a --set-threads value."""
    wf = _copy_workflow(tmp_path / "wf")
    out = subprocess.run(["bash", "bin/run", "smoke", "-n", "results/smoke/ik/summary.json"], capture_output=True,
                         text=True, timeout=300, cwd=wf)
    assert out.returncode == 0, out.stderr[-2000:]
    assert "--set-threads" in out.stdout and "codesign_optimise=1" in out.stdout
    assert "rule ik_benchmark" in out.stdout and "rule ik_engine" in out.stdout


def test_no_cores_is_refused():
    with pytest.raises(ValueError, match="cores = 0"):
        local_threads(0)


def test_cores_all_is_this_machines_and_a_bad_value_is_named_before_any_job(tmp_path):
    assert parse_cores("all") >= 1 and parse_cores("3") == 3
    out = subprocess.run(["bash", "bin/run", "smoke", "-n"], capture_output=True, text=True, timeout=300,
                         env={**os.environ, "CORES": "x"})
    assert out.returncode == 2 and "CORES = 'x': expected a positive integer or 'all'" in out.stderr
    assert "Traceback" not in out.stderr
