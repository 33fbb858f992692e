# Shared helpers for the rule files.
import json
from pathlib import Path

from casadi_models.arm import arm_path


def arm_file(wildcards):
    """The arm YAML behind the {arm} wildcard."""
    return str(arm_path(wildcards.arm))


def arm_file_relpath(name):
    return str(Path(arm_path(name)).relative_to(Path(workflow.basedir)))
