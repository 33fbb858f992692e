# Batched IK engine: benchmark against Peng et al.'s PSO, per-pose IPOPT and roboticstoolbox,
# and the reproduction of Peng et al.'s Table 3.


rule ik_benchmark:
    input:
        arms=[arm_file_relpath(a) for a in config["ik"]["arms"]],
    output:
        csv=figure(
            f"{RESULTS}/ik/benchmark.csv",
            "ik_benchmark.rst",
            category="ik",
            subcategory="benchmark",
            figure="IK methods on the same reachable targets (table)",
        ),
        json=f"{RESULTS}/ik/benchmark.json",
        table3=f"{RESULTS}/ik/table3.csv",
        table3_path=f"{RESULTS}/ik/table3_path.csv",
        figure=figure(
            f"{RESULTS}/ik/table3.png",
            "ik_table3.rst",
            category="ik",
            subcategory="benchmark",
            figure="PSO time and fitness against iterations (Table 3)",
        ),
        summary=f"{RESULTS}/ik/summary.json",
    params:
        ik=config["ik"],
        seed=config["seed"],
        config_name=config["run_name"],
    log:
        f"{RESULTS}/logs/ik/benchmark.log",
    benchmark:
        f"{RESULTS}/benchmarks/ik/benchmark.tsv"
    conda:
        ENV
    threads: 4  # not workflow.cores: a cluster run has no total number of cores
    script:
        "../scripts/ik_benchmark.py"


if "ik" in STUDIES:
    TARGETS += [f"{RESULTS}/ik/summary.json", f"{RESULTS}/ik/table3.png"]
