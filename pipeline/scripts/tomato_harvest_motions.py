"""Rule tomato_harvest_motions: the chosen design picking seeded bunches, quintic motions and FMU manifest."""
import json
from pathlib import Path

import pandas as pd

from pipeline.core.logs import redirect_log
from pipeline.tomato_harvest.motions import motions_study
from pipeline.toolkit.motion import write_manifest
from pipeline.core.io import read_json

with redirect_log(snakemake.log[0]):
    i = snakemake.input
    optimum = read_json(i.optimum)
    manifest, tables = motions_study(snakemake.params.section, snakemake.params.seed, pd.read_parquet(i.poses), optimum)
    write_manifest(snakemake.output.manifest, manifest, tables)
