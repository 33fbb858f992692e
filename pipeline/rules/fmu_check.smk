# FMU-wrapped arm check: build the arm_servo co-simulation FMU of every arm whose check runs
# from fmus/arm_servo (the model) and fmus/common (the shared FMI glue), verify it, and
# co-simulate every planned trajectory through it. The torque verdicts (arm_dynamics FMU)
# are rules of fmu_dynamics.smk; fmu_summary here collects both.

from pipeline.fmu.workflow import available_studies, check_manifests, unavailable_manifests
from pipeline.workflow.fmu_plan import fmu_plan

FMU_SRC = "fmus/arm_servo"
FMU_COMMON = expand("fmus/common/{f}", f=["model_api.h", "fmu_support.c", "fmi2Functions.c", "fmi3Functions.c",
                                           "fmi2ModelDescription.xml.j2", "fmi3ModelDescription.xml.j2",
                                           "documentation.html.j2"])
FMU_BUILD = "results/_build/fmus"
FMU_CFG = config["fmu_check"]
_CODESIGN_CASES = config.get("codesign", {}).get("cases", [])
# What runs (config `studies`): the manifests of the selected studies (fmu_check) and every
# codesign case's motions (codesign; one row per case in the summary), each through its own
# arm's FMU; servo FMUs of the arms verified; dynamics FMUs and torque verdicts of the arms
# with motors (fmu_dynamics.smk); nothing for any other arm.
FMU_PLAN = fmu_plan(config, STUDIES, RESULTS)
FMU_MANIFESTS = FMU_PLAN.manifests
FMU_ARMS = FMU_PLAN.servo_arms
FMU_PARTS = {"summary": FMU_PLAN.runs, "reference": FMU_PLAN.reference, "servo": list(FMU_PLAN.manifests),
             "torques": list(FMU_PLAN.torque_arms)}

# A mistyped manifest is an error before any job (not a silently skipped study); checked
# once every rule file is included, so manifests of studies included later count.
CHECKS_AFTER_INCLUDES.append(lambda: check_manifests(FMU_CFG["manifests"], RESULTS, workflow.rules, CONFIG_SOURCES))


# Jobs of a few seconds run in the main Snakemake process, not as cluster jobs
# (profiles/: cluster resources; Snakemake has no profile key for this).
localrules:
    fmu_codegen, fmu_build, fmu_build_fmi3, fmu_verify, fmu_reference, fmu_summary,


rule fmu_codegen:
    input:
        kinematics="casadi_models/kinematics.py",
        codegen="pipeline/fmu/servo/codegen.py",
    output:
        c=f"{FMU_BUILD}/arm_servo/arm_servo_fk.c",
        h=f"{FMU_BUILD}/arm_servo/arm_servo_fk.h",
    log:
        f"{RESULTS}/logs/fmu_check/codegen.log",
    benchmark:
        f"{RESULTS}/benchmarks/fmu_check/codegen.tsv"
    conda:
        ENV
    script:
        "../scripts/fmu_codegen.py"


rule fmu_build:
    input:
        sources=expand(f"{FMU_SRC}/{{f}}", f=["model.h", "model.c", "equations.html.j2"]),
        common=FMU_COMMON,
        fk_c=rules.fmu_codegen.output.c,
        fk_h=rules.fmu_codegen.output.h,
        arm=lambda w: arm_file_relpath(w.arm),
        # the model-description generator is part of the FMU's source
        generator=["pipeline/fmu/build.py", "pipeline/fmu/servo/model.py"],
    output:
        fmu=f"{FMU_BUILD}/arm_servo_{{arm}}.fmu",
    params:
        fmi_version=2,
        # only what the FMU's start values depend on, so other settings do not rebuild it
        section={k: FMU_CFG[k] for k in ("servo", "limits", "communication_step_s")},
        source_dir=lambda w, input: str(Path(input.sources[0]).parent),
    log:
        f"{RESULTS}/logs/fmu_check/build_{{arm}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/fmu_check/build_{{arm}}.tsv"
    conda:
        ENV
    script:
        "../scripts/fmu_build.py"


# The same model source as FMI 3.0 Co-Simulation (fmus/common/fmi3Functions.c).
use rule fmu_build as fmu_build_fmi3 with:
    output:
        fmu=f"{FMU_BUILD}/fmi3/arm_servo_{{arm}}.fmu",
    params:
        fmi_version=3,
        section={k: FMU_CFG[k] for k in ("servo", "limits", "communication_step_s")},
        source_dir=lambda w, input: str(Path(input.sources[0]).parent),
    log:
        f"{RESULTS}/logs/fmu_check/build_fmi3_{{arm}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/fmu_check/build_fmi3_{{arm}}.tsv"


