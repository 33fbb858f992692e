# Study codesign: design your own arm. One case per entry of config codesign.cases (an arm
# file, a task file, objectives, optimiser and motion settings); every case goes through the
# same loop: task sampling -> posture-free reachability -> NSGA-II -> motions -> FMU check.

from pipeline.codesign.settings import settings as codesign_settings

CODESIGN = config["codesign"]
CASES = codesign_settings(CODESIGN)  # cross-field checks before any job runs
CASE_CFG = {c["name"]: c for c in CODESIGN["cases"]}
CD_DIR = f"{RESULTS}/codesign/{{case}}"
FIGURE_VALUES["case"] = list(CASE_CFG)


localrules:
    codesign_task, codesign_summary,


rule codesign_task:
    priority: PRIORITY["codesign_task"]
    input:
        task=lambda w: CASE_CFG[w.case]["task"],
        arm=lambda w: arm_file_relpath(CASE_CFG[w.case]["arm"]),
    output:
        targets=f"{CD_DIR}/targets.parquet",
        result=f"{CD_DIR}/task.json",
        task_fig=figure(
            f"{CD_DIR}/task_space.png",
            "codesign_task.rst",
            category="codesign/{case}",
            subcategory="case",
            case="{case}",
            figure="task space",
        ),
    params:
        case=lambda w: CASE_CFG[w.case],
        seed=config["seed"],
    wildcard_constraints:
        case="|".join(CASE_CFG) or "^$",
    log:
        f"{RESULTS}/logs/codesign/{{case}}_task.log",
    benchmark:
        f"{RESULTS}/benchmarks/codesign/{{case}}_task.tsv"
    conda:
        ENV
    script:
        "../scripts/codesign_task.py"


rule codesign_optimise:
    priority: PRIORITY["codesign_optimise"]
    input:
        task=lambda w: CASE_CFG[w.case]["task"],
        arm=lambda w: arm_file_relpath(CASE_CFG[w.case]["arm"]),
        targets=f"{CD_DIR}/targets.parquet",
    output:
        result=f"{CD_DIR}/optimum.json",
        front=f"{CD_DIR}/pareto_front.csv",
        evaluated=f"{CD_DIR}/evaluated.csv",
        history=f"{CD_DIR}/nsga2_history.csv",
        front_fig=figure(
            f"{CD_DIR}/front.png",
            "codesign_front.rst",
            category="codesign/{case}",
            subcategory="case",
            case="{case}",
            figure="NSGA-II front and the chosen design",
        ),
        convergence_fig=figure(
            f"{CD_DIR}/convergence.png",
            "codesign_convergence.rst",
            category="codesign/{case}",
            subcategory="case",
            case="{case}",
            figure="NSGA-II convergence",
        ),
    params:
        case=lambda w: CASE_CFG[w.case],
        seed=config["seed"],
        limits=config["fmu_check"]["limits"],  # timing of the torque objectives' motion set
    threads: 2
    wildcard_constraints:
        case="|".join(CASE_CFG) or "^$",
    log:
        f"{RESULTS}/logs/codesign/{{case}}_optimise.log",
    benchmark:
        f"{RESULTS}/benchmarks/codesign/{{case}}_optimise.tsv"
    conda:
        ENV
    script:
        "../scripts/codesign_optimise.py"


rule codesign_motion:
    priority: PRIORITY["codesign_motion"]
    input:
        task=lambda w: CASE_CFG[w.case]["task"],
        arm=lambda w: arm_file_relpath(CASE_CFG[w.case]["arm"]),
        targets=f"{CD_DIR}/targets.parquet",
        optimum=f"{CD_DIR}/optimum.json",
    output:
        trajectory=f"{CD_DIR}/trajectories/{{case}}.csv",
        manifest=f"{CD_DIR}/trajectories/manifest.json",
        result=f"{CD_DIR}/motion.json",
        motion_fig=figure(
            f"{CD_DIR}/motion.png",
            "codesign_motion.rst",
            category="codesign/{case}",
            subcategory="case",
            case="{case}",
            figure="motion of the chosen design",
        ),
        clearance_fig=figure(
            f"{CD_DIR}/clearance.png",
            "codesign_clearance.rst",
            category="codesign/{case}",
            subcategory="case",
            case="{case}",
            figure="clearance of the motion and the scene at its closest approach",
        ),
    params:
        case=lambda w: CASE_CFG[w.case],
        seed=config["seed"],
        limits=config["fmu_check"]["limits"],
    wildcard_constraints:
        case="|".join(CASE_CFG) or "^$",
    log:
        f"{RESULTS}/logs/codesign/{{case}}_motion.log",
    benchmark:
        f"{RESULTS}/benchmarks/codesign/{{case}}_motion.tsv"
    conda:
        ENV
    script:
        "../scripts/codesign_motion.py"


rule codesign_summary:
    input:
        task=f"{CD_DIR}/task.json",
        optimum=f"{CD_DIR}/optimum.json",
        motion=f"{CD_DIR}/motion.json",
        # the FMU check of the case's motions (rule fmu_check, study codesign_<case>)
        fmu=f"{RESULTS}/fmu_check/codesign_{{case}}/checks.json",
    output:
        summary=f"{CD_DIR}/summary.json",
    params:
        case=lambda w: CASE_CFG[w.case],
        seed=config["seed"],
        run_name=config["run_name"],
    wildcard_constraints:
        case="|".join(CASE_CFG) or "^$",
    log:
        f"{RESULTS}/logs/codesign/{{case}}_summary.log",
    benchmark:
        f"{RESULTS}/benchmarks/codesign/{{case}}_summary.tsv"
    conda:
        ENV
    script:
        "../scripts/codesign_summary.py"


if "codesign" in STUDIES:
    TARGETS += expand(f"{RESULTS}/codesign/{{case}}/summary.json", case=list(CASE_CFG))
