"""Rule apple_workspace: Monte Carlo and dexterous workspace (Guo et al. 2023, Fig. 5-6)."""
import pandas as pd

from pipeline.apple_pick.figures import plot_dexterous, plot_extents, plot_workspace
from pipeline.apple_pick.study import workspace_study
from pipeline.core.io import write_json
from pipeline.core.logs import redirect_log

with redirect_log(snakemake.log[0]):
    section, out = snakemake.params.section, snakemake.output
    result, data = workspace_study(section, snakemake.params.seed)
    write_json(result, out.result)
    pd.DataFrame(result["hypotheses"]).to_csv(out.extents, index=False, float_format="%.6g")
    plot_workspace(data, result["extents_base_frame_m"], out.workspace_fig, result["paper_span_m"])
    plot_extents(result["hypotheses"], result["paper_span_m"], out.extents_fig)
    plot_dexterous(data, result, section["base_height_m"], out.dexterous_fig)
