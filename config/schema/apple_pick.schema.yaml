$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Study apple_pick (Guo et al., INMATEH 71, 2023; seed 002): analytic IK, Monte Carlo
  and dexterous workspace, orchard task model, quintic picking trajectories and checks.
  Lengths in m, angles in deg unless the field name says rad, times in s.
type: object
additionalProperties: false
default: {}
$defs:
  range:
    type: array
    items: {type: number}
    minItems: 2
    maxItems: 2
  six:
    type: array
    items: {type: number, exclusiveMinimum: 0}
    minItems: 6
    maxItems: 6
properties:
  arm:
    type: string
    default: apple6
    description: arm file (casadi_models/arms/<arm>.yaml); must have the UR-type structure of Table 2
  base_height_m:
    type: number
    minimum: 0
    maximum: 3
    default: 1.5
    description: height of the arm base frame above the ground [m] (not stated in the paper)
  workspace:
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_samples: {type: integer, minimum: 1000, maximum: 20000000, default: 300000, description: Monte Carlo FK samples}
      n_samples_hypothesis: {type: integer, minimum: 1000, maximum: 20000000, default: 300000, description: samples per extent hypothesis}
      plot_points: {type: integer, minimum: 100, maximum: 200000, default: 20000, description: points drawn in the figures}
      paper_span_m:
        type: object
        additionalProperties: false
        required: [x, y, z]
        default: {x: 1.4, y: 1.8, z: 2.0}
        properties:
          x: {type: number, exclusiveMinimum: 0}
          y: {type: number, exclusiveMinimum: 0}
          z: {type: number, exclusiveMinimum: 0}
      hypotheses:
        type: array
        minItems: 1
        default: [{name: "Table 2 ranges"}]
        items:
          type: object
          additionalProperties: false
          required: [name]
          properties:
            name: {type: string, minLength: 1}
            joint_limits_deg:
              type: object
              additionalProperties: false
              patternProperties:
                "^[1-6]$": {$ref: "#/$defs/range", x-range: {strict: true}}
              description: joint number (1-6) -> [lower, upper] in deg
            tool_length_m: {type: number, minimum: 0, maximum: 1, default: 0.0}
  dexterous:
    type: object
    additionalProperties: false
    default: {}
    properties:
      grid_step_m: {type: number, minimum: 0.01, maximum: 0.5, default: 0.05}
      cone_half_angle_deg: {type: number, minimum: 0, maximum: 90, default: 15}
      n_ring: {type: integer, minimum: 0, maximum: 64, default: 8}
      min_directions: {type: integer, minimum: 1, maximum: 65, default: 9}
  orchard:
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_apples: {type: integer, minimum: 1, maximum: 1000, default: 40}
      base_to_canopy_m: {type: number, minimum: 0, maximum: 3, default: 0.4}
      crown_centre_x_m: {type: number, minimum: -3, maximum: 3, default: 0.3}
      crown_base_height_m: {type: number, minimum: 0, maximum: 3, default: 0.5}
      tree_height_m: {$ref: "#/$defs/range", x-range: {exclusiveMinimum: 0}, default: [2.5, 3.0]}
      row_spacing_m: {$ref: "#/$defs/range", x-range: {exclusiveMinimum: 0}, default: [3.0, 4.0]}
      crown_width_m: {$ref: "#/$defs/range", x-range: {exclusiveMinimum: 0}, default: [1.0, 1.5]}
      crown_thickness_m: {$ref: "#/$defs/range", x-range: {exclusiveMinimum: 0}, default: [0.5, 1.0]}
      fruit_height_m: {$ref: "#/$defs/range", x-range: {minimum: 0}, default: [0.6, 2.6]}
      fruit_depth_m: {$ref: "#/$defs/range", x-range: {minimum: 0}, default: [0.0, 0.4]}
      gripper_horizontal_m: {$ref: "#/$defs/range", x-range: {minimum: 0}, default: [0.0, 1.5]}
      gripper_vertical_m: {$ref: "#/$defs/range", x-range: {minimum: 0}, default: [0.5, 2.8]}
      approach_cone_deg: {type: number, minimum: 0, maximum: 80, default: 30, description: half-angle of the candidate approach directions about the horizontal into the crown}
      approach_rings: {type: integer, minimum: 1, maximum: 10, default: 2, description: rings of 8 candidate directions inside that cone}
      pre_pick_clearance_m: {type: number, minimum: 0, maximum: 1, default: 0.1}
      safe_clearance_m: {type: number, minimum: 0, maximum: 1, default: 0.15}
      keep_out_margin_m: {type: number, minimum: 0, maximum: 0.5, default: 0.0}
  two_apple:
    type: object
    additionalProperties: false
    default: {}
    properties:
      apples:
        type: array
        minItems: 2
        maxItems: 2
        items: {type: array, items: {type: number}, minItems: 3, maxItems: 3}
        default: [[0.5, 0.1, 1.2], [0.45, 0.15, 1.9]]
        description: "[x along the row, depth behind the crown face, z above ground] in m"
  trajectory:
    type: object
    additionalProperties: false
    default: {}
    properties:
      segment_duration_s: {type: number, exclusiveMinimum: 0, maximum: 60, default: 2.0}
      dt_s: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.01}
      limit_margin:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.95
        description: >
          the *_timed sequences stretch each segment (never below segment_duration_s) until
          its peak joint speed, acceleration and tool speed are within this fraction of
          apple_pick.limits
      torque_limits:
        type: object
        additionalProperties: false
        default: {}
        description: >
          torque-aware timing: each segment of the *_timed sequences is lengthened until every joint torque (inverse dynamics
          of the arm file's inertial data, payload included) stays within margin x the motors' limit
        properties:
          use: {type: boolean, default: false}
          margin: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.8, description: "fraction of the torque limit a segment may use"}
          which: {enum: [peak, rated], default: peak, description: "the motors' peak or rated joint torque (arm file dynamics.motors) [N m, N prismatic]"}
          samples: {type: integer, minimum: 3, maximum: 100000, default: 101, description: "torque samples per segment, uniform in normalised time"}
  limits:
    type: object
    additionalProperties: false
    default: {}
    properties:
      max_joint_speed_rad_s: {$ref: "#/$defs/six", default: [2.0, 2.0, 2.0, 2.0, 2.0, 2.0]}
      max_joint_accel_rad_s2: {$ref: "#/$defs/six", default: [8.0, 8.0, 8.0, 8.0, 8.0, 8.0]}
      max_tool_speed_m_s: {type: number, exclusiveMinimum: 0, maximum: 10, default: 1.5}
  ik_check:
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_poses: {type: integer, minimum: 10, maximum: 1000000, default: 2000}
      n_numeric: {type: integer, minimum: 1, maximum: 100000, default: 200}
      tolerance_m: {type: number, exclusiveMinimum: 0, maximum: 1.0e-3, default: 1.0e-9}
      numeric_match_rad: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 1.0e-4}
