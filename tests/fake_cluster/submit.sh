#!/usr/bin/env bash
# Fake batch scheduler, submit side: run a Snakemake job script in the background and
# print its job id, as sbatch --parsable or qsub would. Used by the cluster-generic
# executor in tests/test_cluster.py, so the cluster path is exercised without a cluster.
#   submit.sh <threads> <mem_mb> <runtime_min> <rule> <jobscript>
# State lives in $FAKE_CLUSTER_DIR (default .snakemake/fake_cluster): per job
# <id>.out (stdout+stderr), <id>.pid, <id>.exit (exit code, once done) and one line in
# submitted.tsv (id, rule, threads, mem_mb, runtime) so tests can check what was asked.
set -euo pipefail
[ $# -eq 5 ] || { echo "usage: submit.sh THREADS MEM_MB RUNTIME_MIN RULE JOBSCRIPT" >&2; exit 2; }
threads=$1 mem_mb=$2 runtime=$3 rule=$4 jobscript=$5
[ -f "$jobscript" ] || { echo "submit.sh: no job script $jobscript" >&2; exit 2; }
dir=${FAKE_CLUSTER_DIR:-.snakemake/fake_cluster}
mkdir -p "$dir"
# A unique id without a shared counter (jobs are submitted concurrently).
id=$(mktemp -p "$dir" job.XXXXXXXX); id=$(basename "$id")
printf '%s\t%s\t%s\t%s\t%s\n' "$id" "$rule" "$threads" "$mem_mb" "$runtime" >> "$dir/submitted.tsv"
# Like a batch node: only the cores asked for (when the machine has them).
cpus=$(seq -s, 0 $(( $(nproc) - 1 )) | cut -d, -f1-"$threads")
(
  setsid bash -c 'taskset -c "$1" bash "$2"; echo $? > "$3.exit"' _ "$cpus" "$jobscript" "$dir/$id" \
    > "$dir/$id.out" 2>&1 < /dev/null &
  echo $! > "$dir/$id.pid"
)
echo "$id"
