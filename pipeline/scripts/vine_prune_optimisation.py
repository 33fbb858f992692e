"""Rule vine_optimisation: feasible space (Fig. 5-6) and NSGA-II Pareto front (Fig. 7)."""
import json
from pathlib import Path

import pandas as pd

from pipeline.core.io import read_json, write_json
from pipeline.core.logs import redirect_log
from pipeline.vine_prune.figures import plot_feasible, plot_front
from pipeline.vine_prune.study import optimisation_study

with redirect_log(snakemake.log[0]):
    section, seed, out = snakemake.params.section, snakemake.params.seed, snakemake.output
    indices = read_json(snakemake.input.indices)
    table = {k: v.to_numpy() for k, v in pd.read_csv(snakemake.input.table).items()}
    result, data = optimisation_study(section, seed, indices, table)
    write_json(result, out.result)
    pd.DataFrame({"l2_m": data["front_X"][:, 0], "l3_m": data["front_X"][:, 1], "objective1": data["front_F"][:, 0],
                  "objective2": data["front_F"][:, 1]}).sort_values("l2_m").to_csv(out.front, index=False,
                                                                                  float_format="%.8g")
    pd.DataFrame([{"reading": name, "l2_m": x[0], "l3_m": x[1]} for name, r in result["readings"].items()
                  for x in r["front_X"]], columns=["reading", "l2_m", "l3_m"]).to_csv(
        out.front_readings, index=False, float_format="%.8g")
    plot_feasible(data, result, out.feasible_fig, out.zoom_fig, section["optimisation"]["plot_points"])
    plot_front(data, result, out.front_fig)
