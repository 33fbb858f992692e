# A quarter of the paper-scale sizes (config.yaml): the cost estimate's second calibration run
# (pipeline/core/cost.py, `python -m pipeline.core.cost calibrate`). Between smoke and full, so
# that each rule's CPU time is known at two sizes and the full run's is a prediction.
run_name: quarter
ik:
  n_targets: 250
  pso_targets: 250
  ipopt_targets: 250
  rtb_targets: 250
  table3_poses: 2
  table3_path:
    steps: 30
apple_pick:
  workspace:
    n_samples: 75000
    n_samples_hypothesis: 75000
  dexterous:
    grid_step_m: 0.08
  orchard:
    n_apples: 10
  ik_check:
    n_poses: 5000
    n_numeric: 125
tomato_prune:
  task_space:
    n_points: 250
  posture:
    d1_step_mm: 2.0
    d4_step_mm: 2.0
  baseline:
    n_forms: 50
  casadi:
    nlp_points: 60
    ipopt_points: 2
    minimax_forms: 300
  sensitivity:
    n_points: 75
    paper_solver_forms: 25
vine_prune:
  indices:
    nodes_per_interval: 13
    n_monte_carlo: 100000
    n_ratios: 81
  optimisation:
    n_feasible: 250000
    pop_size: 125
    n_gen: 75
  evaluation:
    n_workspace: 75000
    n_vines: 25
    ik_restarts: 25
  planning:
    max_checks: 25000
    max_samples: 5000
tomato_harvest:
  task_space:
    n_models: 50
  nsga2:
    pop_size: 150
    n_gen: 5
  validation:
    sweep_points: 11
    sphere_vectors: 750
    traversal_step_mm: 60
baselines:
  tomato_harvest:
    base_search:
      n_candidates: 6
      n_poses: 100
  apple_pick:
    extra_apples: 100
  vine_prune:
    n_monte_carlo: 50000
codesign:
  cases:
    - name: tomato_harvest
      description: tomato_harvest's problem as a case, NSGA-II until converged
      arm: tomato7
      task: config/tasks/tomato_harvest.yaml
      task_sizes: {peduncles: {n_models: 50}}
      seed_namespace: [tomato_harvest]
      reach:
        restarts: 3
        max_iter: 40
        tol_pos_mm: 0.01
        tol_rot_deg: 0.001
        warm_start: true
        prefilter: {kind: spherical_wrist, shoulder: d1, upper: d3, fore: d5, tool: d7, elbow_joint: 4}
      objectives: [sigma, total_length]
      choice: {weights: [0.7, 0.3]}
      optimiser: {pop_size: 150, n_gen: 10, pc: 0.9, pm: 0.1, eta_c: 15, eta_m: 20, beta: 1.0e-6, patience: 3}
      reference_designs_mm:
        paper_optimum: {d1: 122.3, d3: 363.3, d5: 600.0, d7: 287.0}
      motion: {n_targets: 5, segment_min_s: 1.0, dt_s: 0.01, margin: 0.8}
    - name: sweet_pepper
      description: greenhouse sweet pepper (no paper of the four); tomato7's family of arms
      arm: tomato7
      task: config/tasks/sweet_pepper.yaml
      task_sizes: {fruits: {n_plants: 2, per_plant: 25}}
      reach: {restarts: 3, max_iter: 40, tol_pos_mm: 0.01, tol_rot_deg: 0.001, warm_start: true}
      objectives: [unreachability, total_length, manipulability]
      constraints: [{name: torque_feasible, value: 1.0}]
      choice: {weights: [0.6, 0.3, 0.1]}
      optimiser: {pop_size: 30, n_gen: 30, beta: 1.0e-6, patience: 3}
      motion:
        n_targets: 5
        segment_min_s: 1.0
        dt_s: 0.01
        margin: 0.8
        torque_limits: {use: true, margin: 0.8, which: peak}
