"""Rule tomato_harvest_task_space: picking models and poses (Peng et al. 2024, Section 2.3.1, Fig. 6)."""
from pipeline.core.io import write_json
from pipeline.core.logs import redirect_log
from pipeline.toolkit.sampling import rng_from
from pipeline.tomato_harvest.figures import plot_bunch
from pipeline.tomato_harvest.settings import settings
from pipeline.tomato_harvest.study import STUDY, task_space_study

with redirect_log(snakemake.log[0]):
    section, seed, out = snakemake.params.section, snakemake.params.seed, snakemake.output
    table, result = task_space_study(section, seed)
    table.to_parquet(out.poses, index=False)
    write_json(result, out.result)
    plot_bunch(table, settings(section).task, rng_from(seed, STUDY, "figure"), out.bunch_fig)
