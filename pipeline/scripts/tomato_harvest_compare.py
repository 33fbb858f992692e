"""Rule tomato_harvest_compare: initial, paper and our design on the task poses (continuous and discrete)."""
import json
from pathlib import Path

import pandas as pd

from pipeline.core.io import read_json, write_json
from pipeline.core.logs import redirect_log
from pipeline.tomato_harvest.study import compare_study

with redirect_log(snakemake.log[0]):
    i = snakemake.input
    result = compare_study(snakemake.params.section, snakemake.params.seed, pd.read_parquet(i.poses),
                           read_json(i.optimum), threads=snakemake.threads)
    write_json(result, snakemake.output.result)
