$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Study tomato_harvest (Peng et al., Plants 2024, 13, 3211): task-space
  sampling of tomato picking models, posture-free picking reachability, NSGA-II over
  the arm lengths d1, d3, d5, d7 and the validation of Section 3. Lengths in mm and
  angles in deg (as in the paper) unless the field name says otherwise.
type: object
additionalProperties: false
default: {}
$defs:
  range:
    type: array
    items: {type: number}
    minItems: 2
    maxItems: 2
  design:
    type: object
    additionalProperties: false
    required: [d1, d3, d5, d7]
    properties:
      d1: {type: number, exclusiveMinimum: 0, maximum: 2000, description: "d1: base to shoulder along the joint-1 axis [mm]"}
      d3: {type: number, exclusiveMinimum: 0, maximum: 2000, description: "d3: upper-arm length [mm]"}
      d5: {type: number, exclusiveMinimum: 0, maximum: 2000, description: "d5: forearm length [mm]"}
      d7: {type: number, exclusiveMinimum: 0, maximum: 2000, description: "d7: wrist to tool point, the 175 mm cutting end-effector included (Eq. 14) [mm]"}
properties:
  arm:
    type: string
    default: tomato7
    description: arm file with design variables d1, d3, d5, d7 (casadi_models/arms/<arm>.yaml)
  task_space:
    description: "seeded tomato picking models (Peng et al. 2024, Section 2.2): crossing points of stem and peduncle drawn in a box, a main stem and uniform peduncle endpoints per bunch, peduncles selected per region (poses.parquet)"
    type: object
    additionalProperties: false
    default: {}
    properties:
      workspace_mm:
        description: "the box of the crossing points in the arm's base frame (x along the row, y away from the arm, z up) [mm]"
        type: object
        additionalProperties: false
        default: {x: [-200, 200], y: [500, 700], z: [497, 977]}
        required: [x, y, z]
        properties:
          x: {$ref: "#/$defs/range", x-range: {strict: true}, description: "crossing-point range along X (along the row) [mm]"}
          y: {$ref: "#/$defs/range", x-range: {strict: true}, description: "crossing-point range along Y (distance from the arm) [mm]"}
          z: {$ref: "#/$defs/range", x-range: {strict: true}, description: "crossing-point range along Z (height above the base) [mm]"}
      n_models: {type: integer, minimum: 1, maximum: 100000, default: 100, description: tomato picking models (bunches)}
      n_endpoints: {type: integer, minimum: 16, maximum: 1000000, default: 1000, description: uniform peduncle endpoints per bunch}
      stem_angle_deg: {$ref: "#/$defs/range", x-range: {minimum: 0, maximum: 180}, default: [30, 60], description: "range of the main-stem angle to +X, drawn uniformly per bunch (Peng et al. 2024, Section 2.1.3) [deg]"}
      stem_azimuth_deg: {$ref: "#/$defs/range", x-range: {minimum: -180, maximum: 180}, default: [90, 90], description: "azimuth of the stem about +X from +Y (90 = in the row plane x-z, pointing up)"}
      stem_vector_mm: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 30, description: "length |AB| of the main-stem vector from the crossing point A (Section 2.1.3) [mm]"}
      picking_offset_mm: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 10, description: "|AO|, picking point from the crossing point"}
      peduncle_vector_mm: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 20, description: "length |OC| of the peduncle vector from the picking point O (Section 2.1.3) [mm]"}
      min_angle_to_stem_deg: {type: number, minimum: 0, maximum: 89, default: 20, description: peduncles closer than this to the stem axis are unreasonable}
      region_counts:
        type: array
        items: {type: integer, minimum: 0, maximum: 1000}
        minItems: 4
        maxItems: 4
        default: [2, 2, 1, 11]
        description: peduncles selected per bunch from regions I (front), II (back), III (left), IV (right)
      max_redraws: {type: integer, minimum: 0, maximum: 100000, default: 1000, description: crossing points redrawn when a region has too few candidates}
  picking:
    description: "posture-free picking IK: the tool frame may turn about its y axis by a free angle, searched in widening bands (the continuous version of the paper's Algorithm 1); gives sigma (Eq. 11), L (Eq. 12) and the reachability (Eq. 15)"
    type: object
    additionalProperties: false
    default: {}
    properties:
      acceptable_deg: {$ref: "#/$defs/range", x-range: {strict: true, minimum: 0, maximum: 180}, default: [60, 120], description: angle between tool Z and peduncle counted as reachable (Eq. 15)}
      bands_deg:
        type: array
        items: {type: number, minimum: 0, maximum: 90}
        minItems: 1
        default: [0, 10, 20, 30, 60, 90]
        description: widening bounds of |eps| = |90 - alpha| tried in turn (last = search limit)
      restarts: {type: integer, minimum: 0, maximum: 1000, default: 3, description: "seeded random IK restarts per target and search band"}
      max_iter: {type: integer, minimum: 1, maximum: 10000, default: 40, description: "Levenberg-Marquardt iterations per start of the IK engine"}
      tol_pos_mm: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.01, description: "position tolerance of a solved pose [mm]"}
      tol_rot_deg: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.001, description: "orientation tolerance of a solved pose [deg]"}
      discrete_step_deg: {type: number, exclusiveMinimum: 0, maximum: 30, default: 2, description: step of Algorithm 1's discrete alpha search}
  nsga2:
    description: "seeded NSGA-II (pymoo) over d1, d3, d5, d7 within the arm file's design-variable bounds, objectives sigma and L"
    type: object
    additionalProperties: false
    default: {}
    properties:
      pop_size: {type: integer, minimum: 4, maximum: 100000, default: 300, description: "population size per generation"}
      n_gen: {type: integer, minimum: 1, maximum: 10000, default: 10, description: "generations run"}
      pc: {type: number, minimum: 0, maximum: 1, default: 0.9, description: SBX crossover probability}
      pm: {type: number, minimum: 0, maximum: 1, default: 0.1, description: polynomial mutation probability per variable}
      eta_c: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 15, description: "SBX crossover distribution index (larger: children closer to their parents)"}
      eta_m: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 20, description: "polynomial-mutation distribution index"}
  choice:
    description: "how the chosen design (optimum.json) is picked from the final front"
    type: object
    additionalProperties: false
    default: {}
    properties:
      rule: {enum: [weighted_sum, min_sigma], default: weighted_sum, description: "weighted_sum: smallest weight_L x normalised L + (1 - weight_L) x normalised sigma (the paper's lambda = 0.3); min_sigma: smallest sigma (ties: smaller L)"}
      weight_L: {type: number, minimum: 0, maximum: 1, default: 0.3, description: weight of normalised L (1 - weight on normalised sigma)}
  designs_mm:
    description: "designs evaluated beside ours in compare.json (Peng et al. 2024, Table 2) [mm]"
    type: object
    additionalProperties: false
    default: {}
    properties:
      initial: {$ref: "#/$defs/design", default: {d1: 341.5, d3: 394.0, d5: 366.0, d7: 400.3}, description: "the paper's initial design (before optimisation) [mm]"}
      paper_optimum: {$ref: "#/$defs/design", default: {d1: 122.3, d3: 363.3, d5: 600.0, d7: 287.0}, description: "the paper's optimised design [mm]"}
  validation:
    description: "the paper's Section 3 validation: Fig. 7 one-length sweeps, Fig. 8 sphere points, Fig. 9 / Table 4 workspace traversal (validation.json and its CSVs)"
    type: object
    additionalProperties: false
    default: {}
    properties:
      sweep_points: {type: integer, minimum: 2, maximum: 1000, default: 21, description: "evenly spaced values per one-length sweep (Fig. 7)"}
      sweep_mm:
        description: "range of each length in its sweep, the other lengths at our optimum [mm]"
        type: object
        additionalProperties: false
        default: {d1: [100, 600], d3: [100, 500], d5: [100, 700], d7: [275, 300]}
        required: [d1, d3, d5, d7]
        properties:
          d1: {$ref: "#/$defs/range", x-range: {strict: true, minimum: 1.0e-3, maximum: 2000}, description: "sweep range of d1 [mm]"}
          d3: {$ref: "#/$defs/range", x-range: {strict: true, minimum: 1.0e-3, maximum: 2000}, description: "sweep range of d3 [mm]"}
          d5: {$ref: "#/$defs/range", x-range: {strict: true, minimum: 1.0e-3, maximum: 2000}, description: "sweep range of d5 [mm]"}
          d7: {$ref: "#/$defs/range", x-range: {strict: true, minimum: 1.0e-3, maximum: 2000}, description: "sweep range of d7 [mm]"}
      sphere_vectors: {type: integer, minimum: 16, maximum: 1000000, default: 3000, description: uniform peduncle vectors per Fig. 8 point}
      sphere_stem_angle_deg: {type: number, minimum: 0, maximum: 90, default: 45, description: "main-stem angle to +X at the Fig. 8 points (stem in the row plane) [deg]"}
      traversal_step_mm: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 40, description: grid step of the Fig. 9 workspace traversal}
  motions:
    type: object
    additionalProperties: false
    default: {}
    description: >
      Motions of the chosen design (optimum.json) picking a seeded sample of bunches, one
      trajectory per bunch (home, then per peduncle pre-approach, pick, pre-approach), for the FMU check.
    properties:
      n_bunches: {type: integer, minimum: 1, maximum: 1000, default: 4, description: "bunches sampled (one trajectory each)"}
      picks_per_bunch: {type: integer, minimum: 1, maximum: 1000, default: 4, description: "peduncles sampled per bunch"}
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
          the picking motions among the plant (beyond the paper, which plans no motions): each bunch's
          main stem is a capsule through its crossing point A; a pick or pre-approach posture whose bodies
          (arm file collision block) come closer than the margin gets further IK starts, and every straight
          segment that enters the stem is planned around it with the native OMPL driver (pipeline/toolkit/planning.py)
        properties:
          use: {type: boolean, default: true, description: "check and plan the motions against the stems (false: straight segments, no clearance)"}
          stem_radius_m: {type: number, exclusiveMinimum: 0, maximum: 0.1, default: 0.006, description: "radius of the main stem [m] (assumption: 12 mm stems)"}
          stem_length_m: {type: number, exclusiveMinimum: 0, maximum: 2, default: 0.15, description: "the stem reaches this far either side of the crossing point A along the stem direction [m]"}
          margin_m: {type: number, minimum: 0, maximum: 0.1, default: 0.005, description: "clearance the arm's bodies keep from the stem [m]"}
          tries: {type: integer, minimum: 0, maximum: 1000, default: 8, description: "further seeded IK starts for a pick whose posture collides"}
          planner: {enum: [RRT, LazyRRT, RRTConnect, KPIECE, BKPIECE, LBKPIECE, EST, SBL], default: RRTConnect, description: "OMPL planner of the colliding segments"}
          resolution_rad: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.02, description: "joint-space step of the segment checks [rad]"}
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
