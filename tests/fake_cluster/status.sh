#!/usr/bin/env bash
# Fake batch scheduler, status side: print running, success or failed for a job id
# from submit.sh (the answers the cluster-generic executor expects).
set -euo pipefail
dir=${FAKE_CLUSTER_DIR:-.snakemake/fake_cluster}
id=$1
if [ -f "$dir/$id.exit" ]; then
  [ "$(cat "$dir/$id.exit")" = 0 ] && echo success || echo failed
elif [ -f "$dir/$id.pid" ] && kill -0 "$(cat "$dir/$id.pid")" 2>/dev/null; then
  echo running
elif [ -f "$dir/$id.pid" ]; then
  # Gone without an exit code: killed (cancelled, out of memory); or just exiting.
  sleep 1; [ -f "$dir/$id.exit" ] && [ "$(cat "$dir/$id.exit")" = 0 ] && echo success || echo failed
else
  echo "status.sh: unknown job $id" >&2; exit 1
fi
