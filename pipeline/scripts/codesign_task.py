"""Rule codesign_task: seeded targets of one case from its task file, and the task-space figure."""
from pipeline.core.io import write_json
from pipeline.codesign.figures import plot_task
from pipeline.codesign.settings import case as case_settings
from pipeline.codesign.study import targets_table, task_study
from pipeline.core.logs import redirect_log

with redirect_log(snakemake.log[0]):
    case = case_settings(snakemake.params.case, 0)
    st, result = task_study(case, snakemake.params.seed)
    targets_table(st).to_parquet(snakemake.output.targets)
    write_json(result, snakemake.output.result)
    plot_task(st, f"{case.name}: {result['n_targets']} targets ({result['task_name']})", snakemake.output.task_fig)
