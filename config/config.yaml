# Default configuration: paper scale ("full"). Override with
#   snakemake --configfile config/smoke.yaml
# Every random draw in the pipeline is spawned from `seed`.
run_name: full
seed: 7

# Arm files (casadi_models/arms/<name>.yaml) the workflow builds and checks.
arms: [tomato7, prrpr, apple6, prubot7, prubot_arm4, ur5e, iiwa14, panda]

fk_check:
  n_random: 200          # random joint vectors per arm compared against the numpy DH product
  tolerance_m: 1.0e-9    # largest allowed difference of any pose entry [m or 1]

# URDF of every arm file and of the studies' chosen designs (results/<run>/arms/<arm>/<arm>.urdf),
# read back by yourdfpy, pinocchio and our URDF importer: FK and RNEA against the CasADi models.
urdf_check:
  n_random: 50                 # random joint states per URDF (plus the zero posture)
  tolerance_m: 1.0e-9          # largest tool-pose difference [m or 1]
  torque_tolerance_rel: 1.0e-9 # largest RNEA difference relative to the largest torque
  designs: [tomato_harvest, tomato_prune]

# PDF report (results/report/report.pdf), built after every other target.
report:
  title: "Agricultural robot arm design: papers versus ours"
  study_order: [arms, tomato_harvest, tomato_prune, apple_pick, vine_prune, baselines, ik, fmu_check, speed]
  appendix_categories: [arms]     # printed as a grid of drawings in an appendix
  significant_digits: 4           # of every number in the report's tables (headline rows: the paper's precision)
  max_table_rows: 40              # rows of a registered CSV table printed (the file keeps all)
  paper_notes: config/paper_notes.yaml   # papers per study and the inconsistencies found in them

# Batched IK engine and its benchmark (issue 3). Targets are FK of random joint vectors
# within the limits (reachable by construction). Assumption: Peng et al.'s PSO fitness
# (Eq. 10) adds position in metres to RPY angles in radians; the paper states no unit.
ik:
  arms: [tomato7, apple6]
  n_targets: 1000
  # The per-pose baselines exist for a speed ratio and a success rate: each solves a seeded pilot
  # of the first targets, then as many as these intervals need, at most its cap below (issue 26).
  pso_targets: 1000
  ipopt_targets: 1000
  rtb_targets: 1000
  sizing:
    confidence: 0.95
    ratio_rel_halfwidth: 0.05    # the speed ratio to +-5 % (the baseline's median solve time)
    success_halfwidth: 0.02      # the success rate to +-2 percentage points (Wilson)
    pilot: 50
  repeats: 5
  tol_pos_m: 1.0e-5      # 0.01 mm
  tol_rot_rad: 1.0e-5
  max_iter: 40
  restarts: 100
  table3_poses: 5
  table3_iterations: [50, 100, 200, 500, 1000, 5000]
  # Table 3 read as PSO along a path (issue 13; Peng et al. 2024, Section 2.4): the paper's swarm (60
  # particles, lambda 0.5, c1 = c2 = 2, threshold 1e-5) unchanged; paths and spread are ours.
  table3_path:
    iterations: [50, 200]
    steps: 50                  # equal joint steps per path (about 5 deg per joint at most)
    spread_deg: 5.0            # swarm drawn within +-5 deg of the previous posture
    starts: [previous_solution, previous_exact]

fmu_check:
  # Planned motions co-simulated through the arm_servo FMU (one manifest per study).
  manifests:
    - apple_pick/trajectories/manifest.json
    - tomato_harvest/motions/manifest.json
    - tomato_prune/motions/manifest.json
    - vine_prune/motions/manifest.json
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
  # Torque verdicts: every manifest trajectory through the arm_dynamics FMU (rigid-body
  # dynamics from the arm files' inertial data and motors; fmus/arm_dynamics/README.md).
  dynamics:
    arms: [apple6, tomato7, prrpr, prubot7]   # the studies' arms (codesign cases' arms are added)
    controller: computed_torque   # computed_torque | pd_gravity | passive
    # Error dynamics e'' + 2 zeta omega e' + omega^2 e = 0: critically damped at 20 rad/s, as
    # the servo's slower pole (kp = 20 1/s); the planned motions start on the trajectory.
    natural_frequency_rad_s: 20.0
    damping_ratio: 1.0
    internal_step_s: 1.0e-3       # largest internal RK4 step [s] (50 steps per 1/omega)
    verify:
      n_static: 10                # postures per design: held torque vs CasADi g(q, p)
      static_tolerance_rel: 1.0e-9
      energy_duration_s: 2.0      # free motion from rest, no control, no friction
      # RK4 at 1 ms conserves energy to about 1e-8 of the largest kinetic energy over 2 s
      # (error O(h^4)); 1e-6 leaves two orders of margin, still far below any model error.
      energy_tolerance_rel: 1.0e-6

