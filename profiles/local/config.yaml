# Snakemake 9 profile: this machine (what bin/run uses).
#   snakemake --profile profiles/local                                # full config
#   snakemake --profile profiles/local --configfile config/smoke.yaml # smoke config
# Command-line flags override these (bin/run passes --cores $CORES when CORES is set).
cores: 2
printshellcmds: true
keep-going: false
# Snakemake's own default, written out: any change to code, input, mtime, params or
# software environment reruns the affected jobs.
rerun-triggers: [code, input, mtime, params, software-env]
