"""Rule baselines_summary: summary.json and the comparison table of all tasks."""
import json
from pathlib import Path

from pipeline.baselines.study import comparison_table
from pipeline.baselines.summary import write_baselines_summary
from pipeline.core.logs import redirect_log
from pipeline.core.io import read_json

with redirect_log(snakemake.log[0]):
    i, p, out = snakemake.input, snakemake.params, snakemake.output
    results = [read_json(f) for f in (i.tomato_harvest, i.apple_pick, i.vine_prune)]
    comparison_table(results).to_csv(out.table, index=False, float_format="%.6g")
    write_baselines_summary(out.summary, p.section, p.run_name, p.seed, results,
                            runtime_s=sum(r["runtime_s"] for r in results))