apple_pick:
  # Guo et al., INMATEH 71 (2023), Guo et al. 2023. Lengths m, angles deg, times s.
  arm: apple6
  # Assumption (not stated in the paper): base frame 1.5 m above the ground, so the
  # shoulder (base + d1 = 0.09 m) sits near the middle of the fruit band 0.6-2.6 m.
  base_height_m: 1.5
  workspace:
    n_samples: 300000            # Monte Carlo FK samples (paper: "Rand function", count not given)
    n_samples_hypothesis: 300000
    plot_points: 20000
    paper_span_m: {x: 1.4, y: 1.8, z: 2.0}   # Fig. 5 text, "about"
    # Readings of the paper's set-up that could explain its spans; none is used to tune anything.
    hypotheses:
      - {name: "Table 2 ranges"}
      - {name: "theta1 in [-90, 90] deg", joint_limits_deg: {"1": [-90, 90]}}
      - {name: "theta1 in [-90, 90] deg + 0.1 m gripper", joint_limits_deg: {"1": [-90, 90]}, tool_length_m: 0.1}
      - {name: "theta2 in [0, 180] deg", joint_limits_deg: {"2": [0, 180]}}
      - {name: "Table 2 ranges + 0.1 m gripper", tool_length_m: 0.1}
  dexterous:
    # Our definition (the paper shows Fig. 6 without one): reachable with all 9 approach
    # directions: horizontal into the crown and 8 tilted 15 deg around it; roll free.
    grid_step_m: 0.05
    cone_half_angle_deg: 15
    n_ring: 8
    min_directions: 9
  orchard:
    n_apples: 40
    # Assumption: crown face 0.4 m from the arm axis, crown centre 0.3 m ahead of the base
    # along the row (horizontal approaches are reachable only on the +x side of the base).
    base_to_canopy_m: 0.4
    crown_centre_x_m: 0.3
    crown_base_height_m: 0.5     # assumption: crown starts below the lowest fruit (0.6 m)
    tree_height_m: [2.5, 3.0]
    row_spacing_m: [3.0, 4.0]
    crown_width_m: [1.0, 1.5]
    crown_thickness_m: [0.5, 1.0]
    fruit_height_m: [0.6, 2.6]
    fruit_depth_m: [0.0, 0.4]
    gripper_horizontal_m: [0.0, 1.5]   # read as the span along the row (= largest crown width)
    gripper_vertical_m: [0.5, 2.8]
    approach_cone_deg: 30        # candidate approach directions within 30 deg of horizontal
    approach_rings: 2
    pre_pick_clearance_m: 0.1    # Pr lies 0.1 m outside the crown face along the approach
    safe_clearance_m: 0.15       # H lies on the plane 0.15 m outside the crown face
    keep_out_margin_m: 0.0
  two_apple:
    apples: [[0.5, 0.1, 1.2], [0.45, 0.15, 1.9]]   # [x, depth, height] m; two heights as in Fig. 9
  trajectory:
    segment_duration_s: 2.0      # jtraj default in the paper
    dt_s: 0.01
    # Beyond the paper: the *_timed sequences stretch each segment until its peaks stay
    # within this fraction of `limits` (the paper's 2 s segments exceed them).
    limit_margin: 0.95
  limits:
    # Assumption: not published; the same typical small-arm values as fmu_check.limits.
    max_joint_speed_rad_s: [2.0, 2.0, 2.0, 2.0, 2.0, 2.0]
    max_joint_accel_rad_s2: [8.0, 8.0, 8.0, 8.0, 8.0, 8.0]
    max_tool_speed_m_s: 1.5      # the paper's arm speed setting in the picking test
  ik_check:
    n_poses: 20000
    n_numeric: 500
    tolerance_m: 1.0e-9
    numeric_match_rad: 1.0e-4
