$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Study vine_prune (Molaei & Ghatrehsamani, AgriEngineering 2022): task-space
  bounds on l2 + l3 (Eq. 2-4), global translational manipulability and isotropy of the
  4R arm section (Eq. 5-16), NSGA-II design optimisation (Eq. 17-20), workspace and
  cut-point reachability of the 7R Prubot (Section 10). Lengths in m, angles in deg.
type: object
additionalProperties: false
default: {}
$defs:
  range:
    type: array
    items: {type: number}
    minItems: 2
    maxItems: 2
  positive: {type: number, exclusiveMinimum: 0, maximum: 100}
  isotropy_weighting:
    enum: [volume, uniform, workspace]
    description: "volume: Eq. 12-14 with |Det J| = sqrt(det(J J^T)); uniform: plain joint-box mean; workspace: Gosselin-Angeles workspace mean, dW = |det dp/d(q2,q3,q4)| dq"
  manipulability_form:
    enum: [paper, gosselin, workspace_mean]
    description: "paper: joint-box mean of det(J J^T) (the form of Eq. 15); gosselin: Eq. 12-14 with P = w; workspace_mean: Gosselin-Angeles workspace mean of det(J J^T), dW = |det dp/d(q2,q3,q4)| dq"
  breakpoints:
    type: object
    additionalProperties: false
    patternProperties:
      "^[1-4]$": {type: array, items: {type: number, minimum: -360, maximum: 360}, description: "angles of this joint where an integrand has a kink; the quadrature splits its interval there [deg]"}
    description: joint (1-4) -> angles where the integrands have kinks (singular postures)
