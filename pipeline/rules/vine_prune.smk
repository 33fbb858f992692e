# Study vine_prune (Molaei & Ghatrehsamani, AgriEngineering 2022): l2 + l3 bounds
# from the vine task space, global translational manipulability and isotropy of the 4R arm
# section (Eq. 15-16 derived), NSGA-II design optimisation, workspace and cut-point
# reachability of the 7R Prubot.

VINE = config["vine_prune"]
VINE_DIR = f"{RESULTS}/vine_prune"


# Jobs of a few seconds run in the main Snakemake process, not as cluster jobs
# (profiles/: cluster resources; Snakemake has no profile key for this).
localrules:
    vine_summary,


rule vine_indices:
    priority: PRIORITY["vine_indices"]
    input:
        arm=arm_file_relpath(VINE["arm_section"]),
        parent=arm_file_relpath(VINE["arm"]),  # the section is a view of the 7R arm file
    output:
        result=f"{VINE_DIR}/indices.json",
        table=f"{VINE_DIR}/ratio_table.csv",
        figure=figure(
            f"{VINE_DIR}/indices.png",
            "vine_prune_indices.rst",
            category="vine_prune",
            subcategory="indices",
            figure="Eq. 15-16 global indices",
        ),
    params:
        section=VINE,
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/vine_prune/vine_indices.log",
    benchmark:
        f"{RESULTS}/benchmarks/vine_prune/vine_indices.tsv"
    conda:
        ENV
    script:
        "../scripts/vine_prune_indices.py"


rule vine_optimisation:
    priority: PRIORITY["vine_optimisation"]
    input:
        indices=f"{VINE_DIR}/indices.json",
        table=f"{VINE_DIR}/ratio_table.csv",
    output:
        result=f"{VINE_DIR}/optimisation.json",
        front=f"{VINE_DIR}/pareto_front.csv",
        front_readings=f"{VINE_DIR}/pareto_front_readings.csv",
        feasible_fig=figure(
            f"{VINE_DIR}/feasible_space.png",
            "vine_prune_feasible.rst",
            category="vine_prune",
            subcategory="optimisation",
            figure="Fig. 5 feasible space",
        ),
        zoom_fig=figure(
            f"{VINE_DIR}/feasible_space_zoom.png",
            "vine_prune_feasible_zoom.rst",
            category="vine_prune",
            subcategory="optimisation",
            figure="Fig. 6 Pareto section",
        ),
        front_fig=figure(
            f"{VINE_DIR}/pareto_front.png",
            "vine_prune_pareto.rst",
            category="vine_prune",
            subcategory="optimisation",
            figure="Fig. 7 Pareto front",
        ),
    params:
        section=VINE,
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/vine_prune/vine_optimisation.log",
    benchmark:
        f"{RESULTS}/benchmarks/vine_prune/vine_optimisation.tsv"
    conda:
        ENV
    script:
        "../scripts/vine_prune_optimisation.py"


rule vine_evaluation:
    input:
        arm=arm_file_relpath(VINE["arm"]),
    output:
        result=f"{VINE_DIR}/evaluation.json",
        cut_points=f"{VINE_DIR}/cut_points.csv",
        figure=figure(
            f"{VINE_DIR}/workspace.png",
            "vine_prune_workspace.rst",
            category="vine_prune",
            subcategory="evaluation",
            figure="Fig. 9-10 workspace and cut-points",
        ),
    params:
        section=VINE,
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/vine_prune/vine_evaluation.log",
    benchmark:
        f"{RESULTS}/benchmarks/vine_prune/vine_evaluation.tsv"
    conda:
        ENV
    threads: 4  # the IK engine's OpenMP threads ($OMP_NUM_THREADS); at most --cores locally
    script:
        "../scripts/vine_prune_evaluation.py"


rule vine_readings_evaluation:
    input:
        arm=arm_file_relpath(VINE["arm"]),
    output:
        result=f"{VINE_DIR}/readings_evaluation.json",
        arms=directory(f"{VINE_DIR}/reading_arms"),
    params:
        section=VINE,
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/vine_prune/vine_readings_evaluation.log",
    benchmark:
        f"{RESULTS}/benchmarks/vine_prune/vine_readings_evaluation.tsv"
    conda:
        ENV
    threads: 4  # the IK engine's OpenMP threads ($OMP_NUM_THREADS); at most --cores locally
    script:
        "../scripts/vine_prune_readings_evaluation.py"


rule vine_summary:
    input:
        readings_evaluation=f"{VINE_DIR}/readings_evaluation.json",
        indices=f"{VINE_DIR}/indices.json",
        optimisation=f"{VINE_DIR}/optimisation.json",
        evaluation=f"{VINE_DIR}/evaluation.json",
        planning=f"{VINE_DIR}/planning.json",
    output:
        summary=f"{VINE_DIR}/summary.json",
    params:
        section=VINE,
        seed=config["seed"],
        run_name=config["run_name"],
    log:
        f"{RESULTS}/logs/vine_prune/vine_summary.log",
    benchmark:
        f"{RESULTS}/benchmarks/vine_prune/vine_summary.tsv"
    conda:
        ENV
    script:
        "../scripts/vine_prune_summary.py"


if "vine_prune" in STUDIES:
    TARGETS += [f"{VINE_DIR}/summary.json"]


rule vine_planning:
    priority: PRIORITY["vine_planning"]
    input:
        arm=arm_file_relpath(VINE["arm"]),
    output:
        result=f"{VINE_DIR}/planning.json",
        # solved joint-space paths per query (schema in pipeline/vine_prune/planning.py)
        paths=f"{VINE_DIR}/planning_paths.json",
        queries=f"{VINE_DIR}/planning_queries.csv",
        table=figure(
            f"{VINE_DIR}/planning_table.csv",
            "vine_prune_planning_table.rst",
            category="vine_prune",
            subcategory="planning",
            figure="Figs. 14-16 planner table",
        ),
        figure=figure(
            f"{VINE_DIR}/planning.png",
            "vine_prune_planning.rst",
            category="vine_prune",
            subcategory="planning",
            figure="Figs. 14-16 planner comparison",
        ),
    params:
        section=VINE,
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/vine_prune/vine_planning.log",
    benchmark:
        f"{RESULTS}/benchmarks/vine_prune/vine_planning.tsv"
    conda:
        ENV
    script:
        "../scripts/vine_prune_planning.py"


# The OMPL paths of Test 1 time-parameterised for the FMU check (fmu_check.manifests). The
# manifest is the only declared output: a side whose first segment the planner did not solve
# has no trajectory table, so the tables beside it are listed by the manifest, not here.
rule vine_motions:
    input:
        arm=arm_file_relpath(VINE["arm"]),
        planning=f"{VINE_DIR}/planning.json",
        paths=f"{VINE_DIR}/planning_paths.json",
    output:
        manifest=f"{VINE_DIR}/motions/manifest.json",
    params:
        section=VINE,
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/vine_prune/vine_motions.log",
    benchmark:
        f"{RESULTS}/benchmarks/vine_prune/vine_motions.tsv"
    conda:
        ENV
    script:
        "../scripts/vine_prune_motions.py"
