"""Rule tomato_prune_motions: quintic pruning motions of the PRRPR arm and their FMU manifest."""
import json
from pathlib import Path

import numpy as np

from pipeline.core.logs import redirect_log
from pipeline.tomato_prune.motions import motions_study
from pipeline.toolkit.motion import write_manifest
from pipeline.core.io import read_json

with redirect_log(snakemake.log[0]):
    i = snakemake.input
    with np.load(i.task) as z:
        task = dict(z)
    with np.load(i.arrays) as z:
        posture = dict(z)
    design = tuple(read_json(i.posture)["design_m"])
    manifest, tables = motions_study(snakemake.params.section, task, posture, design, snakemake.params.seed)
    write_manifest(snakemake.output.manifest, manifest, tables)
