"""Rule tomato_prune_posture: posture-optimal IK of every form at the paper's design (Section 3.4),
FK check (Section 5.1 steps 3-4), the paper's solver on a subsample; task-space, posture, Fig. 8 figures."""
import numpy as np

from pipeline.core.io import write_json
from pipeline.core.logs import redirect_log
from pipeline.tomato_prune.figures import plot_direction_map, plot_posture, plot_task_space
from pipeline.tomato_prune.study import posture_study

with redirect_log(snakemake.log[0]):
    section, out = snakemake.params.section, snakemake.output
    with np.load(snakemake.input.task) as z:
        task = dict(z)
    result, arrays = posture_study(section, task, snakemake.params.seed)
    write_json(result, out.result)
    np.savez_compressed(out.arrays, **arrays)
    first = int(np.flatnonzero(arrays["reachable"])[0])
    plot_task_space(task, section["arm"], arrays["q"][first], np.array(result["design_m"]), out.task_fig)
    plot_posture(arrays, result, section["posture"]["alpha_band_deg"], out.posture_fig)
    plot_direction_map(arrays["reach_by_direction"], task["opening"], task["azimuth"], out.direction_fig)
