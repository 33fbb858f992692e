$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Study tomato_prune (Ma et al., Agriculture 2024, 14, 359): posture-optimal IK
  of the PRRPR pruning arm over the branch growth forms, reachability v(d1max, d4max) and
  the design of the two prismatic lengths. Lengths in mm, angles in deg (as in the paper).
type: object
additionalProperties: false
default: {}
properties:
  arm:
    type: string
    default: prrpr
    description: arm file (casadi_models/arms/<arm>.yaml); must have the PRRPR structure of Table 1
  task_space:
    description: "the seeded pruning task space (Ma et al. 2024, Section 2): cut points along the stem line of a tomato row, each with the same set of branch growth directions (opening x azimuth); points x directions = the forms of task_space.npz"
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_points: {type: integer, minimum: 1, maximum: 100000, default: 1000, description: seeded cut points (paper 1000)}
      row_distance_mm: {type: number, exclusiveMinimum: 0, maximum: 3000, default: 457.5, description: "stem line to slide axis (half the 915 mm row spacing)"}
      stem_band_mm: {type: number, minimum: 0, maximum: 500, default: 25, description: "cut points within +- this of the stem line across the row"}
      row_span_mm:
        type: array
        items: {type: number, minimum: -5000, maximum: 5000}
        minItems: 2
        maxItems: 2
        x-range: {strict: true}
        default: [0, 1000]
        description: target span along the row (slide direction), slide start = 0
      height_above_ground_mm:
        type: array
        items: {type: number, minimum: 0, maximum: 5000}
        minItems: 2
        maxItems: 2
        x-range: {strict: true}
        default: [1630, 1880]
        description: pruning band above the ground (Section 2.1)
      base_height_mm: {type: number, minimum: 0, maximum: 3000, default: 1000, description: arm base above the ground (not stated)}
      opening_deg:
        type: array
        items: {type: number, minimum: 0, maximum: 180}
        minItems: 2
        maxItems: 2
        x-range: {strict: true}
        default: [30, 90]
        description: branch opening angle from the upright main stem (Section 2.2)
      n_opening: {type: integer, minimum: 1, maximum: 181, default: 7, description: "opening angles, evenly spaced over opening_deg (the paper's 210 directions: 7 x 30)"}
      n_azimuth: {type: integer, minimum: 1, maximum: 720, default: 30, description: "azimuths, evenly spaced over azimuth_deg with the upper end excluded"}
      azimuth_deg:
        type: array
        items: {type: number, minimum: -360, maximum: 720}
        minItems: 2
        maxItems: 2
        x-range: {strict: true}
        default: [0, 360]
        description: azimuth range of the branch directions (0 = away from the arm), upper end excluded
  posture:
    description: "the posture-optimal IK of every form by the closed-form PRRPR reduction: a slide grid and a golden-section search of the tool angle (posture.json, posture.npz)"
    type: object
    additionalProperties: false
    default: {}
    properties:
      alpha_band_deg:
        type: array
        items: {type: number, minimum: 0, maximum: 180}
        minItems: 2
        maxItems: 2
        x-range: {strict: true}
        default: [30, 150]
        description: admissible angle between tool z axis and branch (Eq. 16)
      d1_step_mm: {type: number, minimum: 0.1, maximum: 50, default: 1.0, description: slide grid step of the posture search}
      d4_step_mm: {type: number, minimum: 0.1, maximum: 50, default: 1.0, description: telescope axis step of the reachability map}
      golden_iterations: {type: integer, minimum: 0, maximum: 100, default: 30, description: "golden-section iterations of the posture search per slide grid value"}
  optimisation:
    description: "the designed lengths (optimise.json) from the exact reachability map v(d1max, d4max)"
    type: object
    additionalProperties: false
    default: {}
    properties:
      reachability_loss_pct: {type: number, minimum: 0, maximum: 50, default: 0.5, description: "allowed loss of v against the search bounds [percentage points]"}
  baseline:
    description: "the paper's own solver (penalty + golden section + Powell) on a seeded subset of the forms, for comparison (benchmarks/tomato_prune.py too)"
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_forms: {type: integer, minimum: 1, maximum: 100000, default: 200, description: forms solved by the paper's method}
      penalty: {type: number, exclusiveMinimum: 0, maximum: 1000000000, default: 1000.0, description: "penalty weight mu of the paper's penalty + golden + Powell solver (its value is not published)"}
  casadi:
    type: object
    additionalProperties: false
    default: {}
    description: posture-optimal IK and the minimax as CasADi problems (issue 15)
    properties:
      nlp_points: {type: integer, minimum: 0, maximum: 100000, default: 0, description: "cut points (the first ones, x all directions) solved by the NLP; 0 = all"}
      n_cold_starts: {type: integer, minimum: 1, maximum: 50, default: 2, description: seeded cold start postures of the posture NLP}
      sweeps: {type: integer, minimum: 1, maximum: 6, default: 2, description: "passes over the directions (1 forward; 2 adds a backward pass)"}
      method: {enum: [sqp, ipopt], default: sqp, description: "posture NLP solver of every form: the batched SQP in generated C (casadi_models/posture_sqp.py) or one IPOPT call per form"}
      ipopt_points: {type: integer, minimum: 0, maximum: 1000, default: 5, description: "first cut points (x all directions) also solved by IPOPT and by the SQP, both timed in the same process (speed ratio, agreement); 0: none"}
      threads: {type: integer, minimum: 1, maximum: 64, default: 1, description: "OpenMP threads of the SQP driver (Function.map threads for IPOPT)"}
      ipopt_tol: {type: number, exclusiveMinimum: 0, maximum: 1.0e-3, default: 1.0e-10, description: "IPOPT's convergence tolerance (tol) of the posture NLP"}
      tol_pos_mm: {type: number, exclusiveMinimum: 0, maximum: 1.0, default: 0.001, description: position error counted as reaching the cut point}
      minimax_forms: {type: integer, minimum: 1, maximum: 250000, default: 1000, description: seeded forms of the minimax problems}
      minimax_starts: {type: integer, minimum: 1, maximum: 50, default: 8, description: "seeded cold starts of the posture oracle of the minimax front"}
      minimax_grid: {type: integer, minimum: 2, maximum: 200, default: 8, description: "d1max values of the all-reachable front (between its smallest feasible value and the bound)"}
      minimax_bisections: {type: integer, minimum: 1, maximum: 40, default: 10, description: "halvings of the d4max (and smallest d1max) interval per front point"}
      minimax_weights:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 1000}
        minItems: 2
        maxItems: 2
        x-range: false       # two weights, not a range
        default: [1.0, 1.0]
        description: weights of d1max and d4max in the minimax objective
  sensitivity:
    type: object
    additionalProperties: false
    default: {}
    description: readings of the task space behind the gap to the paper (issue 13 item 5)
    properties:
      n_points: {type: integer, minimum: 1, maximum: 100000, default: 300, description: "seeded cut points per reading (fewer than the study's, for speed)"}
      d1_step_mm: {type: number, minimum: 0.1, maximum: 50, default: 2.0, description: "slide grid step of each reading's reachability map [mm]"}
      d4_step_mm: {type: number, minimum: 0.1, maximum: 50, default: 2.0, description: "telescope axis step of each reading's reachability map [mm]"}
      paper_solver_forms: {type: integer, minimum: 1, maximum: 100000, default: 100, description: "seeded forms per reading also solved by the paper's penalty + golden + Powell solver"}
      variants:
        type: object
        default: {default: {}}
        minProperties: 1
        propertyNames: {pattern: "^[A-Za-z][A-Za-z0-9_]*$"}
        additionalProperties:
          type: object
          additionalProperties: false
          properties:
            row_distance_mm: {type: number, description: "overrides task_space.row_distance_mm [mm]"}
            stem_band_mm: {type: number, description: "overrides task_space.stem_band_mm [mm]"}
            row_span_mm: {type: array, items: {type: number}, minItems: 2, maxItems: 2, x-range: {strict: true}, description: "overrides task_space.row_span_mm [mm]"}
            height_above_ground_mm: {type: array, items: {type: number}, minItems: 2, maxItems: 2,
                                     x-range: {strict: true, minimum: 0}, description: "overrides task_space.height_above_ground_mm [mm]"}
            base_height_mm: {type: number, description: "overrides task_space.base_height_mm [mm]"}
            opening_deg: {type: array, items: {type: number}, minItems: 2, maxItems: 2,
                          x-range: {strict: true, minimum: 0, maximum: 180}, description: "overrides task_space.opening_deg [deg]"}
            n_opening: {type: integer, minimum: 1, maximum: 181, description: "overrides task_space.n_opening"}
            n_azimuth: {type: integer, minimum: 1, maximum: 720, description: "overrides task_space.n_azimuth"}
            azimuth_deg: {type: array, items: {type: number}, minItems: 2, maxItems: 2, x-range: {strict: true}, description: "overrides task_space.azimuth_deg [deg]"}
        description: "name -> task_space fields it overrides (ranges checked like task_space)"
  paper:
    description: "the paper's published numbers, shown beside ours in the summary and the figures (Ma et al. 2024)"
    type: object
    additionalProperties: false
    default: {}
    properties:
      d1max_mm: {type: number, default: 953.149, description: "the paper's designed slide length d1max (Section 4) [mm]"}
      d4max_mm: {type: number, default: 632.320, description: "the paper's designed telescope length d4max [mm]"}
      v_pct: {type: number, minimum: 0, maximum: 100, default: 89.98, description: "the paper's reachability v at its design [%]"}
      v_fig8_pct: {type: number, minimum: 0, maximum: 100, default: 89.94, description: "the reachability printed with Fig. 8 [%]"}
      fig7_plateau_pct: {type: number, minimum: 0, maximum: 100, default: 88.15, description: "the plateau of v in the paper's Fig. 7 sweep [%]"}
      fig7_plateau_from_mm: {type: number, minimum: 0, default: 895, description: "start of that plateau along the swept length [mm]"}
      fig7_plateau_to_mm: {type: number, minimum: 0, default: 970, description: "end of that plateau [mm]"}
  motions:
    type: object
    additionalProperties: false
    default: {}
    description: >
      Motions of the PRRPR arm at the paper's design pruning a seeded sample of reachable branches
      with their posture-optimal IK solutions (home, then per branch pre-approach, cut, pre-approach).
    properties:
      n_trajectories: {type: integer, minimum: 1, maximum: 1000, default: 3, description: "trajectories planned (one FMU co-simulation each)"}
      branches_per_trajectory: {type: integer, minimum: 1, maximum: 1000, default: 5, description: "seeded reachable branches cut per trajectory"}
      pre_approach_m: {type: number, minimum: 0, maximum: 1, default: 0.05,
                       description: "pre-approach point this far back along the approach axis (tool z) [m]"}
      min_segment_s: {type: number, exclusiveMinimum: 0, maximum: 60, default: 0.5,
                      description: "shortest quintic segment [s]; longer where the limits need it"}
      dt_s: {type: number, minimum: 1.0e-4, maximum: 0.1, default: 0.01, description: "sample step of the trajectory tables [s]"}
      collision:
        type: object
        additionalProperties: false
        default: {}
        description: >
          the approach among the branches (beyond the paper): each sampled branch is a capsule from the
          cut point D back towards the main stem; only forms whose cut and pre-approach postures keep the
          margin from their own branch (arm file collision block) are sampled, each trajectory's branches
          are its scene, and every straight segment entering one is planned around it (native OMPL)
        properties:
          use: {type: boolean, default: true, description: "check and plan the motions among the branches (false: straight segments, no clearance)"}
          branch_radius_m: {type: number, exclusiveMinimum: 0, maximum: 0.1, default: 0.005, description: "radius of a lateral branch [m] (assumption: 10 mm branches)"}
          branch_length_m: {type: number, exclusiveMinimum: 0, maximum: 2, default: 0.1, description: "the branch from D back along -l towards the main stem [m] (assumption)"}
          margin_m: {type: number, minimum: 0, maximum: 0.1, default: 0.005, description: "clearance the arm's bodies keep from the branches [m]"}
          planner: {enum: [RRT, LazyRRT, RRTConnect, KPIECE, BKPIECE, LBKPIECE, EST, SBL], default: RRTConnect, description: "OMPL planner of the colliding segments"}
          resolution_rad: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.02, description: "joint-space step of the segment checks (rad, m)"}
          max_checks: {type: integer, minimum: 100, maximum: 100000000, default: 200000, description: "validity checks per planned segment"}
          max_samples: {type: integer, minimum: 100, maximum: 100000000, default: 100000, description: "states the planner may sample per segment"}
          time_limit_s: {type: number, exclusiveMinimum: 0, maximum: 3600, default: 20, description: "wall-time safety cap per segment [s]"}
      torque_limits:
        type: object
        additionalProperties: false
        default: {}
        description: >
          torque-aware timing: each segment is lengthened until every joint torque (inverse dynamics
          of the arm file's inertial data, payload included) stays within margin x the motors' limit
        properties:
          use: {type: boolean, default: false, description: "lengthen each segment for the torque limits too (off: kinematic limits only)"}
          margin: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.8, description: "fraction of the torque limit a segment may use"}
          which: {enum: [peak, rated], default: peak, description: "the motors' peak or rated joint torque (arm file dynamics.motors) [N m, N prismatic]"}
          samples: {type: integer, minimum: 3, maximum: 100000, default: 101, description: "torque samples per segment, uniform in normalised time"}
      limits:
        type: object
        additionalProperties: false
        default: {}
        description: joint and tool limits every timed segment keeps (margin x limit)
        properties:
          revolute:
            description: "limits of every revolute joint"
            type: object
            additionalProperties: false
            default: {}
            properties:
              velocity: {type: number, exclusiveMinimum: 0, maximum: 100, default: 2.0, description: "largest speed of a revolute joint [rad/s]"}
              acceleration: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 8.0, description: "largest acceleration of a revolute joint [rad/s^2]"}
          prismatic:
            description: "limits of every prismatic joint"
            type: object
            additionalProperties: false
            default: {}
            properties:
              velocity: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.5, description: "largest speed of a prismatic joint [m/s]"}
              acceleration: {type: number, exclusiveMinimum: 0, maximum: 100, default: 2.0, description: "largest acceleration of a prismatic joint [m/s^2]"}
          tool_speed_m_s: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.5, description: "tool speed limit [m/s]"}
          margin: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.9, description: "fraction of every limit a segment may use"}