tomato_prune:
  # Ma et al., Agriculture 2024, 14, 359. Lengths mm, angles deg.
  arm: prrpr
  task_space:
    n_points: 1000               # "1000 spatial points in the target pruning space" (Section 4)
    # Assumptions (the paper gives no base position): slide axis on the rail centre line,
    # stems 457.5 mm away (half the 915 mm row spacing, Section 2.1), cut points within
    # +-25 mm of the stem line (stem lean; covers the 5 mm cut offset of Section 2.3),
    # a 1000 mm stretch of row (4 plants at 250 mm) from the slide start, and the arm
    # base 1000 mm above the ground, so the 1630-1880 mm band is 630-880 mm above the base.
    row_distance_mm: 457.5
    stem_band_mm: 25
    row_span_mm: [0, 1000]
    height_above_ground_mm: [1630, 1880]
    base_height_mm: 1000
    # 210 fixed directions = 7 opening angles 30, 40, ..., 90 deg from the upright stem
    # (Section 2.2: branches open 30-90 deg) x 30 azimuths every 12 deg (assumption: the
    # paper states only the count 210).
    opening_deg: [30, 90]
    n_opening: 7
    n_azimuth: 30
    azimuth_deg: [0, 360]        # azimuth range, evenly spaced, upper end excluded
  posture:
    # Eq. 16: alpha in (90 +- 60) deg. "Maximum alpha" (Eq. 13) is read as the largest
    # acute angle between tool axis and branch, i.e. alpha closest to 90 deg (assumption).
    alpha_band_deg: [30, 150]
    d1_step_mm: 1.0
    d4_step_mm: 1.0
    golden_iterations: 30
  optimisation:
    # The smallest d1max + d4max keeping v within 0.5 percentage points of v at the
    # design bounds of the arm file (assumption: the paper's minimax keeps "the highest
    # reachability" but its plateaus are only resolved to ~0.1-2 pp; 0 pp lands on the bounds).
    reachability_loss_pct: 0.5
  baseline:
    n_forms: 200                 # forms solved by the paper's penalty + golden + Powell method
    penalty: 1000.0
  casadi:
    # Issue 15: the posture-optimal IK as a CasADi NLP built from the arm file, every form at the
    # paper's design, checked against the closed form; the minimax as CasADi problems. Each
    # direction starts from the previous direction's answer at the same cut point and one of
    # n_cold_starts seeded postures; sweeps = 2 adds a backward pass. Solver: the batched SQP
    # in generated C (casadi_models/posture_sqp.py): all 210,000 forms (nlp_points 0) in about a
    # minute; IPOPT (method: ipopt) needs ~15 min for them, so it runs only on the first
    # ipopt_points cut points, beside the SQP on the same forms, for the speed ratio.
    nlp_points: 0
    method: sqp
    ipopt_points: 5
    n_cold_starts: 2
    sweeps: 2
    threads: 1                   # OpenMP threads of the SQP (2 measured no faster on a shared 2-core machine)
    ipopt_tol: 1.0e-10
    tol_pos_mm: 0.001            # an answer reaches the cut point within 1 um (and |X5 . l| < 1e-6)
    # The minimax runs on a seeded subsample of the forms (assumption: 600; the coupled IPOPT
    # problem has 5 variables per form and took 25-50 s for 1000). The all-reachable front: the
    # smallest d1max with d4max at its bound, then minimax_grid d1max values above it, each
    # with the smallest d4max by bisection, every test a posture-NLP solve (minimax_starts
    # seeded cold starts besides the postures found so far).
    minimax_forms: 600
    minimax_starts: 8
    minimax_grid: 8
    minimax_bisections: 10
    minimax_weights: [1.0, 1.0]  # w1 d1max + w4 d4max (Section 4's two objectives, equal weights)
  sensitivity:
    # Issue 13 item 5: the gap to the paper (v at its design, designed lengths) under the
    # readings of the task space the paper allows. Each variant overrides task_space fields;
    # every row (default included) is computed with the settings below, so rows compare.
    n_points: 300
    d1_step_mm: 2.0
    d4_step_mm: 2.0
    paper_solver_forms: 100      # seeded forms solved by the paper's penalty + golden + Powell
    variants:
      default: {}
      base_600: {base_height_mm: 600}               # base height: not stated (a series)
      base_700: {base_height_mm: 700}
      base_750: {base_height_mm: 750}
      base_800: {base_height_mm: 800}
      base_900: {base_height_mm: 900}
      base_1200: {base_height_mm: 1200}
      band_from_base: {base_height_mm: 0}           # 1630-1880 mm read as above the arm base
      stems_600: {row_distance_mm: 600}             # slide off the rail centre line
      stems_915: {row_distance_mm: 915}             # stems one full row spacing from the slide
      stem_line_exact: {stem_band_mm: 0}            # no stem lean: cut points on the stem line
      dirs_14x15: {n_opening: 14, n_azimuth: 15}    # make-up of the 210 directions
      dirs_5x42: {n_opening: 5, n_azimuth: 42}
      opening_from_horizontal: {opening_deg: [0, 60]}   # "30-90 deg" read from the horizontal
      azimuth_toward_arm: {azimuth_deg: [90, 270]}  # branches on the aisle side only
      azimuth_away: {azimuth_deg: [-90, 90]}
      row_one_plant: {row_span_mm: [0, 250]}        # cut-point region along the row
      row_slide_travel: {row_span_mm: [0, 953.149]}
      row_centred: {row_span_mm: [-250, 1250]}
  paper:
    # The text of Fig. 6/7 swaps which length is fixed ("d1 fixed at 632.320", "d4 fixed
    # at 953.149"); the optimum is d1max = 953.149, d4max = 632.320 (Section 4, abstract).
    d1max_mm: 953.149
    d4max_mm: 632.320
    v_pct: 89.98                 # Fig. 6 plateau and Conclusions; Section 5.3 (Fig. 8) says 89.94
    v_fig8_pct: 89.94
    fig7_plateau_pct: 88.15      # Fig. 7 plateau for d1 in 895-970 mm
    fig7_plateau_from_mm: 895
    fig7_plateau_to_mm: 970
  motions:
    # Beyond the paper: the PRRPR arm at the paper's design prunes seeded reachable branches with
    # its posture-optimal IK (posture.npz): home, then per branch (slide order) pre-approach ->
    # cut -> pre-approach; the approach is a telescope stroke along the tool axis.
    n_trajectories: 3
    branches_per_trajectory: 5
    pre_approach_m: 0.05           # assumption: telescope 5 cm short of the cut point
    min_segment_s: 0.5
    dt_s: 0.01
    limits:
      # Assumption (Ma et al. give no drive limits): slide d1 and telescope d4 (prismatic) at
      # 0.5 m/s and 2 m/s^2, waist, shoulder and roll (revolute) at 2 rad/s and 8 rad/s^2 (the
      # FMU's servo limits, fmu_check.limits); tool at 0.5 m/s near the plant.
      revolute: {velocity: 2.0, acceleration: 8.0}     # [rad/s], [rad/s^2]
      prismatic: {velocity: 0.5, acceleration: 2.0}    # [m/s], [m/s^2]
      tool_speed_m_s: 0.5            # [m/s]
      margin: 0.9                    # each segment uses at most 90 % of every limit
