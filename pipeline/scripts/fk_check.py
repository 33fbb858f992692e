"""Rule fk_check: FK spot checks of one arm and its figure."""
from pipeline.arms.fk_check import check_fk
from pipeline.core.io import write_json
from pipeline.core.logs import redirect_log
from pipeline.arms.figures import plot_arm_postures

with redirect_log(snakemake.log[0]):
    arm = snakemake.wildcards.arm
    p = snakemake.params
    result = check_fk(snakemake.input.arm, n_random=p.n_random, tolerance_m=p.tolerance_m, seed=p.seed)
    write_json(result, snakemake.output.check)
    plot_arm_postures(snakemake.input.arm, snakemake.output.figure, seed=p.seed)
    if not result["passed"]:
        raise SystemExit(f"FK check failed for {arm}: max error {result['max_error']:.3e}")
