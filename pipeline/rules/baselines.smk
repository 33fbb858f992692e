# Study baselines (beyond the papers): commercial arms (UR5e, KUKA LBR iiwa 14, Franka Panda)
# on the task sets of tomato_harvest, apple_pick and vine_prune, beside the papers' arms.

BASE = config["baselines"]
BASE_DIR = f"{RESULTS}/baselines"
# Jobs of a few seconds run in the main Snakemake process, not as cluster jobs.
localrules:
    baselines_summary,


BASE_ARMS = {task: [arm_file_relpath(a) for a in BASE[task]["arms"]] for task in ("tomato_harvest", "apple_pick", "vine_prune")}
# The arm files with the task's end-effector that the study writes, named after the file
# (<arm>_tool<mm>mm.yaml, pipeline.baselines.study.mounted_arms).
MOUNTED_ARMS = {
    task: [f"{BASE_DIR}/arms/{task}/{a}_tool{round(BASE[task]['end_effector_mm'] * 1e-3 * 1e3)}mm.yaml"
           for a in BASE[task]["arms"]]
    for task in ("tomato_harvest", "apple_pick", "vine_prune")
}


rule baselines_tomato_harvest:
    input:
        arms=BASE_ARMS["tomato_harvest"],
        poses=f"{RESULTS}/tomato_harvest/poses.parquet",
        optimum=f"{RESULTS}/tomato_harvest/optimum.json",
    output:
        result=f"{BASE_DIR}/tomato_harvest.json",
        arms=MOUNTED_ARMS["tomato_harvest"],
        figure=figure(
            f"{BASE_DIR}/tomato_harvest.png",
            "baselines_tomato_harvest.rst",
            category="baselines",
            subcategory="tomato_harvest",
            figure="commercial 7R arms on the tomato picking poses",
        ),
    params:
        section=BASE["tomato_harvest"],
        study=config["tomato_harvest"],
        seed=config["seed"],
    threads: 2
    log:
        f"{RESULTS}/logs/baselines/baselines_tomato_harvest.log",
    benchmark:
        f"{RESULTS}/benchmarks/baselines/baselines_tomato_harvest.tsv"
    conda:
        ENV
    script:
        "../scripts/baselines_tomato_harvest.py"


rule baselines_apple_pick:
    input:
        arms=BASE_ARMS["apple_pick"],
        # the study's scene: the same canopy and apples are redrawn from the same seed and keys
        manifest=f"{RESULTS}/apple_pick/trajectories/manifest.json",
    output:
        result=f"{BASE_DIR}/apple_pick.json",
        arms=MOUNTED_ARMS["apple_pick"],
        figure=figure(
            f"{BASE_DIR}/apple_pick.png",
            "baselines_apple_pick.rst",
            category="baselines",
            subcategory="apple_pick",
            figure="commercial 6R arm on the orchard apples",
        ),
    params:
        section=BASE["apple_pick"],
        study=config["apple_pick"],
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/baselines/baselines_apple_pick.log",
    benchmark:
        f"{RESULTS}/benchmarks/baselines/baselines_apple_pick.tsv"
    conda:
        ENV
    script:
        "../scripts/baselines_apple_pick.py"


rule baselines_vine_prune:
    input:
        arms=BASE_ARMS["vine_prune"],
        cut_points=f"{RESULTS}/vine_prune/cut_points.csv",
    output:
        result=f"{BASE_DIR}/vine_prune.json",
        arms=MOUNTED_ARMS["vine_prune"],
        figure=figure(
            f"{BASE_DIR}/vine_prune.png",
            "baselines_vine_prune.rst",
            category="baselines",
            subcategory="vine_prune",
            figure="commercial 7R arms on the vine cut-points",
        ),
    params:
        section=BASE["vine_prune"],
        study=config["vine_prune"],
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/baselines/baselines_vine_prune.log",
    benchmark:
        f"{RESULTS}/benchmarks/baselines/baselines_vine_prune.tsv"
    conda:
        ENV
    script:
        "../scripts/baselines_vine_prune.py"


rule baselines_summary:
    input:
        tomato_harvest=f"{BASE_DIR}/tomato_harvest.json",
        apple_pick=f"{BASE_DIR}/apple_pick.json",
        vine_prune=f"{BASE_DIR}/vine_prune.json",
    output:
        summary=f"{BASE_DIR}/summary.json",
        table=figure(
            f"{BASE_DIR}/comparison.csv",
            "baselines_comparison.rst",
            category="baselines",
            subcategory="comparison",
            figure="comparison table",
        ),
    params:
        section=BASE,
        seed=config["seed"],
        run_name=config["run_name"],
    log:
        f"{RESULTS}/logs/baselines/baselines_summary.log",
    benchmark:
        f"{RESULTS}/benchmarks/baselines/baselines_summary.tsv"
    conda:
        ENV
    script:
        "../scripts/baselines_summary.py"


if "baselines" in STUDIES:
    TARGETS += [f"{BASE_DIR}/summary.json"]
