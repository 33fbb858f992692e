"""Threads of the multi-threaded rules on a local run (bin/run, profile local).

Snakemake starts a job only when all the cores it asks for are free at once, and a job of one
core takes every core that frees: on a machine of few cores, a job of two threads then waits
until little else is left to run, then runs alone, and a one-core job beside which only such
jobs are ready leaves the other cores idle. Measured on the full run (2 cores, 2026-12-22): one
job running for 357 of its 636 s, the two-thread rules one after another at the end; with the
caps, two jobs running for 494 of 526 s (docs/usage.md, Run times). So a local run gives each
multi-threaded rule at most ``cores // 2`` threads (at least 1; 1 on two cores): the IK engine
is as fast per core on one thread (its threads split independent targets) and the other core
runs another job. Not so ``ik_engine``, which times the engine on every core: it keeps its
threads and goes first (its priority, pipeline/rules/common.smk). No result depends on the
threads (the engine's restarts are keyed by target, not by thread).

    python -m pipeline.workflow.threads local --cores 2   # prints rule=threads, one per line
"""
from __future__ import annotations

import argparse
import os
from pathlib import Path

import yaml

PROFILE = Path(__file__).resolve().parents[2] / "profiles" / "default" / "config.yaml"
ALL_CORES = ("ik_engine",)  # rules that time something on every core they are given


def local_threads(cores: int, profile: Path = PROFILE) -> dict[str, int]:
    """rule -> threads for a local run on ``cores`` cores: the profile's multi-threaded rules
    (``set-threads``) capped at ``cores // 2`` (>= 1), except :data:`ALL_CORES`."""
    if cores < 1:
        raise ValueError(f"cores = {cores}; expected at least 1")
    with open(profile) as f:
        set_threads = (yaml.safe_load(f) or {}).get("set-threads") or {}
    cap = max(1, cores // 2)
    return {rule: min(int(n), cap) for rule, n in set_threads.items()
            if rule not in ALL_CORES and int(n) > cap}


def parse_cores(value: str) -> int:
    """``--cores`` as Snakemake takes it: a positive integer, or ``all`` (the cores this process
    may run on)."""
    if value.strip() == "all":
        return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    if not value.strip().isdigit() or int(value) < 1:
        raise argparse.ArgumentTypeError(f"CORES = {value!r}: expected a positive integer or 'all'")
    return int(value)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    loc = sub.add_parser("local", help="rule=threads overrides of a local run")
    loc.add_argument("--cores", type=parse_cores, required=True, help="a positive integer or 'all'")
    a = ap.parse_args(argv)
    for rule, n in local_threads(a.cores).items():
        print(f"{rule}={n}")


if __name__ == "__main__":
    main()
