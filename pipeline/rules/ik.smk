# Batched IK engine (rule ik_engine): benchmark (rule ik_benchmark) against Peng et al.'s PSO, per-pose IPOPT and roboticstoolbox,
# and the reproduction of Peng et al.'s Table 3.


# The engine's all-cores rate is timed in a job of its own that holds every core (under a
# second of work); the single-threaded baselines (PSO, IPOPT, roboticstoolbox, Table 3: about
# 100 s of a full run) and the engine's one-thread rate, timed beside them, hold one core.
rule ik_engine:
    priority: PRIORITY["ik_engine"]
    input:
        arms=[arm_file_relpath(a) for a in config["ik"]["arms"]],
    output:
        json=f"{RESULTS}/ik/engine.json",
    params:
        ik=config["ik"],
        seed=config["seed"],
    log:
        f"{RESULTS}/logs/ik/engine.log",
    benchmark:
        f"{RESULTS}/benchmarks/ik/engine.tsv"
    conda:
        ENV
    threads: 4  # not workflow.cores: a cluster run has no total number of cores
    script:
        "../scripts/ik_engine.py"


rule ik_benchmark:
    priority: PRIORITY["ik_benchmark"]
    input:
        arms=[arm_file_relpath(a) for a in config["ik"]["arms"]],
        engine=f"{RESULTS}/ik/engine.json",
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
    threads: 1  # the baselines are single-threaded; the engine was timed in ik_engine
    script:
        "../scripts/ik_benchmark.py"


if "ik" in STUDIES:
    TARGETS += [f"{RESULTS}/ik/summary.json", f"{RESULTS}/ik/table3.png"]
