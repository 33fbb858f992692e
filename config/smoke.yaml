# Tiny configuration for CI: the whole DAG, small sizes. Merged over config.yaml.
run_name: smoke
fk_check:
  n_random: 20
ik:
  n_targets: 50
  pso_targets: 3
  ipopt_targets: 10
  rtb_targets: 50
  repeats: 2
  table3_poses: 2
  table3_iterations: [50, 100, 200, 500]
fmu_check:
  verify:
    n_fk: 10
