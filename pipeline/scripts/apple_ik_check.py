"""Rule apple_ik_check: closed-form IK round trips and the numeric cross-check."""
from pipeline.apple_pick.figures import plot_ik_branches, plot_ik_check
from pipeline.apple_pick.study import ik_study
from pipeline.core.io import write_json
from pipeline.core.logs import redirect_log

with redirect_log(snakemake.log[0]):
    result, example = ik_study(snakemake.params.section, snakemake.params.seed)
    write_json(result, snakemake.output.result)
    plot_ik_branches(example["kin"], example, snakemake.output.branches_fig)
    plot_ik_check(result, snakemake.output.check_fig)
    if not result["round_trip"]["passed"]:
        raise SystemExit(f"closed-form IK round trip failed: {result['round_trip']}")
