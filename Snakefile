# Agricultural robot arm design workflow. Set-up only: config, validation, includes.
#   snakemake --cores 2                                  # full, paper scale
#   snakemake --cores 2 --configfile config/smoke.yaml   # small, for CI
from snakemake.utils import min_version, validate

from pipeline.config import check_config

min_version("9.0")


configfile: "config/config.yaml"


# Friendly errors (file, field, allowed range) before any job runs; then Snakemake's
# own validation, which also fills the schema defaults.
check_config(config, ["config/config.yaml"] + [str(f) for f in workflow.overwrite_configfiles])
validate(config, "config/schema/config.schema.yaml")


report: "pipeline/report/workflow.rst"


# Each rule file appends the final outputs of its step to TARGETS.
TARGETS = []


include: "pipeline/rules/common.smk"
include: "pipeline/rules/arms.smk"


rule all:
    default_target: True
    input:
        TARGETS,
