"""Rule tomato_harvest_optimise: NSGA-II over d1, d3, d5, d7 (Peng et al. 2024, Section 2.3.2)."""
import pandas as pd

from pipeline.core.io import write_json
from pipeline.core.logs import redirect_log
from pipeline.tomato_harvest.figures import plot_pareto
from pipeline.tomato_harvest.study import optimise_study

with redirect_log(snakemake.log[0]):
    out = snakemake.output
    res, result = optimise_study(snakemake.params.section, snakemake.params.seed,
                                 pd.read_parquet(snakemake.input.poses), threads=snakemake.threads)
    write_json(result, out.result)
    res.front.to_csv(out.front, index=False, float_format="%.6g")
    res.evaluated.to_csv(out.evaluated, index=False, float_format="%.6g")
    res.history.to_csv(out.history, index=False, float_format="%.6g")
    plot_pareto(res.evaluated, res.front, res.history, result, out.pareto_fig)
