#!/usr/bin/env bash
# Job status for the cluster-generic executor on PBS Pro / OpenPBS: print running,
# success or failed for one job id (qstat -x also lists finished jobs).
set -euo pipefail
info=$(qstat -xf "$1" 2>/dev/null) || { echo failed; exit 0; }
state=$(awk -F' = ' '/job_state/ {print $2}' <<<"$info")
code=$(awk -F' = ' '/Exit_status/ {print $2}' <<<"$info")
case "$state" in
  F) [ "${code:-1}" = 0 ] && echo success || echo failed ;;
  *) echo running ;;
esac