vine_prune:
  # Molaei & Ghatrehsamani, AgriEngineering 2022, 4, 606-625. Lengths m, angles deg.
  arm_section: prubot_arm4     # Table 2 (design l2, l3); Eq. 15-16 are its indices
  arm: prubot7                 # Table 1 with l1 = 0.45, l2 = l3 = 0.7, l4 = 0.44 m
  task_space:
    A_m: 1.0                   # ground to wire 1 (Section 4)
    B_m: 1.0                   # half the 2 m vine spacing: wire 1 to O2
    R_m: 0.8                   # shoulder to trunk for the design (Section 4)
    rounding_m: 0.1            # 1.28 m "~= 1.3" read as rounding up to 0.1 m
    margin_m: 0.1              # "a little more ... for example 1.4 m"
  indices:
    # Joint-box integrals of Eq. 13-14 over joints 2-4 (joint 1 turns the whole arm about
    # the base axis and leaves the singular values unchanged), composite Gauss-Legendre
    # split at the singular postures (sin q2 = 0, cos q4 = 0) where cube roots have kinks.
    nodes_per_interval: 20
    breakpoints_deg: {"2": [0], "4": [-90, 90]}
    n_monte_carlo: 400000      # seeded cross-check of the quadrature
    fit_grid: 7
    n_ratios: 161
    # Assumption: |Det J| of the 3x4 J'_T is sqrt(det(J J^T)) (its 3-D volume element).
    isotropy_weighting: volume
    # Assumption: Eq. 15 is a degree-6 polynomial, so it is the joint-box mean of
    # det(J J^T) = w^2 (= Eq. 13's A with P = w, divided by the joint-box volume, not B).
    manipulability_form: paper
  # Named readings (issue 13): each computed and reported beside the default, none replaces it.
  readings:
    - name: workspace_mean
      note: "Gosselin-Angeles workspace mean of det(J J^T), dW = |det dp/d(q2,q3,q4)| dq: twice the printed a and b to 15 digits"
      manipulability_form: workspace_mean
      breakpoints_deg: {"2": [0], "3": [-90, 90], "4": [-90, 90]}   # |cos q3| of the volume element
    - name: workspace_measure
      note: "both indices as workspace means (dW = |det dp/d(q2,q3,q4)| dq)"
      manipulability_form: workspace_mean
      isotropy_weighting: workspace
      breakpoints_deg: {"2": [0], "3": [-90, 90], "4": [-90, 90]}
    - name: twist2_plus90
      note: "joint 2's twist +pi/2 as Table 2 prints it, for the arm section and the 7R Prubot"
      joint2_twist_deg: 90
    - name: q4_zero_straight
      note: "the section's q4 from prubot7's straight elbow (iiwa range +-120 deg about it), not Table 2's 90-deg elbow"
      q4_zero_shift_deg: 0
      breakpoints_deg: {"2": [0], "4": [0]}
  optimisation:
    n_feasible: 1000000        # Fig. 5
    pop_size: 250              # Section 9
    n_gen: 150
    crossover_prob: 0.8        # SBX
    mutation_prob: 0.5         # polynomial mutation
    design_bounds_m: [0.1, 1.3]   # Eq. 20
    near_design_m: [0.7, 0.7]
    near_tolerance_m: 0.05     # assumption: "approximately" = both lengths within 5 cm
  evaluation:
    R_m: 0.96                  # Section 10, with the 0.44 m end-effector
    shoulder_height_m: 1.0     # h1 = (A + B)/2, Eq. 2
    link_radius_m: 0.1         # Section 6
    n_workspace: 300000        # Fig. 10
    plot_points: 30000
    n_vines: 100               # seeded vine models (the paper simulates one)
    trunk_radius_m: 0.05       # assumption
    head_size_m: 0.15          # assumption: head cut-points in a +-0.15 m box around the head
    cane_lean_deg: 30          # assumption: kept canes lean at most 30 deg left/right
    cut_points_per_vine: {trunk: 2, head: 3, cane: 2}   # 7 per side, as the left side of Fig. 12
    approach_cone_deg: 60      # assumption: shears within 60 deg of the horizontal towards the vine
    pre_cut_distance_m: 0.1    # Section 10: pre-pruning point 10 cm from the cut point
    path_steps: 5
    ik_restarts: 50
    attempts: 8                # cut-pose solutions tried per point before it counts as failed
  planning:
    # Section 10-11, Tests 1-2 (Figs. 14-16) with the paper's eight planners in OMPL's C++
    # (system libompl, pipeline/toolkit/ompl_native.py); each query seeded from `seed`.
    planners: [RRT, LazyRRT, RRTConnect, KPIECE, BKPIECE, LBKPIECE, EST, SBL]
    cut_points:                # paper: 7 left, 4 right (Fig. 12 not in the text; split assumed)
      left: {trunk: 2, head: 3, cane: 2}
      right: {trunk: 1, head: 2, cane: 1}
    test1_runs: 2              # "performed two times per manipulator"
    test2_repeats: 1           # "performed once per cut-point"
    max_checks: 100000         # assumption: reproducible stop after this many validity checks
    # assumption: ... or this many sampled states (LazyRRT grows its tree without checking it)
    max_samples: 20000
    time_limit_s: 60           # safety cap (never reached natively); the paper's limit is not stated
    resolution_rad: 0.05       # joint-space motion check step (tool moves <= ~9 cm)
    tool_radius_m: 0.05        # assumption: capsule radius of the 0.44 m shears
    home_point_m: [0.0, 0.5, 1.8]   # assumption: Test 2 start out of the canopy, tool towards the vine
  motions:
    # Beyond the paper: run 0 of Test 1 (both sides) of this planner time-parameterised, a jtraj
    # quintic between consecutive OMPL path waypoints (the checked joint-space segments), then
    # per cut-point the cut (pre-pruning posture -> evaluation.pre_cut_distance_m forward -> back).
    planner: RRTConnect
    # OMPL's first solutions wander (not simplified for the comparison): keep only the waypoints
    # needed, skipping ahead while the straight joint segment stays collision-free (same model).
    shortcut: true
    min_segment_s: 0.2
    dt_s: 0.01
    limits:
      # Assumption (Molaei & Ghatrehsamani give no drive limits): Prubot's seven revolute joints
      # at the FMU's servo limits (fmu_check.limits); tool at 0.5 m/s near the vine.
      revolute: {velocity: 2.0, acceleration: 8.0}     # [rad/s], [rad/s^2]
      tool_speed_m_s: 0.5            # [m/s]
      margin: 0.9                    # each segment uses at most 90 % of every limit

