"""Rule vine_evaluation: Prubot workspace (Fig. 10) and cut-point reachability (Section 10)."""
import pandas as pd

from pipeline.core.io import write_json
from pipeline.core.logs import redirect_log
from pipeline.vine_prune.evaluation import KINDS, evaluation_study
from pipeline.vine_prune.figures import plot_workspace

with redirect_log(snakemake.log[0]):
    section, seed, out = snakemake.params.section, snakemake.params.seed, snakemake.output
    result, data = evaluation_study(section, seed)
    write_json(result, out.result)
    P = data["cut_points"]
    pd.DataFrame({"kind": [KINDS[k] for k in data["kinds"]], "x_m": P[:, 0], "y_m": P[:, 1], "z_m": P[:, 2],
                  "reached": data["success"]}).to_csv(out.cut_points, index=False, float_format="%.6g")
    plot_workspace(data, result, section, out.figure, section["evaluation"]["plot_points"])
