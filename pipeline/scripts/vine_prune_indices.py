"""Rule vine_indices: Eq. 2-4 bounds, Eq. 15 fit, Eq. 16 check, ratio tables (Sections 4, 5, 7)."""
import pandas as pd

from pipeline.core.io import write_json
from pipeline.core.logs import redirect_log
from pipeline.vine_prune.figures import plot_indices
from pipeline.vine_prune.settings import check
from pipeline.vine_prune.study import indices_study, surrogate_check

with redirect_log(snakemake.log[0]):
    section, seed, out = snakemake.params.section, snakemake.params.seed, snakemake.output
    check(section)
    result, table = indices_study(section, seed)
    result["closed_form_check"] = surrogate_check(section, seed, result["eq15_fit"], table)
    write_json(result, out.result)
    pd.DataFrame(table).to_csv(out.table, index=False, float_format="%.12g")
    plot_indices(result, table, out.figure)
