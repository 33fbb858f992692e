"""Rule fmu_torques: co-simulate every trajectory of one study's manifest through its arm's dynamics FMU."""
import time

from casadi_models import load_arm
from pipeline.core.io import write_json
from pipeline.fmu.dynamics.check import check_torques, simulated_torques
from pipeline.fmu.dynamics.model import DynamicsSettings
from pipeline.fmu.servo.figures import plot_torque_ratio
from pipeline.core.logs import redirect_log

with redirect_log(snakemake.log[0]):
    start, s, out = time.perf_counter(), snakemake.params.section, snakemake.output
    fmus = dict(zip(snakemake.params.arms, snakemake.input.fmus))
    check, sims = check_torques(snakemake.input.manifest, fmus, DynamicsSettings.from_config(s),
                                s["communication_step_s"])
    check["runtime_s"] = time.perf_counter() - start
    write_json(check, out.json)
    simulated_torques(sims, load_arm(check["arm"])).to_csv(out.simulated, index=False, float_format="%.9g")
    plot_torque_ratio(check, sims, out.figure)
