# A larger design sweep (docs/usage.md, Design sweeps): 3 base heights x 3 plant spacings x 2
# forearm bounds of the tomato7 arm on the sweet-pepper row, 18 cases of a small NSGA-II, each its
# own chain of jobs, compared in results/sweep/codesign/sweeps/pepper_row/.
#   bash bin/run sweep                 # every case, their FMU checks, the atlas, the reports
#   PROFILE=slurm bash bin/run sweep   # the same, one Slurm job per case step
run_name: sweep
studies: [codesign]
codesign:
  cases: []
  sweeps:
    - name: pepper_row
      description: >-
        Where should the trolley carry the arm, and how long a forearm does it need, for pepper
        rows of 30 to 45 cm plant spacing?
      base:
        arm: tomato7
        task: config/tasks/sweet_pepper.yaml
        task_sizes: {fruits: {n_plants: 3, per_plant: 8}}
        objectives: [unreachability, total_length]
        choice: {weights: [0.7, 0.3]}
        optimiser: {pop_size: 12, n_gen: 4}
        motion: {n_targets: 2}
      axes:
        - {field: "task.mount.base_xyz[2]", label: z, values: [700, 900, 1100]}
        - {field: "task.target_sets[0].generator.spacing", label: spacing, values: [300, 375, 450]}
        - {field: arm.design_variables.d5.upper, label: foremax, values: [450, 600]}
