"""Rule tomato_harvest_validate: Section 3 (Fig. 7 sweeps, Fig. 8 points, Fig. 9 traversal, Table 4)."""
import json
from pathlib import Path

import pandas as pd

from pipeline.core.io import read_json, write_json
from pipeline.core.logs import redirect_log
from pipeline.tomato_harvest.figures import plot_comparison, plot_spheres, plot_sweeps, plot_traversal
from pipeline.tomato_harvest.study import validation_study

with redirect_log(snakemake.log[0]):
    i, out = snakemake.input, snakemake.output
    load = read_json
    result, sweeps, spheres, sdata, trav = validation_study(snakemake.params.section, snakemake.params.seed,
                                                            pd.read_parquet(i.poses), load(i.optimum),
                                                            threads=snakemake.threads)
    write_json(result, out.result)
    for frame, path in ((sweeps, out.sweeps), (spheres, out.spheres), (trav, out.traversal)):
        frame.to_csv(path, index=False, float_format="%.6g")
    plot_sweeps(sweeps, result["sweep_centre_mm"], out.sweeps_fig)
    plot_spheres(spheres, sdata, out.spheres_fig)
    plot_traversal(trav, out.traversal_fig)
    plot_comparison(load(i.compare), result, out.comparison_fig)
