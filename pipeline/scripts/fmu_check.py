"""Rule fmu_check: co-simulate every trajectory of one study's manifest through its arm's FMU."""
import time

from pipeline.core.io import write_json
from pipeline.fmu.servo.check import Tolerances, check_manifest, simulated_table
from pipeline.core.io import read_json
from pipeline.fmu.servo.figures import plot_clearance, plot_joints, plot_tool_paths
from pipeline.fmu.servo.model import ServoSettings
from pipeline.core.logs import redirect_log

with redirect_log(snakemake.log[0]):
    start, s, out = time.perf_counter(), snakemake.params.section, snakemake.output
    fmus = dict(zip(snakemake.params.arms, snakemake.input.fmus))
    check, sims = check_manifest(snakemake.input.manifest, fmus, ServoSettings.from_config(s),
                                 Tolerances.from_config(s), s["communication_step_s"])
    check["runtime_s"] = time.perf_counter() - start
    write_json(check, out.json)
    simulated_table(sims).to_csv(out.simulated, index=False, float_format="%.9g")
    plot_joints(check, sims, out.joints)
    plot_tool_paths(check, sims, out.tool_path)
    plot_clearance(check, sims, read_json(snakemake.input.manifest), out.clearance)
