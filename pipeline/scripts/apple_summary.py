"""Rule apple_summary: results/apple_pick/summary.json from the steps' results."""
import json
from pathlib import Path

import pandas as pd

from pipeline.apple.summary import write_apple_summary
from pipeline.logs import redirect_log

with redirect_log(snakemake.log[0]):
    load = lambda p: json.loads(Path(p).read_text())  # noqa: E731
    i = snakemake.input
    table = pd.read_csv(i.violations, dtype={"joint": "Int64"})
    violations = table.astype(object).where(table.notna(), None).to_dict("records")
    write_apple_summary(snakemake.output.summary, snakemake.params.section, snakemake.params.run_name,
                        snakemake.params.seed, load(i.workspace), load(i.ik), load(i.manifest), load(i.checks),
                        violations)
