"""Rule apple_summary: results/apple_pick/summary.json from the steps' results."""
import json
from pathlib import Path

import pandas as pd

from pipeline.apple_pick.summary import write_apple_summary
from pipeline.core.logs import redirect_log
from pipeline.core.io import read_json

with redirect_log(snakemake.log[0]):
    load = read_json
    i = snakemake.input
    table = pd.read_csv(i.violations, dtype={"joint": "Int64"})
    violations = table.astype(object).where(table.notna(), None).to_dict("records")
    write_apple_summary(snakemake.output.summary, snakemake.params.section, snakemake.params.run_name,
                        snakemake.params.seed, load(i.workspace), load(i.ik), load(i.manifest), load(i.checks),
                        violations)
