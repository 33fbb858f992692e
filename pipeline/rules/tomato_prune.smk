# Study tomato_prune (Ma et al., Agriculture 2024, 14, 359): posture-optimal IK of
# the PRRPR pruning arm over 210,000 branch growth forms, reachability v(d1max, d4max), the
# Fig. 6/7 sweeps and the design of the two prismatic lengths.

from pipeline.tomato_prune.study import study_settings

PRUNE = config["tomato_prune"]
PRUNE_DIR = f"{RESULTS}/tomato_prune"
study_settings(PRUNE)  # cross-field checks (ValueError naming the field) before any job runs


# Jobs of a few seconds run in the main Snakemake process, not as cluster jobs
# (profiles/: cluster resources; Snakemake has no profile key for this).
localrules:
    tomato_prune_task_space, tomato_prune_optimise, tomato_prune_summary,


rule tomato_prune_task_space:
    priority: PRIORITY["tomato_prune_task_space"]
    input:
        arm=arm_file_relpath(PRUNE["arm"]),
    output:
        task=f"{PRUNE_DIR}/task_space.npz",
    params:
        section=PRUNE,
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/tomato_prune/tomato_prune_task_space.log",
    benchmark:
        f"{RESULTS}/benchmarks/tomato_prune/tomato_prune_task_space.tsv"
    conda:
        ENV
    script:
        "../scripts/tomato_prune_task_space.py"


rule tomato_prune_reach:
    priority: PRIORITY["tomato_prune_reach"]
    input:
        arm=arm_file_relpath(PRUNE["arm"]),
        task=f"{PRUNE_DIR}/task_space.npz",
    output:
        map=f"{PRUNE_DIR}/reach_map.npz",
        result=f"{PRUNE_DIR}/reach.json",
    params:
        section=PRUNE,
    log:
        f"{RESULTS}/logs/tomato_prune/tomato_prune_reach.log",
    benchmark:
        f"{RESULTS}/benchmarks/tomato_prune/tomato_prune_reach.tsv"
    conda:
        ENV
    script:
        "../scripts/tomato_prune_reach.py"


rule tomato_prune_posture:
    priority: PRIORITY["tomato_prune_posture"]
    input:
        arm=arm_file_relpath(PRUNE["arm"]),
        task=f"{PRUNE_DIR}/task_space.npz",
    output:
        result=f"{PRUNE_DIR}/posture.json",
        arrays=f"{PRUNE_DIR}/posture.npz",
        task_fig=figure(
            f"{PRUNE_DIR}/task_space.png",
            "tomato_prune_task_space.rst",
            category="tomato_prune",
            subcategory="task space",
            figure="target pruning space and branch directions",
        ),
        posture_fig=figure(
            f"{PRUNE_DIR}/posture.png",
            "tomato_prune_posture.rst",
            category="tomato_prune",
            subcategory="posture IK",
            figure="posture-optimal IK and the paper's solver",
        ),
        direction_fig=figure(
            f"{PRUNE_DIR}/direction_map.png",
            "tomato_prune_direction_map.rst",
            category="tomato_prune",
            subcategory="reachability",
            figure="Fig. 8 reachability per branch direction",
        ),
    params:
        section=PRUNE,
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/tomato_prune/tomato_prune_posture.log",
    benchmark:
        f"{RESULTS}/benchmarks/tomato_prune/tomato_prune_posture.tsv"
    conda:
        ENV
    script:
        "../scripts/tomato_prune_posture.py"


rule tomato_prune_optimise:
    priority: PRIORITY["tomato_prune_optimise"]
    input:
        map=f"{PRUNE_DIR}/reach_map.npz",
    output:
        result=f"{PRUNE_DIR}/optimise.json",
        fig6=f"{PRUNE_DIR}/fig6_sweep.csv",
        fig7=f"{PRUNE_DIR}/fig7_sweep.csv",
        sweeps_fig=figure(
            f"{PRUNE_DIR}/sweeps.png",
            "tomato_prune_sweeps.rst",
            category="tomato_prune",
            subcategory="reachability",
            figure="Fig. 6 and Fig. 7 sweeps",
        ),
        optimisation_fig=figure(
            f"{PRUNE_DIR}/optimisation.png",
            "tomato_prune_optimisation.rst",
            category="tomato_prune",
            subcategory="optimisation",
            figure="reachability map and optimum lengths",
        ),
    params:
        section=PRUNE,
    log:
        f"{RESULTS}/logs/tomato_prune/tomato_prune_optimise.log",
    benchmark:
        f"{RESULTS}/benchmarks/tomato_prune/tomato_prune_optimise.tsv"
    conda:
        ENV
    script:
        "../scripts/tomato_prune_optimise.py"


