"""Rule baselines_tomato_harvest: tomato7 and commercial 7R arms on the tomato picking poses."""
import json
from pathlib import Path

import pandas as pd

from pipeline.core.io import read_json, write_json
from pipeline.baselines.figures import plot_tomato
from pipeline.baselines.study import tomato_study
from pipeline.core.logs import redirect_log

with redirect_log(snakemake.log[0]):
    i, p, out = snakemake.input, snakemake.params, snakemake.output
    result = tomato_study(p.section, p.study, p.seed, pd.read_parquet(i.poses), read_json(i.optimum),
                          Path(out.arms[0]).parent, threads=snakemake.threads)
    write_json(result, out.result)
    plot_tomato(result, out.figure)
