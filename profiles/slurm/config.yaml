# Snakemake 9 profile: a Slurm cluster via snakemake-executor-plugin-slurm 2.8
# (pip install -e ".[cluster]"). Run from the workflow root on a login node:
#   PROFILE=slurm bash bin/run [smoke]                                 # also caps threads, both reports
#   snakemake --profile profiles/slurm --max-threads "$(profiles/slurm/max-threads.sh)" [--configfile config/smoke.yaml]
# Tested on a real single-node Slurm 22.05 without slurmdbd (tests/slurm/run_smoke.sh).
#
# Site settings (default-resources below):
# - slurm_partition: Slurm's default partition when unset.
# - slurm_account: a site that requires an account MUST set it (several: "a,b"). The
#   plugin checks a given account with sacctmgr/sshare. Unset, plugin 2.8.0 tries to guess
#   one with `sacct` and, when that fails (no accounting database), submits without one,
#   which such a site rejects at sbatch. `slurm-no-account: true` skips the guess.
executor: slurm
jobs: 50                  # jobs queued or running at once
local-cores: 1            # for the localrules (summaries, FMU build, PDF report) on the login node
latency-wait: 60          # s to wait for outputs to appear on the shared file system
printshellcmds: true
keep-going: false
# Resume after an interruption (Ctrl-C, SIGKILL, a failed job): outputs left incomplete are
# rerun, finished ones kept. bin/run also removes a stale lock (pipeline/core/resume.py).
rerun-incomplete: true
rerun-triggers: [code, input, mtime, params, software-env]

# Job status from squeue, which works with or without an accounting database (slurmdbd).
# squeue lists a finished job for MinJobAge seconds (Slurm default 300 s); the plugin needs
# MinJobAge >= 3 x slurm-init-seconds-before-status-checks. On a cluster with slurmdbd,
# `slurm-status-command: sacct` gives failure reasons too (the plugin's default there).
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 20
# One Slurm log per job, results/logs/slurm/<rule>/<wildcards>/<jobid>.log; the plugin
# deletes the logs of successful jobs unless told to keep them (it keeps failed ones).
slurm-logdir: results/logs/slurm
slurm-keep-successful-logs: true
slurm-delete-logfiles-older-than: 0   # no age-based clean-up of that folder either

# Threads and per-rule resources: profiles/default/config.yaml (loaded too). Site-wide
# Slurm settings go here:
default-resources:
  # slurm_account: "my_account"
  # slurm_partition: "my_partition"
  mem_mb: 1000            # as in profiles/default: a key given here replaces, not merges
  runtime: 10
