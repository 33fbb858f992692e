"""Rule fmu_summary: pass/fail table and results/fmu_check/summary.json."""
from pipeline.fmu.summarise import summarise
from pipeline.logs import redirect_log

with redirect_log(snakemake.log[0]):
    i, p = snakemake.input, snakemake.params
    summarise(list(i.checks), list(i.verify), i.reference, list(p.skipped), snakemake.output.summary,
              snakemake.output.table, config_name=p.config_name, seed=p.seed)
