"""Rule tomato_prune_sensitivity: v at the paper's design and the designed lengths under each
task-space reading, with the paper's own solver (issue 13 item 5); table and figure."""
import pandas as pd

from pipeline.core.io import write_json
from pipeline.core.logs import redirect_log
from pipeline.tomato_prune.figures import plot_sensitivity
from pipeline.tomato_prune.study import sensitivity_study

with redirect_log(snakemake.log[0]):
    section, out = snakemake.params.section, snakemake.output
    rows = sensitivity_study(section, snakemake.params.seed)
    write_json({"rows": rows}, out.result)
    table = pd.DataFrame(rows)
    for col in [c for c in table.columns if c.endswith("_m")]:
        table[col.removesuffix("_m") + "_mm"] = 1e3 * table.pop(col)
    for col in [c for c in table.columns if c.startswith("v_")]:
        table[col + "_pct"] = 100 * table.pop(col)
    table.to_csv(out.table, index=False, float_format="%.6g")
    plot_sensitivity(rows, section["paper"], out.figure)
