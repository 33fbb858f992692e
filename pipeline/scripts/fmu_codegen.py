"""Rule fmu_codegen: generate the FMU's FK C code from the pipeline's CasADi kinematics."""
from pathlib import Path

from pipeline.fmu.servo.codegen import generate_fk_c
from pipeline.core.logs import redirect_log

with redirect_log(snakemake.log[0]):
    c, h = generate_fk_c(Path(snakemake.output.c).parent)
    print(f"generated {c} and {h}")
