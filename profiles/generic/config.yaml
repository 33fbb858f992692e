# Snakemake 9 profile: any batch system via snakemake-executor-plugin-cluster-generic 1.0
# (pip install -e ".[cluster]"). Written for PBS Pro / OpenPBS; for another scheduler
# change the three commands (each gets the job script path appended; status gets a job
# id and must print running, success or failed). Run from the workflow root:
#   snakemake --profile profiles/generic [--configfile config/smoke.yaml]
#   PROFILE=generic bash bin/run
# Threads and per-rule resources: profiles/default/config.yaml (loaded too); they are
# substituted into the submit command as {threads} and {resources.*} (runtime in minutes).
executor: cluster-generic
cluster-generic-submit-cmd: >-
  mkdir -p results/logs/cluster/{rule} &&
  qsub -N smk.{rule} -j oe -o results/logs/cluster/{rule}/
  -l select=1:ncpus={threads}:mem={resources.mem_mb}mb
  -l walltime=00:{resources.runtime}:00
cluster-generic-status-cmd: profiles/generic/status-pbs.sh
cluster-generic-cancel-cmd: qdel
jobs: 50                  # jobs queued or running at once
local-cores: 1            # for the localrules (summaries, FMU build, PDF report) on the login node
latency-wait: 60          # s to wait for outputs to appear on the shared file system
printshellcmds: true
keep-going: false
# Resume after an interruption (Ctrl-C, SIGKILL, a failed job): outputs left incomplete are
# rerun, finished ones kept. bin/run also removes a stale lock (pipeline/core/resume.py).
rerun-incomplete: true
rerun-triggers: [code, input, mtime, params, software-env]