tomato_harvest:
  # Peng et al., Plants 2024, 13, 3211. Lengths mm, angles deg (as in the paper).
  arm: tomato7                   # d7 includes the 175 mm end-effector; design bounds = Eq. 14
  task_space:
    # Trap: Z 497-977 mm (base frame) = ripe-fruit band 1150-1630 mm above ground - 653 mm base height.
    workspace_mm: {x: [-200, 200], y: [500, 700], z: [497, 977]}
    n_models: 100
    n_endpoints: 1000
    stem_angle_deg: [30, 60]     # to +X (Section 2.3.1 step 2)
    # Assumption: the stem leans along the row, in the vertical plane x-z (azimuth 90 = up).
    stem_azimuth_deg: [90, 90]
    stem_vector_mm: 30           # |AB|, Section 2.1.3
    picking_offset_mm: 10        # |AO|
    peduncle_vector_mm: 20       # |OC|
    # Assumption ("filter unreasonable vectors"): peduncles within 20 deg of the stem axis
    # are dropped, and the picking point O must lie in the workspace.
    min_angle_to_stem_deg: 20
    # Regions I front, II back, III left, IV right (Fig. 3a missing; definition in
    # pipeline/tomato_harvest/task_space.py): 90-deg sectors normal to the stem.
    region_counts: [2, 2, 1, 11]
    max_redraws: 1000
  picking:
    acceptable_deg: [60, 120]    # Eq. 15 band; eps = 90 - alpha in [-30, 30]
    # Algorithm 1's discrete alpha search replaced by the continuous free angle within widening
    # bands of |eps|; the loop runs to alpha = 0 (|eps| = 90), unsolved poses get alpha = 0.
    bands_deg: [0, 10, 20, 30, 60, 90]
    restarts: 3                  # seeded random IK restarts per band (engine default 100 is too slow here)
    max_iter: 40
    tol_pos_mm: 0.01
    tol_rot_deg: 0.001
    discrete_step_deg: 2         # Algorithm 1's step, for the comparison
  nsga2:
    pop_size: 300
    n_gen: 10
    pc: 0.9                      # SBX crossover probability
    pm: 0.1                      # assumption: per-variable polynomial-mutation probability
    eta_c: 15
    eta_m: 20
  choice:
    # Assumption: the paper's "optimal individual coefficient lambda = 0.3" read as the weight of
    # min-max normalised L (0.7 on normalised sigma) in choosing one design from the front.
    rule: weighted_sum
    weight_L: 0.3
  designs_mm:
    initial: {d1: 341.5, d3: 394.0, d5: 366.0, d7: 400.3}         # Section 2.3.2 (d7 outside Eq. 14)
    paper_optimum: {d1: 122.3, d3: 363.3, d5: 600.0, d7: 287.0}   # text; Table 4 prints d3 = 363.6
  validation:
    sweep_points: 21
    sweep_mm: {d1: [100, 600], d3: [100, 500], d5: [100, 700], d7: [275, 300]}   # d5 beyond 600 as in Fig. 7c
    sphere_vectors: 3000         # Fig. 8
    sphere_stem_angle_deg: 45    # assumption: mid of 30-60 deg
    traversal_step_mm: 40        # 11 x 6 x 13 = 858 crossing points x 16 = 13728 poses ("over 12,000")
  motions:
    # Beyond the paper: the chosen design (optimum.json) picks seeded bunches, one trajectory per
    # bunch: home (zero posture), then per peduncle pre-approach -> pick -> pre-approach, each a
    # jtraj quintic timed to keep the limits below; checked by the FMU (fmu_check.manifests).
    n_bunches: 4
    picks_per_bunch: 4
    pre_approach_m: 0.05           # assumption: 5 cm back along the tool Z axis (the shears' approach)
    min_segment_s: 0.5
    dt_s: 0.01
    limits:
      # Assumption (Peng et al. give no drive limits): tomato7's seven revolute joints at the
      # FMU's servo limits (fmu_check.limits); tool at 0.5 m/s among the plants.
      revolute: {velocity: 2.0, acceleration: 8.0}     # [rad/s], [rad/s^2]
      tool_speed_m_s: 0.5            # [m/s]
      margin: 0.9                    # each segment uses at most 90 % of every limit

