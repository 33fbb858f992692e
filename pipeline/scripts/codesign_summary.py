"""Rule codesign_summary: results/<run>/codesign/<case>/summary.json."""
import json
from pathlib import Path

from pipeline.codesign.settings import case as case_settings
from pipeline.codesign.summary import write_case_summary
from pipeline.core.logs import redirect_log
from pipeline.core.io import read_json

with redirect_log(snakemake.log[0]):
    load = read_json
    i, p = snakemake.input, snakemake.params
    write_case_summary(snakemake.output.summary, case_settings(p.case, 0), p.run_name, p.seed, load(i.task),
                       load(i.optimum), load(i.motion), load(i.fmu))
