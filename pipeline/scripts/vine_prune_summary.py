"""Rule vine_summary: results/vine_prune/summary.json from the steps' results."""
import json
from pathlib import Path

from pipeline.core.logs import redirect_log
from pipeline.vine_prune.summary import write_vine_summary
from pipeline.core.io import read_json

with redirect_log(snakemake.log[0]):
    load = read_json
    i, p = snakemake.input, snakemake.params
    write_vine_summary(snakemake.output.summary, p.section, p.run_name, p.seed, load(i.indices),
                       load(i.optimisation), load(i.evaluation), load(i.planning),
                       load(i.readings_evaluation))
