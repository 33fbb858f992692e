"""Rule tomato_prune_summary: results/tomato_prune/summary.json."""
import json
from pathlib import Path

from pipeline.core.logs import redirect_log
from pipeline.tomato_prune.summary import write_prune_summary
from pipeline.core.io import read_json

with redirect_log(snakemake.log[0]):
    i = snakemake.input
    reach, posture, opt, cas, sens = (read_json(p)
                                      for p in (i.reach, i.posture, i.optimise, i.casadi, i.sensitivity))
    runtime = reach["runtime_s"] + posture["runtime_s"] + posture["baseline"]["seconds_per_form_paper"] * \
        posture["baseline"]["n_forms"] + cas["agreement"]["runtime_nlp_s"]
    write_prune_summary(snakemake.output.summary, snakemake.params.section, snakemake.params.run_name,
                        snakemake.params.seed, runtime, posture, opt, cas, sens["rows"],
                        read_json(i.motions) if "motions" in i.keys() else None)
