#!/usr/bin/env bash
# Fake batch scheduler, cancel side: kill the process group of each job id given.
set -uo pipefail
dir=${FAKE_CLUSTER_DIR:-.snakemake/fake_cluster}
for id in "$@"; do
  [ -f "$dir/$id.pid" ] && kill -- -"$(cat "$dir/$id.pid")" 2>/dev/null
done
exit 0
