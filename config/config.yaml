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

fmu_check:
  # Planned motions co-simulated through the arm_servo FMU (one manifest per study).
  manifests: [results/apple_pick/trajectories/manifest.json]
  communication_step_s: 0.01      # fmpy communication and output step [s]
  servo:                          # cascade P position / P velocity servo per joint (fmus/arm_servo/README.md)
    kp_per_s: 20.0                # position-loop gain [1/s]
    kv_per_s: 80.0                # velocity-loop gain [1/s]; poles at -kp and -kv (no overshoot)
    internal_step_s: 5.0e-4       # largest internal RK4 step [s]
  limits:
    # Assumption: Guo et al. 2023 give no joint speed or acceleration limits (only a 1.5 m/s
    # arm speed in the picking test); these are typical small-arm servo values.
    revolute: {velocity: 2.0, acceleration: 8.0}     # [rad/s], [rad/s^2]
    prismatic: {velocity: 0.5, acceleration: 2.0}    # [m/s], [m/s^2]
  tolerances:
    # Assumption: a 72 mm apple is clamped reliably within 2 mm of the planned pick point.
    joint_rad: 0.01               # largest revolute-joint tracking error [rad]
    joint_m: 0.005                # largest prismatic-joint tracking error [m]
    tool_position_m: 0.01         # largest tool position error during the motion [m]
    pick_position_m: 0.002        # largest tool position error at a pick event [m]
  verify:
    n_fk: 100                     # random postures per design: FMU FK vs the pipeline's FK
    fk_tolerance_m: 1.0e-9        # largest pose-entry difference [m or 1]
