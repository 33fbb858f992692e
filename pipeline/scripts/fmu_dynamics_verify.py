"""Rule fmu_dynamics_verify: validate one arm's dynamics FMUs; static gravity, passive energy, FMI 2 = FMI 3."""
import time

from pipeline.core.io import write_json
from pipeline.fmu.dynamics.model import DynamicsSettings
from pipeline.fmu.dynamics.verify import VerifySettings, verify_dynamics_fmu
from pipeline.core.logs import redirect_log

with redirect_log(snakemake.log[0]):
    start, s = time.perf_counter(), snakemake.params.section
    rec = verify_dynamics_fmu(snakemake.input.fmu, snakemake.input.fmu3, snakemake.wildcards.arm,
                              DynamicsSettings.from_config(s), VerifySettings.from_config(s), seed=snakemake.params.seed)
    rec["runtime_s"] = time.perf_counter() - start
    write_json(rec, snakemake.output.json)
    if not rec["passed"]:
        raise SystemExit(f"dynamics FMU verification failed for {snakemake.wildcards.arm}: {rec['checks']}")
