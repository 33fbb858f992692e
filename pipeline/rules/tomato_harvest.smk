# Study tomato_harvest (Peng et al., Plants 2024, 13, 3211): task-space sampling,
# posture-free picking reachability, NSGA-II over d1, d3, d5, d7, validation of Section 3.

from pipeline.tomato_harvest.settings import settings as tomato_settings

TOMATO = config["tomato_harvest"]
TOMATO_DIR = f"{RESULTS}/tomato_harvest"
tomato_settings(TOMATO)  # cross-field checks (ordered ranges, bands) before any job runs

# Jobs of a few seconds run in the main Snakemake process, not as cluster jobs.
localrules:
    tomato_harvest_task_space, tomato_harvest_summary,


rule tomato_harvest_task_space:
    priority: PRIORITY["tomato_harvest_task_space"]
    input:
        arm=arm_file_relpath(TOMATO["arm"]),
    output:
        poses=f"{TOMATO_DIR}/poses.parquet",
        result=f"{TOMATO_DIR}/task_space.json",
        bunch_fig=figure(
            f"{TOMATO_DIR}/bunch.png",
            "tomato_harvest_bunch.rst",
            category="tomato_harvest",
            subcategory="task space",
            figure="Fig. 6 picking tasks of one bunch",
        ),
    params:
        section=TOMATO,
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/tomato_harvest/tomato_harvest_task_space.log",
    benchmark:
        f"{RESULTS}/benchmarks/tomato_harvest/tomato_harvest_task_space.tsv"
    conda:
        ENV
    script:
        "../scripts/tomato_harvest_task_space.py"


rule tomato_harvest_optimise:
    priority: PRIORITY["tomato_harvest_optimise"]
    input:
        arm=arm_file_relpath(TOMATO["arm"]),
        poses=f"{TOMATO_DIR}/poses.parquet",
    output:
        result=f"{TOMATO_DIR}/optimum.json",
        front=f"{TOMATO_DIR}/pareto_front.csv",
        evaluated=f"{TOMATO_DIR}/evaluated.csv",
        history=f"{TOMATO_DIR}/nsga2_history.csv",
        pareto_fig=figure(
            f"{TOMATO_DIR}/pareto.png",
            "tomato_harvest_pareto.rst",
            category="tomato_harvest",
            subcategory="optimisation",
            figure="NSGA-II Pareto front",
        ),
    params:
        section=TOMATO,
        seed=config["seed"],
    threads: 2
    log:
        f"{RESULTS}/logs/tomato_harvest/tomato_harvest_optimise.log",
    benchmark:
        f"{RESULTS}/benchmarks/tomato_harvest/tomato_harvest_optimise.tsv"
    conda:
        ENV
    script:
        "../scripts/tomato_harvest_optimise.py"


rule tomato_harvest_compare:
    priority: PRIORITY["tomato_harvest_compare"]
    input:
        arm=arm_file_relpath(TOMATO["arm"]),
        poses=f"{TOMATO_DIR}/poses.parquet",
        optimum=f"{TOMATO_DIR}/optimum.json",
    output:
        result=f"{TOMATO_DIR}/compare.json",
    params:
        section=TOMATO,
        seed=config["seed"],
    threads: 2
    log:
        f"{RESULTS}/logs/tomato_harvest/tomato_harvest_compare.log",
    benchmark:
        f"{RESULTS}/benchmarks/tomato_harvest/tomato_harvest_compare.tsv"
    conda:
        ENV
    script:
        "../scripts/tomato_harvest_compare.py"


rule tomato_harvest_validate:
    priority: PRIORITY["tomato_harvest_validate"]
    input:
        arm=arm_file_relpath(TOMATO["arm"]),
        poses=f"{TOMATO_DIR}/poses.parquet",
        optimum=f"{TOMATO_DIR}/optimum.json",
        compare=f"{TOMATO_DIR}/compare.json",
    output:
        result=f"{TOMATO_DIR}/validation.json",
        sweeps=f"{TOMATO_DIR}/sweeps.csv",
        spheres=f"{TOMATO_DIR}/spheres.csv",
        traversal=f"{TOMATO_DIR}/traversal.csv",
        comparison_fig=figure(
            f"{TOMATO_DIR}/comparison.png",
            "tomato_harvest_comparison.rst",
            category="tomato_harvest",
            subcategory="validation",
            figure="Table 4 reachability and sigma of three designs",
        ),
        sweeps_fig=figure(
            f"{TOMATO_DIR}/sweeps.png",
            "tomato_harvest_sweeps.rst",
            category="tomato_harvest",
            subcategory="validation",
            figure="Fig. 7 single-parameter sweeps",
        ),
        spheres_fig=figure(
            f"{TOMATO_DIR}/spheres.png",
            "tomato_harvest_spheres.rst",
            category="tomato_harvest",
            subcategory="validation",
            figure="Fig. 8 reachability at 12 points",
        ),
        traversal_fig=figure(
            f"{TOMATO_DIR}/traversal.png",
            "tomato_harvest_traversal.rst",
            category="tomato_harvest",
            subcategory="validation",
            figure="Fig. 9 workspace traversal",
        ),
    params:
        section=TOMATO,
        seed=config["seed"],
    threads: 2
    log:
        f"{RESULTS}/logs/tomato_harvest/tomato_harvest_validate.log",
    benchmark:
        f"{RESULTS}/benchmarks/tomato_harvest/tomato_harvest_validate.tsv"
    conda:
        ENV
    script:
        "../scripts/tomato_harvest_validate.py"


rule tomato_harvest_summary:
    input:
        task=f"{TOMATO_DIR}/task_space.json",
        optimum=f"{TOMATO_DIR}/optimum.json",
        front=f"{TOMATO_DIR}/pareto_front.csv",
        compare=f"{TOMATO_DIR}/compare.json",
        validation=f"{TOMATO_DIR}/validation.json",
        motions=f"{TOMATO_DIR}/motions/manifest.json",  # its collision rows
    output:
        summary=f"{TOMATO_DIR}/summary.json",
    params:
        section=TOMATO,
        seed=config["seed"],
        run_name=config["run_name"],
    log:
        f"{RESULTS}/logs/tomato_harvest/tomato_harvest_summary.log",
    benchmark:
        f"{RESULTS}/benchmarks/tomato_harvest/tomato_harvest_summary.tsv"
    conda:
        ENV
    script:
        "../scripts/tomato_harvest_summary.py"


if "tomato_harvest" in STUDIES:
    TARGETS += [f"{TOMATO_DIR}/summary.json"]


# Motions of the chosen design through a seeded sample of bunches, for the FMU check
# (fmu_check.manifests).
TOMATO_MOTIONS = [f"{TOMATO_DIR}/motions/bunch_{k}.csv" for k in range(TOMATO["motions"]["n_bunches"])]


rule tomato_harvest_motions:
    input:
        arm=arm_file_relpath(TOMATO["arm"]),
        poses=f"{TOMATO_DIR}/poses.parquet",
        optimum=f"{TOMATO_DIR}/optimum.json",
    output:
        manifest=f"{TOMATO_DIR}/motions/manifest.json",
        tables=TOMATO_MOTIONS,
    params:
        section=TOMATO,
        seed=config["seed"],
    threads: 1  # one target per IK call: OpenMP threads would only add overhead
    log:
        f"{RESULTS}/logs/tomato_harvest/tomato_harvest_motions.log",
    benchmark:
        f"{RESULTS}/benchmarks/tomato_harvest/tomato_harvest_motions.tsv"
    conda:
        ENV
    script:
        "../scripts/tomato_harvest_motions.py"
