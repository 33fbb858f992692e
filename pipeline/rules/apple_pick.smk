# Study apple_pick (Guo et al., INMATEH 71, 2023): closed-form IK, Monte Carlo
# and dexterous workspace, orchard picking plans as jtraj quintics, trajectory checks.
# The trajectories and their manifest are the input of the FMU check.

from pipeline.apple_pick.study import TRAJECTORIES as APPLE_TRAJECTORIES

APPLE = config["apple_pick"]
APPLE_DIR = f"{RESULTS}/apple_pick"
APPLE_TABLES = [f"{APPLE_DIR}/trajectories/{f}" for f, _ in APPLE_TRAJECTORIES.values()]


# Jobs of a few seconds run in the main Snakemake process, not as cluster jobs
# (profiles/: cluster resources; Snakemake has no profile key for this).
localrules:
    apple_checks, apple_summary,


rule apple_workspace:
    priority: PRIORITY["apple_workspace"]
    input:
        arm=arm_file_relpath(APPLE["arm"]),
    output:
        result=f"{APPLE_DIR}/workspace.json",
        extents=f"{APPLE_DIR}/workspace_extents.csv",
        workspace_fig=figure(
            f"{APPLE_DIR}/workspace.png",
            "apple_workspace.rst",
            category="apple_pick",
            subcategory="workspace",
            figure="Fig. 5 reachable workspace",
        ),
        extents_fig=figure(
            f"{APPLE_DIR}/workspace_extents.png",
            "apple_workspace_extents.rst",
            category="apple_pick",
            subcategory="workspace",
            figure="workspace extents vs paper",
        ),
        dexterous_fig=figure(
            f"{APPLE_DIR}/dexterous.png",
            "apple_dexterous.rst",
            category="apple_pick",
            subcategory="workspace",
            figure="Fig. 6 dexterous workspace",
        ),
    params:
        section=APPLE,
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/apple_pick/apple_workspace.log",
    benchmark:
        f"{RESULTS}/benchmarks/apple_pick/apple_workspace.tsv"
    conda:
        ENV
    script:
        "../scripts/apple_workspace.py"


rule apple_ik_check:
    input:
        arm=arm_file_relpath(APPLE["arm"]),
    output:
        result=f"{APPLE_DIR}/ik_check.json",
        branches_fig=figure(
            f"{APPLE_DIR}/ik_branches.png",
            "apple_ik_branches.rst",
            category="apple_pick",
            subcategory="kinematics",
            figure="closed-form IK branches",
        ),
        check_fig=figure(
            f"{APPLE_DIR}/ik_check.png",
            "apple_ik_check.rst",
            category="apple_pick",
            subcategory="checks",
            figure="IK round trips and numeric cross-check",
        ),
    params:
        section=APPLE,
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/apple_pick/apple_ik_check.log",
    benchmark:
        f"{RESULTS}/benchmarks/apple_pick/apple_ik_check.tsv"
    conda:
        ENV
    threads: 2  # the IK engine's OpenMP threads ($OMP_NUM_THREADS); at most --cores locally
    script:
        "../scripts/apple_ik_check.py"


rule apple_trajectories:
    input:
        arm=arm_file_relpath(APPLE["arm"]),
    output:
        manifest=f"{APPLE_DIR}/trajectories/manifest.json",
        tables=APPLE_TABLES,
        segment_fig=figure(
            f"{APPLE_DIR}/segment.png",
            "apple_segment.rst",
            category="apple_pick",
            subcategory="trajectories",
            figure="Fig. 8 one quintic segment",
        ),
        two_apple_fig=figure(
            f"{APPLE_DIR}/two_apple.png",
            "apple_two_apple.rst",
            category="apple_pick",
            subcategory="trajectories",
            figure="Fig. 9 two-apple sequence",
        ),
        orchard_fig=figure(
            f"{APPLE_DIR}/orchard.png",
            "apple_orchard.rst",
            category="apple_pick",
            subcategory="trajectories",
            figure="N-apple orchard sequence",
        ),
    params:
        section=APPLE,
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/apple_pick/apple_trajectories.log",
    benchmark:
        f"{RESULTS}/benchmarks/apple_pick/apple_trajectories.tsv"
    conda:
        ENV
    script:
        "../scripts/apple_trajectories.py"


rule apple_checks:
    input:
        manifest=f"{APPLE_DIR}/trajectories/manifest.json",
        tables=APPLE_TABLES,
    output:
        result=f"{APPLE_DIR}/checks.json",
        violations=f"{APPLE_DIR}/violations.csv",
        checks_fig=figure(
            f"{APPLE_DIR}/checks.png",
            "apple_checks.rst",
            category="apple_pick",
            subcategory="checks",
            figure="trajectory checks",
        ),
    params:
        section=APPLE,
    log:
        f"{RESULTS}/logs/apple_pick/apple_checks.log",
    benchmark:
        f"{RESULTS}/benchmarks/apple_pick/apple_checks.tsv"
    conda:
        ENV
    script:
        "../scripts/apple_checks.py"


rule apple_summary:
    input:
        workspace=f"{APPLE_DIR}/workspace.json",
        ik=f"{APPLE_DIR}/ik_check.json",
        manifest=f"{APPLE_DIR}/trajectories/manifest.json",
        checks=f"{APPLE_DIR}/checks.json",
        violations=f"{APPLE_DIR}/violations.csv",
    output:
        summary=f"{APPLE_DIR}/summary.json",
    params:
        section=APPLE,
        seed=config["seed"],
        run_name=config["run_name"],
    log:
        f"{RESULTS}/logs/apple_pick/apple_summary.log",
    benchmark:
        f"{RESULTS}/benchmarks/apple_pick/apple_summary.tsv"
    conda:
        ENV
    script:
        "../scripts/apple_summary.py"


if "apple_pick" in STUDIES:
    TARGETS += [f"{APPLE_DIR}/summary.json", f"{APPLE_DIR}/trajectories/manifest.json"]
