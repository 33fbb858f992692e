"""Rule vine_planning: native OMPL planner comparison, Tests 1-2 (Section 10-11, Figs. 14-16)."""
import pandas as pd

from pipeline.core.io import write_json
from pipeline.core.logs import redirect_log
from pipeline.vine_prune.figures import plot_planning
from pipeline.vine_prune.planning import planning_study

with redirect_log(snakemake.log[0]):
    section, seed, out = snakemake.params.section, snakemake.params.seed, snakemake.output
    result, table, rows, paths = planning_study(section, seed)
    write_json(result, out.result)
    write_json(paths, out.paths)
    pd.DataFrame(table).to_csv(out.table, index=False, float_format="%.6g")
    pd.DataFrame(rows).to_csv(out.queries, index=False, float_format="%.6g")
    plot_planning(table, rows, result, out.figure)
