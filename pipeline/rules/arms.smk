# Arm models: FK spot checks against the independent numpy DH product, arm figures.


# Jobs of a few seconds run in the main Snakemake process, not as cluster jobs
# (profiles/: cluster resources; Snakemake has no profile key for this).
localrules:
    fk_check,
    urdf_export,
    design_urdf,
    codesign_urdf,


rule fk_check:
    input:
        arm=lambda w: arm_file_relpath(w.arm),
    output:
        check=f"{RESULTS}/arms/{{arm}}/fk_check.json",
        figure=figure(
            f"{RESULTS}/arms/{{arm}}/arm.png",
            "arm_figure.rst",
            category="arms",
            subcategory="kinematics",
            arm="{arm}",
            figure="zero and random posture",
        ),
    params:
        n_random=config["fk_check"]["n_random"],
        tolerance_m=config["fk_check"]["tolerance_m"],
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/fk_check/{{arm}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/fk_check/{{arm}}.tsv"
    conda:
        ENV
    script:
        "../scripts/fk_check.py"


if "arms" in STUDIES:
    TARGETS += expand(f"{RESULTS}/arms/{{arm}}/fk_check.json", arm=config["arms"])
FIGURE_VALUES["arm"] = config["arms"]


rule urdf_export:
    input:
        arm=lambda w: arm_file_relpath(w.arm),
        # a URDF shipped beside the arm file (casadi_models/arms/<arm>.urdf) is compared too
        shipped=lambda w: [u for u in [str(Path(arm_file_relpath(w.arm)).with_suffix(".urdf"))] if Path(u).exists()],
    output:
        urdf=f"{RESULTS}/arms/{{arm}}/{{arm}}.urdf",
        check=f"{RESULTS}/arms/{{arm}}/urdf_check.json",
    params:
        n_random=config["urdf_check"]["n_random"],
        tolerance_m=config["urdf_check"]["tolerance_m"],
        torque_tolerance_rel=config["urdf_check"]["torque_tolerance_rel"],
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/urdf_export/{{arm}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/urdf_export/{{arm}}.tsv"
    conda:
        ENV
    script:
        "../scripts/urdf_export.py"


# The chosen design of a study as URDF: its design file (an input) gives the design variables.
DESIGN_FILES = {"tomato_harvest": "optimum.json", "tomato_prune": "optimise.json"}


rule design_urdf:
    input:
        arm=lambda w: arm_file_relpath(config[w.study]["arm"]),
        design=lambda w: f"{RESULTS}/{w.study}/{DESIGN_FILES[w.study]}",
    output:
        urdf=f"{RESULTS}/arms/designs/{{study}}.urdf",
        check=f"{RESULTS}/arms/designs/{{study}}_urdf_check.json",
    wildcard_constraints:
        study="|".join(DESIGN_FILES),
    params:
        n_random=config["urdf_check"]["n_random"],
        tolerance_m=config["urdf_check"]["tolerance_m"],
        torque_tolerance_rel=config["urdf_check"]["torque_tolerance_rel"],
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/design_urdf/{{study}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/design_urdf/{{study}}.tsv"
    conda:
        ENV
    script:
        "../scripts/urdf_export.py"


# The chosen design of every codesign case (its optimum.json ``chosen`` row, design variables in mm).
CODESIGN_ARMS = {c["name"]: c["arm"] for c in config.get("codesign", {}).get("cases", [])}


rule codesign_urdf:
    input:
        arm=lambda w: arm_file_relpath(CODESIGN_ARMS[w.case]),
        design=f"{RESULTS}/codesign/{{case}}/optimum.json",
    output:
        urdf=f"{RESULTS}/arms/designs/codesign_{{case}}.urdf",
        check=f"{RESULTS}/arms/designs/codesign_{{case}}_urdf_check.json",
    params:
        n_random=config["urdf_check"]["n_random"],
        tolerance_m=config["urdf_check"]["tolerance_m"],
        torque_tolerance_rel=config["urdf_check"]["torque_tolerance_rel"],
        seed=config["seed"],
        study="codesign",
    log:
        f"{RESULTS}/logs/codesign_urdf/{{case}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/codesign_urdf/{{case}}.tsv"
    conda:
        ENV
    script:
        "../scripts/urdf_export.py"


if "arms" in STUDIES:
    TARGETS += expand(f"{RESULTS}/arms/{{arm}}/{{arm}}.urdf", arm=config["arms"])
# The chosen designs' URDFs belong to their study (a codesign case's to the case).
if "codesign" in STUDIES:
    TARGETS += expand(f"{RESULTS}/arms/designs/codesign_{{case}}.urdf", case=list(CODESIGN_ARMS))
TARGETS += expand(f"{RESULTS}/arms/designs/{{study}}.urdf", study=[s for s in config["urdf_check"]["designs"] if s in STUDIES])