baselines:
  # Beyond the papers: commercial arms on the papers' task sets (lengths mm).
  tomato_harvest:
    arms: [iiwa14, panda]
    # Assumption: each arm carries the paper's 175 mm cutting end-effector on its flange and
    # stands in tomato7's base frame (653 mm above the floor, z up); a seeded search over
    # base offsets in the box below is reported beside it.
    end_effector_mm: 175
    base_search:
      n_candidates: 12
      n_poses: 400
      offset_mm: {x: [-150, 150], y: [-300, 100], z: [-300, 300]}
  apple_pick:
    arms: [ur5e]
    # Assumption: the pick pose is the flange, as for apple6 (its file has no tool offset).
    end_effector_mm: 0
    extra_apples: 400
    ik_restarts: 20
  vine_prune:
    arms: [iiwa14, panda]
    end_effector_mm: 440       # the paper's 44 cm pruning end-effector (Section 10) on each flange
    n_monte_carlo: 200000

codesign:
  # Design your own arm (README "Design your own arm"): each case is an arm file, a task file
  # (pipeline/toolkit/task.schema.yaml), objectives from pipeline/toolkit/objectives.py and
  # optimiser / motion settings; outputs in results/<run>/codesign/<case>/.
  cases:
    - name: tomato_harvest
      # tomato_harvest's problem as a case, on the study's random streams. With warm_start false,
      # beta null and n_gen 10 it gives the study's numbers exactly (smoke.yaml and
      # tests/test_codesign.py check that); here it runs the warm evaluation until the front stops
      # changing (Peng et al.'s beta = 1e-6 rule, 3 generations in a row, 20-generation cap).
      description: tomato_harvest's problem as a case, NSGA-II until converged
      arm: tomato7
      task: config/tasks/tomato_harvest.yaml
      seed_namespace: [tomato_harvest]
      reach:
        restarts: 3
        max_iter: 40
        tol_pos_mm: 0.01
        tol_rot_deg: 0.001
        warm_start: true
        prefilter: {kind: spherical_wrist, shoulder: d1, upper: d3, fore: d5, tool: d7, elbow_joint: 4}
      objectives: [sigma, total_length]
      choice: {weights: [0.7, 0.3]}        # tomato_harvest.choice: 0.3 on normalised L
      optimiser: {pop_size: 300, n_gen: 20, pc: 0.9, pm: 0.1, eta_c: 15, eta_m: 20, beta: 1.0e-6, patience: 3}
      reference_designs_mm:
        paper_optimum: {d1: 122.3, d3: 363.3, d5: 600.0, d7: 287.0}
      motion: {n_targets: 5, segment_min_s: 1.0, dt_s: 0.01, margin: 0.8}
    - name: sweet_pepper
      description: greenhouse sweet pepper (no paper of the four); tomato7's family of arms
      arm: tomato7
      task: config/tasks/sweet_pepper.yaml
      reach: {restarts: 3, max_iter: 40, tol_pos_mm: 0.01, tol_rot_deg: 0.001, warm_start: true}
      objectives: [unreachability, total_length, manipulability]
      # Torque limits of tomato7's motors (arm file dynamics.motors, payload 1.5 kg): designs whose
      # motion set (home -> each of 5 seeded reached targets -> home, kinematic timing) needs more
      # than the peak joint torque are infeasible; the chosen design's motions are then also
      # lengthened until every joint torque stays within 80 % of its peak limit.
      constraints: [{name: torque_feasible, value: 1.0}]
      choice: {weights: [0.6, 0.3, 0.1]}
      optimiser: {pop_size: 60, n_gen: 60, beta: 1.0e-6, patience: 3}   # the paper's beta rule, 60-generation cap
      motion:
        n_targets: 5
        segment_min_s: 1.0
        dt_s: 0.01
        margin: 0.8
        torque_limits: {use: true, margin: 0.8, which: peak}
