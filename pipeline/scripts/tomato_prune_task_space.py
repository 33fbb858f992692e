"""Rule tomato_prune_task_space: seeded cut points x fixed branch directions (Ma et al. 2024, Section 4)."""
import numpy as np

from pipeline.core.logs import redirect_log
from pipeline.tomato_prune.study import task_space_study

with redirect_log(snakemake.log[0]) as log:
    task = task_space_study(snakemake.params.section, snakemake.params.seed)
    np.savez_compressed(snakemake.output.task, **task)
    log.info("%d points x %d directions", len(task["points"]), len(task["directions"]))
