"""Rule vine_readings_evaluation: cut-point reachability of the 7R arm under each twist reading (issue 13)."""
from pathlib import Path

from pipeline.core.io import write_json
from pipeline.core.logs import redirect_log
from pipeline.vine_prune.study import readings_evaluation

with redirect_log(snakemake.log[0]):
    section, seed, out = snakemake.params.section, snakemake.params.seed, snakemake.output
    Path(out.arms).mkdir(parents=True, exist_ok=True)
    write_json(readings_evaluation(section, seed, out.arms), out.result)
