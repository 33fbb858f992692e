"""Rules fmu_build, fmu_build_fmi3: compile the arm_servo FMU (FMI 2.0 or 3.0) of one arm with gcc."""
from pathlib import Path

from pipeline.fmu.build import build_fmu
from pipeline.fmu.servo.model import ServoSettings
from pipeline.core.logs import redirect_log

with redirect_log(snakemake.log[0]):
    p = snakemake.params
    build_fmu(snakemake.wildcards.arm, snakemake.output.fmu, ServoSettings.from_config(p.section),
              step_size=p.section["communication_step_s"], source_dir=p.source_dir,
              fk_dir=Path(snakemake.input.fk_c).parent, fmi_version=p.fmi_version)
