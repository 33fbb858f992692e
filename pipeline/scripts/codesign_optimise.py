"""Rule codesign_optimise: reach of the initial design, NSGA-II front, the chosen design."""
import pandas as pd

from pipeline.core.io import write_json
from pipeline.codesign.figures import plot_convergence, plot_front
from pipeline.codesign.settings import case as case_settings
from pipeline.codesign.study import optimise_study, read_targets
from pipeline.core.logs import redirect_log

with redirect_log(snakemake.log[0]):
    out = snakemake.output
    case = case_settings(snakemake.params.case, 0)
    st = read_targets(pd.read_parquet(snakemake.input.targets), case)
    res, result = optimise_study(case, snakemake.params.seed, st, threads=snakemake.threads,
                                  limits=snakemake.params.limits)
    write_json(result, out.result)
    res.front.to_csv(out.front, index=False, float_format="%.6g")
    res.evaluated.to_csv(out.evaluated, index=False, float_format="%.6g")
    res.history.to_csv(out.history, index=False, float_format="%.6g")
    plot_front(res.evaluated, res.front, result, out.front_fig)
    plot_convergence(res.history, result, out.convergence_fig)