rule fmu_verify:
    input:
        fmu=rules.fmu_build.output.fmu,
        fmu3=rules.fmu_build_fmi3.output.fmu,
    output:
        json=f"{RESULTS}/fmu_check/verify/{{arm}}.json",
    params:
        section=FMU_CFG,
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/fmu_check/verify_{{arm}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/fmu_check/verify_{{arm}}.tsv"
    conda:
        ENV
    script:
        "../scripts/fmu_verify.py"


rule fmu_reference:
    input:
        fmu=f"{FMU_BUILD}/arm_servo_apple6.fmu",
        reference=[f"{FMU_SRC}/arm_servo_in.csv", f"{FMU_SRC}/arm_servo_ref.csv"],
        equations="pipeline/fmu/servo/reference.py",
    output:
        json=f"{RESULTS}/fmu_check/reference.json",
        figure=figure(
            f"{RESULTS}/fmu_check/reference.png",
            "fmu_reference.rst",
            category="fmu_check",
            subcategory="verification",
            figure="FMU vs scipy reference result",
        ),
    log:
        f"{RESULTS}/logs/fmu_check/reference.log",
    benchmark:
        f"{RESULTS}/benchmarks/fmu_check/reference.tsv"
    conda:
        ENV
    script:
        "../scripts/fmu_reference.py"


rule fmu_check:
    input:
        manifest=lambda w: FMU_MANIFESTS[w.study],
        # the FMU of the arm of the study's motions only
        fmus=lambda w: [f"{FMU_BUILD}/arm_servo_{FMU_PLAN.arms[w.study]}.fmu"],
    output:
        json=f"{RESULTS}/fmu_check/{{study}}/checks.json",
        simulated=f"{RESULTS}/fmu_check/{{study}}/simulated.csv",
        joints=figure(
            f"{RESULTS}/fmu_check/{{study}}/joints.png",
            "fmu_joints.rst",
            category="fmu_check",
            subcategory="co-simulation",
            study="{study}",
            figure="reference vs simulated joints",
        ),
        tool_path=figure(
            f"{RESULTS}/fmu_check/{{study}}/tool_path.png",
            "fmu_tool_path.rst",
            category="fmu_check",
            subcategory="co-simulation",
            study="{study}",
            figure="tool paths",
        ),
        clearance=figure(
            f"{RESULTS}/fmu_check/{{study}}/clearance.png",
            "fmu_clearance.rst",
            category="fmu_check",
            subcategory="co-simulation",
            study="{study}",
            figure="clearance along the simulated paths",
        ),
    params:
        section=FMU_CFG,
        arms=lambda w: [FMU_PLAN.arms[w.study]],
    wildcard_constraints:
        study="|".join(FMU_MANIFESTS) or "^$",
    log:
        f"{RESULTS}/logs/fmu_check/check_{{study}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/fmu_check/check_{{study}}.tsv"
    conda:
        ENV
    script:
        "../scripts/fmu_check.py"


rule fmu_summary:
    input:
        checks=lambda w: expand(f"{RESULTS}/fmu_check/{{study}}/checks.json", study=available_studies(FMU_MANIFESTS, workflow.rules)),
        # The per-study figures are needed by nothing else; depending on them here builds them.
        figures=lambda w: expand(f"{RESULTS}/fmu_check/{{study}}/{{f}}.png", study=available_studies(FMU_MANIFESTS, workflow.rules),
                                 f=["joints", "tool_path"])
        + expand(f"{RESULTS}/fmu_check/{{study}}/torque_ratio.png", study=torque_studies()),
        verify=expand(f"{RESULTS}/fmu_check/verify/{{arm}}.json", arm=FMU_PLAN.servo_arms),
        reference=[rules.fmu_reference.output.json] if FMU_PLAN.reference else [],
        # torque verdicts of pipeline/rules/fmu_dynamics.smk (paths only: rule files refer to
        # each other's outputs by path)
        torques=lambda w: expand(f"{RESULTS}/fmu_check/{{study}}/torques.json", study=torque_studies()),
        dynamics_verify=lambda w: expand(f"{RESULTS}/fmu_check/verify_dynamics/{{arm}}.json", arm=DYN_ARMS),
    output:
        summary=f"{RESULTS}/fmu_check/summary.json",
        table=figure(
            f"{RESULTS}/fmu_check/pass_fail.csv",
            "fmu_pass_fail.rst",
            category="fmu_check",
            subcategory="co-simulation",
            figure="pass/fail table",
        ),
        torques=figure(
            f"{RESULTS}/fmu_check/torques.csv",
            "fmu_torques.rst",
            category="fmu_check",
            subcategory="torques",
            figure="torque table",
        ),
    params:
        skipped=lambda w: unavailable_manifests(FMU_MANIFESTS, workflow.rules),
        # FMU studies without a torque verdict and why (a kinematics-only arm)
        torque_skipped=FMU_PLAN.torque_skipped,
        config_name=config["run_name"],
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/fmu_check/summary.log",
    benchmark:
        f"{RESULTS}/benchmarks/fmu_check/summary.tsv"
    conda:
        ENV
    script:
        "../scripts/fmu_summary.py"


if FMU_PLAN.runs:
    TARGETS += [f"{RESULTS}/fmu_check/summary.json", f"{RESULTS}/fmu_check/pass_fail.csv",
                f"{RESULTS}/fmu_check/torques.csv"]
if FMU_PLAN.reference:
    TARGETS += [f"{RESULTS}/fmu_check/reference.png"]
