"""Rule fmu_summary: pass/fail and torque tables and results/fmu_check/summary.json."""
from pipeline.fmu.summarise import summarise
from pipeline.core.logs import redirect_log

with redirect_log(snakemake.log[0]):
    i, p, o = snakemake.input, snakemake.params, snakemake.output
    summarise(list(i.checks), list(i.verify), i.reference[0] if len(i.reference) else None, list(p.skipped),
              o.summary, o.table, config_name=p.config_name, seed=p.seed, torques=list(i.torques),
              dynamics_verifies=list(i.dynamics_verify), out_torques=o.torques,
              torque_skipped=dict(p.torque_skipped))
