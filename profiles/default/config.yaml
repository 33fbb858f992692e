# Workflow profile: threads and resources per rule, the same on every site. Snakemake
# loads profiles/default/ automatically (before any --profile, which may override it),
# so profiles/local, profiles/slurm and profiles/generic hold only how jobs are run.
# Locally, threads are capped at --cores and the resources only inform the scheduler.
default-resources:
  mem_mb: 1000            # every rule without its own entry peaked below 600 MB on the full run
  runtime: 10             # minutes; every such rule took under 10 s on the full run

# Threads of the rules calling the IK engine (OpenMP; Snakemake sets $OMP_NUM_THREADS to
# them, a cluster job asks for them as CPUs). The same as the rule files' `threads:`,
# written out as the place to raise them for bigger nodes; locally (bin/run) they are capped at
# half of --cores, at least 1, but ik_engine's (pipeline/workflow/threads.py).
set-threads:
  ik_engine: 4             # ik_benchmark's baselines are single-threaded (1, the rule's)
  apple_ik_check: 2
  vine_evaluation: 4
  vine_readings_evaluation: 4
  tomato_harvest_optimise: 2
  tomato_harvest_compare: 2
  tomato_harvest_validate: 2
  baselines_tomato_harvest: 2
  codesign_optimise: 2

# Measured on the full config (2 cores): seconds and max_rss in MB of
# results/benchmarks/**/<rule>.tsv; requests are about 2x memory (>= 1000 MB) and
# >= 5x time (>= 10 min). Scale them with the sizes of a larger sweep.
set-resources:
  ik_benchmark:             # 107 s, 177 MB (PSO Table 3 dominates; one thread; the engine: ik_engine)
    mem_mb: 1000
    runtime: 30
  tomato_prune_posture:     # 50 s, 585 MB
    mem_mb: 2000
    runtime: 15
  tomato_prune_reach:       # 31 s, 397 MB
    mem_mb: 1000
    runtime: 10
  tomato_prune_casadi:      # not yet run at full scale: 2.6 IPOPT solves per form x 210,000 forms at
    mem_mb: 2000            # 1.7-5 ms each (benchmarks/tomato_prune.py, shared machine): 15-45 min
    runtime: 180
  tomato_prune_sensitivity: # not yet run at full scale: 18 readings x 300 cut points, ~20 s each
    mem_mb: 1000
    runtime: 60
  apple_workspace:          # 25 s, 345 MB
    mem_mb: 1000
    runtime: 10
  vine_indices:             # 27 s, 232 MB before the readings (issue 13); with them about 5x (estimate)
    mem_mb: 1000
    runtime: 20
  vine_optimisation:        # 14 s, 276 MB before the readings; one NSGA-II run per reading more (estimate)
    mem_mb: 1000
    runtime: 15
  tomato_harvest_optimise:  # 161 s, 227 MB (NSGA-II 300 x 10, 4.8 M posture-free solves)
    mem_mb: 1000
    runtime: 30
  codesign_optimise:        # not yet run at full scale: tomato case <= 300 x 20 designs at ~80/s warm
    mem_mb: 1000            # (benchmarks/codesign.py) ~ 75 s; sweet_pepper <= 60 x 60 designs ~ 30 s
    runtime: 30
