# Tiny configuration for CI: the whole DAG, small sizes. Merged over config.yaml.
run_name: smoke
fk_check:
  n_random: 20
urdf_check:
  n_random: 10
ik:
  n_targets: 50
  pso_targets: 3
  ipopt_targets: 10
  rtb_targets: 50
  repeats: 2
  table3_poses: 2
  table3_iterations: [50, 100, 200, 500]
  table3_path:
    steps: 4
fmu_check:
  verify:
    n_fk: 10
  dynamics:
    verify:
      n_static: 4
      energy_duration_s: 1.0
apple_pick:
  workspace:
    n_samples: 20000
    n_samples_hypothesis: 5000
    plot_points: 5000
  dexterous:
    grid_step_m: 0.1
  orchard:
    n_apples: 8
  ik_check:
    n_poses: 500
    n_numeric: 40
tomato_prune:
  task_space:
    n_points: 40
  posture:
    d1_step_mm: 4.0
    d4_step_mm: 2.0
    golden_iterations: 20
  baseline:
    n_forms: 10
  casadi:
    nlp_points: 10
    ipopt_points: 2
    minimax_forms: 300
  sensitivity:
    n_points: 12
    d1_step_mm: 5.0
    d4_step_mm: 5.0
    paper_solver_forms: 4
  motions:
    n_trajectories: 1
    branches_per_trajectory: 3
vine_prune:
  indices:
    nodes_per_interval: 8
    n_monte_carlo: 20000
    fit_grid: 4
    n_ratios: 41
  optimisation:
    n_feasible: 20000
    pop_size: 40
    n_gen: 20
    plot_points: 20000
  evaluation:
    n_workspace: 20000
    plot_points: 5000
    n_vines: 10
    ik_restarts: 10
  planning:
    cut_points:
      left: {trunk: 1, head: 1, cane: 0}
      right: {trunk: 0, head: 0, cane: 1}
    test1_runs: 1
    max_checks: 2000
    max_samples: 2000
    time_limit_s: 10
tomato_harvest:
  task_space:
    n_models: 10
  nsga2:
    pop_size: 12
    n_gen: 3
  validation:
    sweep_points: 4
    sphere_vectors: 300
    traversal_step_mm: 200
  motions:
    n_bunches: 2
    picks_per_bunch: 2
baselines:
  tomato_harvest:
    base_search:
      n_candidates: 2
      n_poses: 40
  apple_pick:
    extra_apples: 20
    ik_restarts: 5
  vine_prune:
    n_monte_carlo: 5000
codesign:
  cases:
    - name: tomato_harvest
      arm: tomato7
      task: config/tasks/tomato_harvest.yaml
      task_sizes: {peduncles: {n_models: 10}}   # = smoke tomato_harvest.task_space.n_models
      seed_namespace: [tomato_harvest]
      reach:
        prefilter: {kind: spherical_wrist, shoulder: d1, upper: d3, fore: d5, tool: d7, elbow_joint: 4}
      objectives: [sigma, total_length]
      choice: {weights: [0.7, 0.3]}
      optimiser: {pop_size: 12, n_gen: 3}       # = smoke tomato_harvest.nsga2
      reference_designs_mm:
        paper_optimum: {d1: 122.3, d3: 363.3, d5: 600.0, d7: 287.0}
      motion: {n_targets: 2}
    - name: sweet_pepper
      arm: tomato7
      task: config/tasks/sweet_pepper.yaml
      task_sizes: {fruits: {n_plants: 2, per_plant: 10}}
      reach: {warm_start: true}
      objectives: [unreachability, total_length, manipulability]
      choice: {weights: [0.6, 0.3, 0.1]}
      constraints: [{name: torque_feasible, value: 1.0}]
      optimiser: {pop_size: 8, n_gen: 4, beta: 1.0e-6, patience: 2}
      motion: {n_targets: 2, torque_limits: {use: true, margin: 0.8, which: peak}}
  # A 2 x 2 design sweep (docs/usage.md, Design sweeps): the sweet-pepper case's mount height and
  # plant spacing, four cases of a tiny NSGA-II, compared in results/smoke/codesign/sweeps/pepper_mount/.
  sweeps:
    - name: pepper_mount
      description: How the chosen design moves with the trolley's base height and the plant spacing
      base:
        arm: tomato7
        task: config/tasks/sweet_pepper.yaml
        task_sizes: {fruits: {n_plants: 2, per_plant: 3}}
        objectives: [unreachability, total_length]
        choice: {weights: [0.7, 0.3]}
        optimiser: {pop_size: 6, n_gen: 2}
        motion: {n_targets: 1}
      axes:
        - {field: "task.mount.base_xyz[2]", label: z, values: [800, 1000]}
        - {field: "task.target_sets[0].generator.spacing", label: spacing, values: [300, 450]}
