#!/usr/bin/env bash
# The whole smoke workflow through the fake scheduler (cluster-generic executor, the
# generic profile's resources), in a copy of the workflow, compared with a local run:
# every summary.json must match apart from measured timings (compare.py). About 2.5 min on 2 cores, so it is
# not part of the pytest suite (tests/test_cluster.py runs a sub-DAG the same way).
#   tests/fake_cluster/run_smoke.sh [WORKDIR]   (default: a new temporary directory)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
work=${1:-$(mktemp -d)}
py=$root/.venv/bin/python
fake=$root/tests/fake_cluster
export AGRI_ARM_BUILD_CACHE=$work/build FAKE_CLUSTER_DIR=$work/fake
copy() { mkdir -p "$1"; (cd "$root" && git ls-files -co --exclude-standard | grep -v '^results/' | tar -cf - -T -) | tar -xf - -C "$1"; }
copy "$work/local"; copy "$work/cluster"
echo "[fake cluster] local run in $work/local"
(cd "$work/local" && "$py" -m snakemake --profile profiles/local --cores 2 --configfile config/smoke.yaml > run.log 2>&1)
echo "[fake cluster] cluster run in $work/cluster (jobs: $FAKE_CLUSTER_DIR/submitted.tsv)"
(cd "$work/cluster" && "$py" -m snakemake --profile profiles/generic --jobs 4 --local-cores 2 \
   --cluster-generic-submit-cmd "$fake/submit.sh {threads} {resources.mem_mb} {resources.runtime} {rule}" \
   --cluster-generic-status-cmd "$fake/status.sh" --cluster-generic-cancel-cmd "$fake/cancel.sh" \
   --seconds-between-status-checks 1 --latency-wait 5 --configfile config/smoke.yaml > run.log 2>&1)
echo "[fake cluster] $(wc -l < "$FAKE_CLUSTER_DIR/submitted.tsv") cluster jobs"
"$py" "$fake/compare.py" "$work/local" "$work/cluster"
