#!/usr/bin/env bash
# The smoke workflow on a real Slurm: installs slurm-wlm and munge with apt if missing,
# starts a single-node cluster on this machine (tests/slurm/cluster.sh: munge, slurmctld,
# slurmd, a generated slurm.conf with this host's CPUs and memory, no slurmdbd), runs
# the smoke config through profiles/slurm in a copy of the workflow, the same snakemake
# call as `PROFILE=slurm bash bin/run smoke` (threads capped by profiles/slurm/max-threads.sh),
# and compares every summary.json with a local smoke run apart from timings
# (tests/fake_cluster/compare.py). Stops the daemons at the end, also on failure.
#   tests/slurm/run_smoke.sh [REFERENCE [WORKDIR]]
# REFERENCE: a workflow folder holding results/smoke of a finished local smoke run (.ci/run
# passes the repository after its own `bin/run smoke`); without it a local smoke run is
# made first in a second copy. WORKDIR: default a new temporary folder. Needs root or sudo
# (daemons); about as long as a local smoke run.
# SLURM_TARGETS (optional, space-separated Snakemake targets, e.g. "results/smoke/ik/benchmark.csv
# results/smoke/vine_prune/summary.json"): run only these on Slurm and compare the summaries
# they produce (.ci/run does this to keep CI short); unset: the whole smoke workflow.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
ref=${1:-}
if [ -n "${2:-}" ]; then mkdir -p "$2"; work=$(cd "$2" && pwd); else work=$(mktemp -d); fi
chmod 755 "$work"  # munged and slurmd (other users) must reach the state folder inside it
py=$root/.venv/bin/python
state=$work/slurm-state
copy() { mkdir -p "$1"; (cd "$root" && git ls-files -co --exclude-standard | grep -v '^results/' | tar -cf - -T -) | tar -xf - -C "$1"; }

trap 'bash "$root/tests/slurm/cluster.sh" stop "$state"' EXIT
bash "$root/tests/slurm/cluster.sh" start "$state"
export SLURM_CONF=/etc/slurm/slurm.conf

if [ -z "$ref" ]; then
  ref=$work/local; copy "$ref"
  echo "[slurm smoke] local reference run in $ref"
  (cd "$ref" && "$py" -m snakemake --profile profiles/local --cores "$(nproc)" --configfile config/smoke.yaml > run.log 2>&1)
fi
ls "$ref"/results/smoke/*/summary.json > /dev/null || { echo "[slurm smoke] no results/smoke in $ref" >&2; exit 1; }

# Compiled kinematics are a content-keyed cache: reuse the reference's, build nothing twice
# (unless $AGRI_ARM_BUILD_CACHE says where else).
if [ -z "${AGRI_ARM_BUILD_CACHE:-}" ] && [ -d "$ref/results/_build" ]; then export AGRI_ARM_BUILD_CACHE=$ref/results/_build; fi
copy "$work/slurm"
max=$(bash "$work/slurm/profiles/slurm/max-threads.sh")
echo "[slurm smoke] Slurm run in $work/slurm (threads capped at $max; Slurm logs in results/logs/slurm/)"
start=$(date +%s)
# Status checks every few seconds instead of the profile's 20 s / 10 s: the smoke jobs are short.
if ! (cd "$work/slurm" && "$py" -m snakemake --profile profiles/slurm --max-threads "$max" \
      --configfile config/smoke.yaml --slurm-init-seconds-before-status-checks 5 \
      --seconds-between-status-checks 5 --latency-wait 10 ${SLURM_TARGETS:-} > run.log 2>&1); then
  echo "[slurm smoke] the Slurm run failed; last lines of $work/slurm/run.log:" >&2
  tail -40 "$work/slurm/run.log" >&2
  exit 1
fi
jobs=$(grep -c "Job .* has been submitted with SLURM jobid" "$work/slurm/run.log" || true)
echo "[slurm smoke] $jobs Slurm jobs in $(( $(date +%s) - start )) s; $(find "$work/slurm/results/logs/slurm" -name '*.log' | wc -l) Slurm job logs kept"
# Design-sweep cases (names <sweep>__...) as Slurm jobs: their log paths hold the wildcards.
sweep_jobs=$(grep "has been submitted with SLURM jobid" "$work/slurm/run.log" | grep -c "__" || true)
echo "[slurm smoke] design-sweep case jobs submitted to Slurm: $sweep_jobs"
# profiles/default asks 4 threads for ik_engine (the IK engine's timing); on smaller nodes it must get $max.
bench_log=$work/slurm/results/smoke/logs/ik/engine.log
if [ -f "$bench_log" ]; then
  first=$(head -1 "$bench_log")
  echo "[slurm smoke] ik_engine: $first"
  want=$(( max < 4 ? max : 4 ))
  case "$first" in *"OMP_NUM_THREADS=$want,"*) ;; *)
    echo "[slurm smoke] ik_engine did not run on $want threads" >&2; exit 1 ;; esac
elif [ -z "${SLURM_TARGETS:-}" ] || [[ " $SLURM_TARGETS " == *" results/smoke/ik/"* ]]; then
  echo "[slurm smoke] ik_engine ran but wrote no log ($bench_log)" >&2; exit 1
else
  echo "[slurm smoke] ik_engine not among SLURM_TARGETS: its thread cap not checked"
fi
"$py" "$root/tests/fake_cluster/compare.py" ${SLURM_TARGETS:+--subset} "$ref" "$work/slurm" smoke
