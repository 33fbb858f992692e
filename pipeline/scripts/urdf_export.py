"""Rules urdf_export and design_urdf: the URDF of an arm file (or a study's chosen design), checked."""
import json

from casadi_models import load_arm
from pipeline.core.logs import redirect_log
from pipeline.arms.urdf_check import check_urdf, chosen_design
from pipeline.core.io import write_json

with redirect_log(snakemake.log[0]):
    p = snakemake.params
    study = snakemake.wildcards.get("study") or p.get("study")
    case = snakemake.wildcards.get("case")
    label = f"{study}_{case}" if case else study
    design = None
    if study:
        design = chosen_design(study, json.loads(open(snakemake.input.design).read()), load_arm(snakemake.input.arm))
    print(f"URDF of {snakemake.input.arm}" + (f", {label}'s chosen design {design}" if study else ""))
    result = check_urdf(snakemake.input.arm, snakemake.output.urdf, n_random=p.n_random, tolerance_m=p.tolerance_m,
                        torque_tolerance_rel=p.torque_tolerance_rel, seed=p.seed, design=design, label=label)
    write_json(result, snakemake.output.check)
    print(json.dumps({k: result[k] for k in ("fk_max_error", "passed")}))
    if not result["passed"]:
        raise SystemExit(f"URDF check failed: {result}")
