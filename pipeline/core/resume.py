"""Resuming an interrupted run: tell a stale Snakemake lock from a live run.

Snakemake locks the working directory (``.snakemake/locks/``) while it runs and removes
the lock when it exits, even after Ctrl-C. A run killed hard (SIGKILL, a lost terminal
or node) leaves the lock behind, and the next run refuses with "Directory cannot be
locked" until ``snakemake --unlock``. The lock records no process id, so this module
looks for the processes themselves: a Snakemake process, or a job of one (its scripts
run from ``.snakemake/scripts/``), whose working directory is the workflow's.

    python -m pipeline.core.resume WORKDIR
      exit 0: no lock, nothing to do
      exit 3: a stale lock (no Snakemake process left here): bin/run unlocks and resumes
      exit 2: Snakemake, or jobs of a killed run, still running here: wait or stop them

Unfinished jobs are rerun by the profiles' ``rerun-incomplete: true``; finished jobs
are kept.
"""
from __future__ import annotations

import os
import sys
from pathlib import Path

__all__ = ["lock_files", "live_snakemake", "main"]


def lock_files(workdir: str | Path) -> list[Path]:
    """The Snakemake lock files of ``workdir`` (empty when it is not locked)."""
    locks = Path(workdir, ".snakemake", "locks")
    return sorted(locks.glob("*.lock")) if locks.is_dir() else []


def _ancestors() -> set[int]:
    # This process and its parents (bin/run, the shell) are not "another run".
    pids, pid = set(), os.getpid()
    while pid > 1 and pid not in pids:
        pids.add(pid)
        try:
            stat = Path(f"/proc/{pid}/stat").read_text()
            pid = int(stat.rsplit(")", 1)[1].split()[1])
        except (OSError, ValueError, IndexError):
            break
    return pids


def live_snakemake(workdir: str | Path) -> list[tuple[int, str]]:
    """(pid, command line) of Snakemake processes and their jobs running in ``workdir``."""
    workdir = os.path.realpath(workdir)
    mine = _ancestors()
    found = []
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit() or int(proc.name) in mine:
            continue
        try:
            if os.path.realpath(proc / "cwd") != workdir:
                continue
            cmd = (proc / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace").strip()
        except OSError:  # gone, or not ours to read
            continue
        if "snakemake" in cmd:
            found.append((int(proc.name), cmd))
    return sorted(found)


def main(argv: list[str]) -> int:
    workdir = Path(argv[0] if argv else ".")
    live = live_snakemake(workdir)
    if live:
        listing = "\n".join(f"  pid {pid}: {cmd[:160]}" for pid, cmd in live)
        print(f"[run] Snakemake is still running in {workdir.resolve()} (a run, or jobs of a run that was "
              f"killed):\n{listing}\n[run] wait for it to finish, or stop it (kill PID), then run again.",
              file=sys.stderr)
        return 2
    if lock_files(workdir):
        print(f"[run] found a stale Snakemake lock in {workdir.resolve()}/.snakemake/locks (an earlier run was "
              f"killed; no Snakemake process is left here): unlocking and resuming, unfinished jobs rerun.",
              file=sys.stderr)
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
