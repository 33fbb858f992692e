# Agricultural robot arm design workflow. Set-up only: config, validation, includes.
#   snakemake --cores 2                                  # full, paper scale
#   snakemake --cores 2 --configfile config/smoke.yaml   # small, for CI
import sys
from pathlib import Path

from snakemake.utils import min_version, validate

from pipeline.core.config import ConfigError, check_config_files, section_schemas
from pipeline.core.provenance import source_digest
from pipeline.workflow.precheck import check_config
from pipeline.workflow.selection import selection_hint

min_version("9.0")

# Every config file read strictly first: Snakemake's own reader keeps the last of two
# equal keys; ours refuses them, and names file and line of any YAML error.
CONFIG_FILES = ["config/config.yaml"] + [str(f) for f in workflow.overwrite_configfiles]
CONFIG_SOURCES = " + ".join(CONFIG_FILES)  # for error messages of the rule files
try:
    check_config_files(CONFIG_FILES)
except ConfigError as _e:  # one line (file, field, allowed values), no Python frames
    sys.exit(f"config error: {_e}")


configfile: "config/config.yaml"


# Friendly errors (file, field, allowed range) before any job runs; then Snakemake's
# own validation, which also fills the schema defaults.
try:
    check_config(config, CONFIG_FILES)
except ConfigError as _e:
    sys.exit(f"config error: {_e}")
validate(config, "config/schema/config.schema.yaml")
for _section, _schema in section_schemas().items():
    validate(config.setdefault(_section, {}), str(_schema))
# What runs is the config's `studies` list (default: everything; pipeline/workflow/selection.py). A
# config naming its own cases but no `studies` runs everything: say so, and how to run less.
if (_hint := selection_hint(CONFIG_FILES)) is not None:
    print(f"[config] note: {_hint}", file=sys.stderr)


report: "pipeline/reporting/workflow.rst"


# Each rule file appends the final outputs of its step to TARGETS (for the studies the config
# selects: STUDIES of common.smk). Rule files refer to
# each other's outputs by path only, so their order does not matter; a rule that needs
# every target (the reports) takes TARGETS through a function, evaluated after all includes.
TARGETS = []
# Config checks that need every rule (an input that no rule produces): rule files append
# functions here; they run once every rule file is included, still before any job.
CHECKS_AFTER_INCLUDES = []


include: "pipeline/rules/common.smk"


for _rules in sorted(Path(workflow.basedir, "pipeline/rules").glob("*.smk")):
    if _rules.name not in ("common.smk", "tables.smk"):

        include: str(_rules.relative_to(workflow.basedir))


# Last: HTML pages of the registered tables (needs every rule file's figure() calls).
include: "pipeline/rules/tables.smk"


try:
    for _check in CHECKS_AFTER_INCLUDES:
        _check()
except ConfigError as _e:
    sys.exit(f"config error: {_e}")


# Code provenance: a script rule reruns when any project module its script imports
# changes, not only the script itself (pipeline/core/provenance.py).
for _rule in list(workflow.rules):
    if _rule.script and not str(_rule.script).startswith(("http:", "https:")):
        _script = Path(_rule.basedir.get_path_or_uri(secret_free=True), _rule.script)
        if _script.is_file():
            _rule.set_params(source_digest=source_digest(_script))


rule all:
    default_target: True
    input:
        TARGETS,
