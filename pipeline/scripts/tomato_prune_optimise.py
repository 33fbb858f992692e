"""Rule tomato_prune_optimise: the design of d1max, d4max (Section 4) and the Fig. 6/7 sweeps."""
import pandas as pd

from pipeline.core.io import write_json
from pipeline.core.logs import redirect_log
from pipeline.tomato_prune.figures import plot_optimisation, plot_sweeps
from pipeline.tomato_prune.optimisation import sweep_d4
from pipeline.tomato_prune.reachability import load_map
from pipeline.tomato_prune.study import optimise_study

with redirect_log(snakemake.log[0]):
    section, out = snakemake.params.section, snakemake.output
    rm = load_map(snakemake.input.map)
    opt = optimise_study(section, rm)
    write_json(opt, out.result)
    paper = section["paper"]
    d4, v6 = sweep_d4(rm, paper["d1max_mm"] * 1e-3)
    pd.DataFrame({"d4max_mm": d4 * 1e3, "v_pct": 100 * v6}).to_csv(out.fig6, index=False, float_format="%.6g")
    pd.DataFrame({"d1max_mm": rm.d1 * 1e3, "v_pct": 100 * rm.v_d4_fixed}).to_csv(out.fig7, index=False,
                                                                                 float_format="%.6g")
    plot_sweeps(rm, opt, paper, out.sweeps_fig)
    plot_optimisation(rm, opt, paper, out.optimisation_fig)
