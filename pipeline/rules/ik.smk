# Batched IK engine: benchmark against seed 000's PSO, per-pose IPOPT and roboticstoolbox,
# and the reproduction of seed 000's Table 3.


rule ik_benchmark:
    input:
        arms=[arm_file_relpath(a) for a in config["ik"]["arms"]],
    output:
        csv=figure(
            "results/ik/benchmark.csv",
            "ik_benchmark.rst",
            category="ik",
            subcategory="benchmark",
            figure="IK methods on the same reachable targets (table)",
        ),
        json="results/ik/benchmark.json",
        table3="results/ik/table3.csv",
        figure=figure(
            "results/ik/table3.png",
            "ik_table3.rst",
            category="ik",
            subcategory="benchmark",
            figure="PSO time and fitness against iterations (seed 000, Table 3)",
        ),
        summary="results/ik/summary.json",
    params:
        ik=config["ik"],
        seed=config["seed"],
        config_name=config["run_name"],
    log:
        "results/logs/ik/benchmark.log",
    benchmark:
        "results/benchmarks/ik/benchmark.tsv"
    conda:
        ENV
    threads: 4  # not workflow.cores: a cluster run has no total number of cores
    script:
        "../scripts/ik_benchmark.py"


TARGETS += ["results/ik/summary.json", "results/ik/table3.png"]
