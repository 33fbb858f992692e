"""Rule ik_engine: time the batched IK engine on every core the job holds, then on one."""
import json

from pipeline.core.logs import redirect_log
from pipeline.ik.baselines import run_engine

with redirect_log(snakemake.log[0]) as log:
    p = snakemake.params
    result = run_engine(p.ik["arms"], p.ik, p.seed, log=log.info)
    with open(snakemake.output.json, "w") as f:
        json.dump(result, f, indent=1)
