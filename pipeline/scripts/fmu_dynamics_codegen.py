"""Rule fmu_dynamics_codegen: generate one arm's M, h, g and tool-pose C code from the CasADi dynamics."""
from pathlib import Path

from pipeline.fmu.dynamics.codegen import generate_dynamics_c
from pipeline.core.logs import redirect_log

with redirect_log(snakemake.log[0]):
    for f in generate_dynamics_c(snakemake.wildcards.arm, Path(snakemake.output.c).parent):
        print(f"generated {f}")