rule tomato_prune_casadi:
    priority: PRIORITY["tomato_prune_casadi"]
    input:
        arm=arm_file_relpath(PRUNE["arm"]),
        task=f"{PRUNE_DIR}/task_space.npz",
        posture=f"{PRUNE_DIR}/posture.npz",
        optimise=f"{PRUNE_DIR}/optimise.json",
    output:
        result=f"{PRUNE_DIR}/casadi.json",
        arrays=f"{PRUNE_DIR}/casadi.npz",
        figure=figure(
            f"{PRUNE_DIR}/casadi.png",
            "tomato_prune_casadi.rst",
            category="tomato_prune",
            subcategory="CasADi formulation",
            figure="posture NLP vs closed form, minimax designs",
        ),
    params:
        section=PRUNE,
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/tomato_prune/tomato_prune_casadi.log",
    benchmark:
        f"{RESULTS}/benchmarks/tomato_prune/tomato_prune_casadi.tsv"
    conda:
        ENV
    script:
        "../scripts/tomato_prune_casadi.py"


rule tomato_prune_sensitivity:
    priority: PRIORITY["tomato_prune_sensitivity"]
    input:
        arm=arm_file_relpath(PRUNE["arm"]),
    output:
        result=f"{PRUNE_DIR}/sensitivity.json",
        table=figure(
            f"{PRUNE_DIR}/sensitivity.csv",
            "tomato_prune_sensitivity_table.rst",
            category="tomato_prune",
            subcategory="fidelity",
            figure="task-space readings table",
        ),
        figure=figure(
            f"{PRUNE_DIR}/sensitivity.png",
            "tomato_prune_sensitivity.rst",
            category="tomato_prune",
            subcategory="fidelity",
            figure="task-space readings: v and designed lengths",
        ),
    params:
        section=PRUNE,
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/tomato_prune/tomato_prune_sensitivity.log",
    benchmark:
        f"{RESULTS}/benchmarks/tomato_prune/tomato_prune_sensitivity.tsv"
    conda:
        ENV
    script:
        "../scripts/tomato_prune_sensitivity.py"


rule tomato_prune_summary:
    input:
        reach=f"{PRUNE_DIR}/reach.json",
        posture=f"{PRUNE_DIR}/posture.json",
        optimise=f"{PRUNE_DIR}/optimise.json",
        casadi=f"{PRUNE_DIR}/casadi.json",
        sensitivity=f"{PRUNE_DIR}/sensitivity.json",
        motions=f"{PRUNE_DIR}/motions/manifest.json",  # its collision rows
    output:
        summary=f"{PRUNE_DIR}/summary.json",
    params:
        section=PRUNE,
        seed=config["seed"],
        run_name=config["run_name"],
    log:
        f"{RESULTS}/logs/tomato_prune/tomato_prune_summary.log",
    benchmark:
        f"{RESULTS}/benchmarks/tomato_prune/tomato_prune_summary.tsv"
    conda:
        ENV
    script:
        "../scripts/tomato_prune_summary.py"


if "tomato_prune" in STUDIES:
    TARGETS += [f"{PRUNE_DIR}/summary.json"]


# Motions of the PRRPR arm through a seeded sample of its posture-optimal cut postures, for
# the FMU check (fmu_check.manifests).
PRUNE_MOTIONS = [f"{PRUNE_DIR}/motions/prune_{k}.csv" for k in range(PRUNE["motions"]["n_trajectories"])]


rule tomato_prune_motions:
    priority: PRIORITY["tomato_prune_motions"]
    input:
        arm=arm_file_relpath(PRUNE["arm"]),
        task=f"{PRUNE_DIR}/task_space.npz",
        posture=f"{PRUNE_DIR}/posture.json",
        arrays=f"{PRUNE_DIR}/posture.npz",
    output:
        manifest=f"{PRUNE_DIR}/motions/manifest.json",
        tables=PRUNE_MOTIONS,
    params:
        section=PRUNE,
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/tomato_prune/tomato_prune_motions.log",
    benchmark:
        f"{RESULTS}/benchmarks/tomato_prune/tomato_prune_motions.tsv"
    conda:
        ENV
    script:
        "../scripts/tomato_prune_motions.py"
