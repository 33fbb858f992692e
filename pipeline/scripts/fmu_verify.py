"""Rule fmu_verify: validate one arm's FMI 2.0 and 3.0 FMUs and compare their FK with the pipeline's FK."""
import time

from pipeline.core.io import write_json
from pipeline.fmu.servo.model import ServoSettings
from pipeline.fmu.servo.verify import verify_fmu
from pipeline.core.logs import redirect_log

with redirect_log(snakemake.log[0]):
    start, s = time.perf_counter(), snakemake.params.section
    rec = verify_fmu(snakemake.input.fmu, snakemake.wildcards.arm, ServoSettings.from_config(s),
                     n_fk=s["verify"]["n_fk"], seed=snakemake.params.seed, fk_tolerance=s["verify"]["fk_tolerance_m"],
                     fmu3_path=snakemake.input.fmu3)
    rec["runtime_s"] = time.perf_counter() - start
    write_json(rec, snakemake.output.json)
    if not rec["passed"]:
        raise SystemExit(f"FMU verification failed for {snakemake.wildcards.arm}: {rec}")
