# Snakemake 9 profile: this machine (what bin/run uses).
#   snakemake --profile profiles/local                                # full config
#   snakemake --profile profiles/local --configfile config/smoke.yaml # smoke config
# Command-line flags override these (bin/run passes --cores $CORES when CORES is set).
cores: 2
printshellcmds: true
keep-going: false
# Resume after an interruption (Ctrl-C, SIGKILL, a failed job): outputs left incomplete are
# rerun, finished ones kept. bin/run also removes a stale lock (pipeline/core/resume.py).
rerun-incomplete: true
# Snakemake's own default, written out: any change to code, input, mtime, params or
# software environment reruns the affected jobs.
rerun-triggers: [code, input, mtime, params, software-env]
