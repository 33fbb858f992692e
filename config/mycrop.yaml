run_name: mycrop
studies: [codesign]          # only the cases below, their FMU checks and the reports
codesign:
  cases:
    - name: mycrop
      arm: mushroom5
      task: config/tasks/mushroom_shelf.yaml
      objectives: [unreachability, total_length]
      constraints: [{name: min_reachability, value: 0.8}]
      choice: {weights: [0.7, 0.3]}
      optimiser: {pop_size: 40, n_gen: 30, beta: 1.0e-6, patience: 3}
      reach: {warm_start: true}
      motion: {n_targets: 5}
    - name: mycrop_far
      arm: mushroom5
      task: config/tasks/mushroom_far.yaml
      objectives: [unreachability, total_length]
      choice: {weights: [0.7, 0.3]}
      optimiser: {pop_size: 40, n_gen: 30, beta: 1.0e-6, patience: 3}
      motion: {n_targets: 5}
