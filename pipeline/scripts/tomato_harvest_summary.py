"""Rule tomato_harvest_summary: results/tomato_harvest/summary.json from the steps' results."""
import json
from pathlib import Path

import pandas as pd

from pipeline.core.logs import redirect_log
from pipeline.tomato_harvest.summary import write_tomato_summary
from pipeline.core.io import read_json

with redirect_log(snakemake.log[0]):
    load = read_json
    i, p = snakemake.input, snakemake.params
    write_tomato_summary(snakemake.output.summary, p.section, p.run_name, p.seed, load(i.task), load(i.optimum),
                         load(i.compare), load(i.validation), pd.read_csv(i.front),
                         load(i.motions) if "motions" in i.keys() else None)
