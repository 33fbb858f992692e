# Torque verdicts of the FMU check: build the arm_dynamics co-simulation FMU (FMI 2.0 and
# 3.0) of every arm whose torque verdict runs (FMU_PLAN of fmu_check.smk), from fmus/arm_dynamics (the model),
# fmus/common (the shared FMI glue) and C that CasADi generates per arm; verify it; and
# co-simulate every planned trajectory of the manifests of pipeline/rules/fmu_check.smk
# (FMU_PLAN, FMU_MANIFESTS, FMU_COMMON, FMU_BUILD, FMU_CFG) through it. A study whose arm file
# has no motors (a kinematics-only codesign arm) has no torque verdict; the FMU summary says why.

from pipeline.fmu.workflow import check_dynamics_arms

DYN_SRC = "fmus/arm_dynamics"
DYN_CFG = FMU_CFG["dynamics"]
# The configured arms (with fmu_check selected) and the arms of the studies' motions with motors.
DYN_ARMS = FMU_PLAN.dynamics_arms
# A configured dynamics arm without motors, or a case that asks for torques on such an arm,
# is refused before any job (file, field, why).
check_dynamics_arms(DYN_CFG["arms"], _CODESIGN_CASES, CONFIG_SOURCES)


localrules:
    fmu_dynamics_codegen, fmu_dynamics_build, fmu_dynamics_verify,


rule fmu_dynamics_codegen:
    input:
        arm=lambda w: arm_file_relpath(w.arm),
        dynamics=["casadi_models/dynamics.py", "casadi_models/inertia.py", "casadi_models/kinematics.py"],
        codegen="pipeline/fmu/dynamics/codegen.py",
    output:
        c=f"{FMU_BUILD}/arm_dynamics/{{arm}}/arm_dynamics_gen.c",
        h=f"{FMU_BUILD}/arm_dynamics/{{arm}}/arm_dynamics_gen.h",
        arm_h=f"{FMU_BUILD}/arm_dynamics/{{arm}}/arm_dynamics_arm.h",
    log:
        f"{RESULTS}/logs/fmu_check/dynamics_codegen_{{arm}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/fmu_check/dynamics_codegen_{{arm}}.tsv"
    conda:
        ENV
    script:
        "../scripts/fmu_dynamics_codegen.py"


# FMI 2.0 and 3.0 from the same sources in one job (one interpreter start for both).
rule fmu_dynamics_build:
    input:
        sources=expand(f"{DYN_SRC}/{{f}}", f=["model.h", "model.c", "equations.html.j2"]),
        common=FMU_COMMON,
        generated=rules.fmu_dynamics_codegen.output,
        generator=["pipeline/fmu/build.py", "pipeline/fmu/dynamics/model.py"],
    output:
        fmu=f"{FMU_BUILD}/arm_dynamics_{{arm}}.fmu",
        fmu3=f"{FMU_BUILD}/fmi3/arm_dynamics_{{arm}}.fmu",
    params:
        # only what the FMU's start values depend on
        section={"dynamics": {k: DYN_CFG[k] for k in ("controller", "natural_frequency_rad_s", "damping_ratio",
                                                      "internal_step_s")},
                 "communication_step_s": FMU_CFG["communication_step_s"]},
        source_dir=lambda w, input: str(Path(input.sources[0]).parent),
    log:
        f"{RESULTS}/logs/fmu_check/dynamics_build_{{arm}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/fmu_check/dynamics_build_{{arm}}.tsv"
    conda:
        ENV
    script:
        "../scripts/fmu_dynamics_build.py"


rule fmu_dynamics_verify:
    input:
        fmu=rules.fmu_dynamics_build.output.fmu,
        fmu3=rules.fmu_dynamics_build.output.fmu3,
    output:
        json=f"{RESULTS}/fmu_check/verify_dynamics/{{arm}}.json",
    params:
        section=FMU_CFG,
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/fmu_check/dynamics_verify_{{arm}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/fmu_check/dynamics_verify_{{arm}}.tsv"
    conda:
        ENV
    script:
        "../scripts/fmu_dynamics_verify.py"


rule fmu_torques:
    input:
        manifest=lambda w: FMU_MANIFESTS[w.study],
        # the dynamics FMU of the arm of the study's motions only
        fmus=lambda w: [f"{FMU_BUILD}/arm_dynamics_{FMU_PLAN.torque_arms[w.study]}.fmu"],
    output:
        json=f"{RESULTS}/fmu_check/{{study}}/torques.json",
        simulated=f"{RESULTS}/fmu_check/{{study}}/torques_simulated.csv",
        figure=figure(
            f"{RESULTS}/fmu_check/{{study}}/torque_ratio.png",
            "fmu_torque_ratio.rst",
            category="fmu_check",
            subcategory="torques",
            study="{study}",
            figure="torque demand / peak torque",
        ),
    params:
        section=FMU_CFG,
        arms=lambda w: [FMU_PLAN.torque_arms[w.study]],
    wildcard_constraints:
        study="|".join(FMU_PLAN.torque_arms) or "^$",
    log:
        f"{RESULTS}/logs/fmu_check/torques_{{study}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/fmu_check/torques_{{study}}.tsv"
    conda:
        ENV
    script:
        "../scripts/fmu_torques.py"
