"""Rule fmu_dynamics_build: compile one arm's arm_dynamics FMU as FMI 2.0 and FMI 3.0 with gcc."""
from pathlib import Path

from pipeline.fmu.dynamics.model import DynamicsSettings, build_dynamics_fmu
from pipeline.core.logs import redirect_log

with redirect_log(snakemake.log[0]):
    p, out = snakemake.params, snakemake.output
    for version, path in ((2, out.fmu), (3, out.fmu3)):
        build_dynamics_fmu(snakemake.wildcards.arm, path, DynamicsSettings.from_config(p.section),
                           step_size=p.section["communication_step_s"], source_dir=p.source_dir,
                           gen_dir=Path(snakemake.input.generated[0]).parent, fmi_version=version)
