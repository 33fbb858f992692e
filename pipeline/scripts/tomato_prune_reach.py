"""Rule tomato_prune_reach: reachability v(d1max, d4max) of every form on the design grid (Section 5.1)."""
import time

import numpy as np

from pipeline.core.io import write_json
from pipeline.core.logs import redirect_log
from pipeline.tomato_prune.reachability import save_map
from pipeline.tomato_prune.study import reach_study

with redirect_log(snakemake.log[0]):
    t0 = time.perf_counter()
    with np.load(snakemake.input.task) as task:
        rm = reach_study(snakemake.params.section, dict(task))
    save_map(rm, snakemake.output.map)
    write_json({"runtime_s": time.perf_counter() - t0, "v_search_bounds": float(rm.v[-1, -1]),
                "n_forms": int(rm.d1_opt.size)}, snakemake.output.result)
