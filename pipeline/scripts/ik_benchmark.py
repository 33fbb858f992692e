"""Rule ik_benchmark: run the IK benchmark's baselines beside the engine's rates (rule ik_engine)
and write its tables, figure and summary."""
import json
import time

from pipeline.ik.baselines import plot_table3, run_benchmark, write_benchmark
from pipeline.core.logs import redirect_log

with redirect_log(snakemake.log[0]) as log:
    t0 = time.perf_counter()
    p, out = snakemake.params, snakemake.output
    with open(snakemake.input.engine) as f:
        engine = json.load(f)
    result = run_benchmark(p.ik["arms"], p.ik, p.seed, log=log.info, engine=engine)
    plot_table3(result["table3"], out.figure, result.get("table3_path"))
    write_benchmark(result, out.csv, out.json, out.table3, out.summary, config_name=p.config_name,
                    seed=p.seed, runtime_s=time.perf_counter() - t0, table3_path_csv=out.table3_path)