properties:
  arm_section:
    type: string
    default: prubot_arm4
    description: the 4R arm section of Table 2 (design variables l2, l3)
  arm:
    type: string
    default: prubot7
    description: the 7R Prubot of Table 1 (design variables l2, l3)
  task_space:
    description: "the vine task space of Eq. 2-4 (Section 3): the bounds on l2 + l3 from the trellis dimensions [m]"
    type: object
    additionalProperties: false
    default: {}
    properties:
      A_m: {type: number, exclusiveMinimum: 0, maximum: 5, default: 1.0, description: "height of trellis wire 1 above the ground, A of Eq. 2 [m]"}
      B_m: {type: number, exclusiveMinimum: 0, maximum: 5, default: 1.0, description: wire 1 to the cane cut-points O2}
      R_m: {type: number, exclusiveMinimum: 0, maximum: 5, default: 0.8, description: "horizontal distance from the shoulder to the trunk used for the design bounds, R of Eq. 3 [m]"}
      rounding_m: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.1, description: the lower bound is the reach rounded up to this step}
      margin_m: {type: number, minimum: 0, maximum: 2, default: 0.1, description: upper bound = lower bound + margin}
  indices:
    description: "global translational manipulability and isotropy of the 4R arm section (Eq. 5-16): composite Gauss-Legendre quadrature over joints 2-4 with a seeded Monte Carlo cross-check, Eq. 15's a, b fitted (indices.json, ratio_table.csv)"
    type: object
    additionalProperties: false
    default: {}
    properties:
      nodes_per_interval: {type: integer, minimum: 2, maximum: 200, default: 20, description: Gauss-Legendre nodes per joint sub-interval}
      breakpoints_deg:
        type: object
        additionalProperties: false
        default: {"2": [0], "4": [-90, 90]}
        patternProperties:
          "^[1-4]$": {type: array, items: {type: number, minimum: -360, maximum: 360}, description: "angles of this joint where an integrand has a kink; the quadrature splits its interval there [deg]"}
        description: joint (1-4) -> angles where the integrands have kinks (singular postures)
      n_monte_carlo: {type: integer, minimum: 100, maximum: 100000000, default: 200000, description: "seeded joint samples of the Monte Carlo cross-check of the quadrature"}
      fit_grid: {type: integer, minimum: 3, maximum: 50, default: 7, description: "points per axis of the (l2, l3) grid for the Eq. 15 fit"}
      n_ratios: {type: integer, minimum: 5, maximum: 5000, default: 161, description: log-spaced l3/l2 values of the index tables}
      isotropy_weighting: {$ref: "#/$defs/isotropy_weighting", default: volume}
      manipulability_form: {$ref: "#/$defs/manipulability_form", default: paper}
      paper_a: {type: number, default: 0.216436574907681, description: "the paper's Eq. 15 coefficient a (printed), compared with our fit"}
      paper_b: {type: number, default: 0.365860471299765, description: "the paper's Eq. 15 coefficient b (printed)"}
  readings:
    type: array
    default: []
    description: named readings of the paper computed and reported beside the default (issue 13)
    items:
      type: object
      additionalProperties: false
      required: [name]
      properties:
        name: {type: string, pattern: "^[a-z][a-z0-9_]*$", description: "name of the reading (a key in the summary's headline rows)"}
        note: {type: string, description: "what the reading assumes, printed beside its rows"}
        manipulability_form: {$ref: "#/$defs/manipulability_form"}
        isotropy_weighting: {$ref: "#/$defs/isotropy_weighting"}
        breakpoints_deg: {$ref: "#/$defs/breakpoints"}
        joint2_twist_deg: {enum: [-90, 90], description: twist of joint 2 of the 7R arm and its section}
        q4_zero_shift_deg: {type: number, minimum: -180, maximum: 180, description: "zero of the section's q4 against the 7R arm's (90: Table 2's bent elbow; 0: prubot7's straight elbow)"}
  optimisation:
    description: "the NSGA-II design optimisation of (l2, l3) (Eq. 17-20) and a dense seeded sample of feasible designs for the exact front (optimisation.json, pareto_front.csv)"
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_feasible: {type: integer, minimum: 100, maximum: 100000000, default: 1000000, description: "seeded feasible designs evaluated (the dense cloud behind Figs. 5-7)"}
      pop_size: {type: integer, minimum: 4, maximum: 100000, default: 250, description: "NSGA-II population size"}
      n_gen: {type: integer, minimum: 1, maximum: 100000, default: 150, description: "NSGA-II generations"}
      crossover_prob: {type: number, minimum: 0, maximum: 1, default: 0.8, description: "SBX crossover probability"}
      mutation_prob: {type: number, minimum: 0, maximum: 1, default: 0.5, description: "polynomial-mutation probability per variable"}
      design_bounds_m: {$ref: "#/$defs/range", x-range: {strict: true, exclusiveMinimum: 0}, default: [0.1, 1.3], description: Eq. 20 bounds on l2 and l3}
      near_design_m: {$ref: "#/$defs/range", x-range: false, default: [0.7, 0.7], description: "the chosen design (l2, l3)"}
      near_tolerance_m: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.05, description: "'approximately' l2 = l3 = 0.7: both within this distance"}
      paper_point1_m: {$ref: "#/$defs/range", x-range: false, default: [0.5553, 0.8442], description: "the paper's Pareto point 1 (l2, l3) [m]"}
      paper_point2_m: {$ref: "#/$defs/range", x-range: false, default: [0.8289, 0.5547], description: "the paper's Pareto point 2 (l2, l3) [m]"}
      paper_near_count: {type: integer, minimum: 0, default: 40, description: "the paper's count of front designs near l2 = l3 = 0.7 m, compared with ours"}
      plot_points: {type: integer, minimum: 100, maximum: 2000000, default: 200000, description: "feasible designs drawn in the figures"}
  evaluation:
    description: "the 7R Prubot at the chosen design: Monte Carlo workspace (Fig. 10) and IK reachability of seeded vine cut-points (Section 10; evaluation.json, cut_points.csv)"
    type: object
    additionalProperties: false
    default: {}
    properties:
      R_m: {type: number, exclusiveMinimum: 0, maximum: 5, default: 0.96, description: shoulder to trunk with the end-effector (Section 10)}
      shoulder_height_m: {type: number, exclusiveMinimum: 0, maximum: 5, default: 1.0, description: "shoulder height h1 above the ground (Eq. 2) [m]"}
      link_radius_m: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.1, description: "capsule radius of every link of the collision model [m]"}
      n_workspace: {type: integer, minimum: 1000, maximum: 50000000, default: 300000, description: "seeded postures of the Monte Carlo workspace"}
      plot_points: {type: integer, minimum: 100, maximum: 2000000, default: 30000, description: "workspace points drawn in the figure"}
      n_vines: {type: integer, minimum: 1, maximum: 100000, default: 100, description: "seeded vines whose cut-points are solved"}
      trunk_radius_m: {type: number, minimum: 0, maximum: 0.5, default: 0.05, description: "trunk radius of the vine model [m]"}
      head_size_m: {type: number, minimum: 0, maximum: 1, default: 0.15, description: half-size of the vine-head box of head cut-points}
      cane_lean_deg: {type: number, minimum: 0, maximum: 89, default: 30, description: largest left/right lean of a kept cane}
      cut_points_per_vine:
        description: "seeded cut-points per vine and kind"
        type: object
        additionalProperties: false
        default: {trunk: 2, head: 3, cane: 2}
        properties:
          trunk: {type: integer, minimum: 0, maximum: 100, description: "cut-points on the trunk (suckers)"}
          head: {type: integer, minimum: 0, maximum: 100, description: "cut-points in the vine-head box"}
          cane: {type: integer, minimum: 0, maximum: 100, description: "cut-points on canes"}
      approach_cone_deg: {type: number, minimum: 0, maximum: 180, default: 60, description: tool axis within this angle of the horizontal direction towards the vine}
      pre_cut_distance_m: {type: number, minimum: 0, maximum: 1, default: 0.1, description: pre-pruning point behind the cut point along the tool axis}
      path_steps: {type: integer, minimum: 1, maximum: 100, default: 5, description: IK poses on the straight pre-cut -> cut segment}
      ik_restarts: {type: integer, minimum: 0, maximum: 10000, default: 50, description: "seeded random IK restarts per cut pose"}
      attempts: {type: integer, minimum: 1, maximum: 1000, default: 8, description: "cut-pose solutions tried per cut-point (first from mid-range, then seeded random postures)"}
      paper_success_pct: {type: number, minimum: 0, maximum: 100, default: 100, description: "the paper's cut-point success rate, compared with ours [%]"}
  planning:
    type: object
    additionalProperties: false
    default: {}
    description: Section 10-11 planner comparison (Tests 1-2, Figs. 14-16) with OMPL; lengths m, angles rad unless named _deg
    properties:
      planners:
        description: "OMPL planners compared (all eight of the paper), run by the native C++ driver against the system OMPL"
        type: array
        items: {enum: [RRT, LazyRRT, RRTConnect, KPIECE, BKPIECE, LBKPIECE, EST, SBL]}
        minItems: 1
        uniqueItems: true
        default: [RRT, LazyRRT, RRTConnect, KPIECE, BKPIECE, LBKPIECE, EST, SBL]
      cut_points:
        type: object
        additionalProperties: false
        default: {left: {trunk: 2, head: 3, cane: 2}, right: {trunk: 1, head: 2, cane: 1}}
        patternProperties:
          "^(left|right)$":
            description: "cut-points planned on the left or the right side of the row, per kind"
            type: object
            additionalProperties: false
            required: [trunk, head, cane]
            properties:
              trunk: {type: integer, minimum: 0, maximum: 50, description: "trunk cut-points planned on this side"}
              head: {type: integer, minimum: 0, maximum: 50, description: "head cut-points planned on this side"}
              cane: {type: integer, minimum: 0, maximum: 2, description: kept canes' ends (two canes)}
        description: cut-points per side planned in Tests 1-2 (paper 7 left, 4 right)
      n_candidates: {type: integer, minimum: 1, maximum: 10000, default: 20, description: seeded trunk/head candidates per kind}
      kept_cane_lean_deg: {type: number, minimum: 0, maximum: 89, default: 15, description: lean of the two kept canes (obstacles; their ends are the cane cut-points)}
      goal_attempts: {type: integer, minimum: 1, maximum: 1000, default: 20, description: cut postures tried for a collision-free pre-pruning posture}
      home_point_m: {type: array, items: {type: number, minimum: -5, maximum: 5}, minItems: 3, maxItems: 3, default: [0.0, 0.5, 1.8], description: Test 2 start tool point out of the canopy (world)}
      test1_runs: {type: integer, minimum: 1, maximum: 100, default: 2, description: Test 1 repetitions per side (paper 2)}
      test2_repeats: {type: integer, minimum: 1, maximum: 100, default: 1, description: Test 2 queries per cut-point (paper 1)}
      max_checks: {type: integer, minimum: 100, maximum: 100000000, default: 50000, description: validity checks per query (reproducible termination)}
      max_samples: {type: integer, minimum: 100, maximum: 100000000, default: 20000, description: states a planner may sample per query (reproducible termination; lazy planners sample without checking)}
      time_limit_s: {type: number, exclusiveMinimum: 0, maximum: 3600, default: 30, description: "wall-time safety cap per query, counted when it fires; queries end by max_checks or max_samples [s]"}
      resolution_rad: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.05, description: "joint-space step of motion checks, rad"}
      tool_radius_m: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.05, description: capsule radius of the 0.44 m end-effector}
      self_collision: {type: boolean, default: true, description: "count collisions of the arm's capsules with each other too (false: with the scene only)"}
      scene:
        description: "the capsule model of the vine row the planners avoid [m]"
        type: object
        additionalProperties: false
        default: {}
        properties:
          head_radius_m: {type: number, minimum: 0, maximum: 1, default: 0.1, description: "radius of the vine head [m]"}
          wire_radius_m: {type: number, minimum: 0, maximum: 0.2, default: 0.005, description: "radius of the trellis wires [m]"}
          post_radius_m: {type: number, minimum: 0, maximum: 0.5, default: 0.05, description: "radius of the trellis posts [m]"}
          post_spacing_m: {type: number, exclusiveMinimum: 0, maximum: 20, default: 2.0, description: "distance between the two trellis posts, at x = +-spacing/2 [m]"}
          post_height_m: {type: number, exclusiveMinimum: 0, maximum: 5, default: 2.2, description: "height of the trellis posts [m]"}
          cane_radius_m: {type: number, minimum: 0, maximum: 0.2, default: 0.01, description: "radius of the kept canes [m]"}
      paper:
        description: "the paper's planner results (Tests 1-2, Figs. 14-16), shown beside our ranking"
        type: object
        additionalProperties: false
        default: {}
        properties:
          test1_success_pct:
            description: "planner -> the paper's Test 1 success rate [%]"
            type: object
            default: {RRT: 100, LazyRRT: 100, RRTConnect: 100, KPIECE: 25, BKPIECE: 100, LBKPIECE: 100, EST: 75, SBL: 100}
            additionalProperties: {type: number, minimum: 0, maximum: 100}
          test2_success_pct:
            description: "planner -> the paper's Test 2 success rate (only those printed) [%]"
            type: object
            default: {LazyRRT: 100, KPIECE: 72}
            additionalProperties: {type: number, minimum: 0, maximum: 100}
          best: {type: string, default: LazyRRT, description: "the planner the paper ranks best"}
          worst: {type: string, default: KPIECE, description: "the planner the paper ranks worst"}
  motions:
    type: object
    additionalProperties: false
    default: {}
    description: >
      The OMPL paths of Test 1 (run 0 of one planner, per side) time-parameterised: a jtraj quintic
      through every path waypoint, then the cut (pre-pruning posture -> cut posture -> back) per cut-point.
    properties:
      planner: {type: string, default: RRTConnect, description: "a planner of planning.planners whose Test 1 paths are used"}
      shortcut: {type: boolean, default: true,
                 description: "keep only the path waypoints needed: skip ahead while the straight joint segment is collision-free"}
      min_segment_s: {type: number, exclusiveMinimum: 0, maximum: 60, default: 0.5,
                      description: "shortest quintic segment [s]; longer where the limits need it"}
      dt_s: {type: number, minimum: 1.0e-4, maximum: 0.1, default: 0.01, description: "sample step of the trajectory tables [s]"}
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
