# Default configuration: paper scale ("full"). Override with
#   snakemake --configfile config/smoke.yaml
# Every random draw in the pipeline is spawned from `seed`.
run_name: full
seed: 7

# Arm files (casadi_models/arms/<name>.yaml) the workflow builds and checks.
arms: [tomato7, prrpr, apple6, prubot7, prubot_arm4]

fk_check:
  n_random: 200          # random joint vectors per arm compared against the numpy DH product
  tolerance_m: 1.0e-9    # largest allowed difference of any pose entry [m or 1]

# PDF report (results/report/report.pdf), built after every other target.
report:
  title: "Agricultural robot arm design: papers versus ours"
  study_order: [arms, tomato_harvest, tomato_prune, apple_pick, vine_prune, ik, fmu_check]
  significant_digits: 6           # of every number in the report's tables
  max_table_rows: 40              # rows of a registered CSV table printed (the file keeps all)
  paper_notes: config/paper_notes.yaml   # papers per study and the inconsistencies found in them

# Batched IK engine and its benchmark (issue 3). Targets are FK of random joint vectors
# within the limits (reachable by construction). Assumption: seed 000's PSO fitness
# (Eq. 10) adds position in metres to RPY angles in radians; the paper states no unit.
ik:
  arms: [tomato7, apple6]
  n_targets: 1000
  pso_targets: 1000
  ipopt_targets: 1000
  rtb_targets: 1000
  repeats: 5
  tol_pos_m: 1.0e-5      # 0.01 mm
  tol_rot_rad: 1.0e-5
  max_iter: 40
  restarts: 100
  table3_poses: 5
  table3_iterations: [50, 100, 200, 500, 1000, 5000]
