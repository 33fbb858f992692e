$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Study apple_pick (Guo et al., INMATEH 71, 2023): analytic IK, Monte Carlo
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
    description: "Monte Carlo workspace of the arm (rule apple_workspace): tool points of joint vectors drawn uniformly within the joint limits, their X/Y/Z spans in the base frame beside the paper's Fig. 5, and the extent hypotheses."
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_samples: {type: integer, minimum: 1000, maximum: 20000000, default: 300000, description: "joint vectors drawn uniformly within the joint limits whose tool points make the Monte Carlo workspace"}
      n_samples_hypothesis: {type: integer, minimum: 1000, maximum: 20000000, default: 300000, description: samples per extent hypothesis}
      plot_points: {type: integer, minimum: 100, maximum: 200000, default: 20000, description: points drawn in the figures}
      paper_span_m:
        description: "the paper's workspace spans along the base frame's X, Y and Z (Guo et al. 2023, Fig. 5: about 1.4, 1.8 and 2.0 m), compared with our Monte Carlo spans [m]"
        type: object
        additionalProperties: false
        required: [x, y, z]
        default: {x: 1.4, y: 1.8, z: 2.0}
        properties:
          x: {type: number, exclusiveMinimum: 0, description: "the paper's span along the base X axis [m]"}
          y: {type: number, exclusiveMinimum: 0, description: "the paper's span along the base Y axis [m]"}
          z: {type: number, exclusiveMinimum: 0, description: "the paper's span along the base Z axis (vertical) [m]"}
      hypotheses:
        description: "readings of the paper's workspace, each a Monte Carlo run with its own joint ranges and tool length; the reading closest to the paper's spans is reported as best_hypothesis in workspace.json"
        type: array
        minItems: 1
        default: [{name: "Table 2 ranges"}]
        items:
          type: object
          additionalProperties: false
          required: [name]
          properties:
            name: {type: string, minLength: 1, description: "label of the reading, shown in workspace_extents.csv and the summary"}
            joint_limits_deg:
              type: object
              additionalProperties: false
              patternProperties:
                "^[1-6]$": {$ref: "#/$defs/range", x-range: {strict: true}, description: "[lower, upper] of joint 1-6 in this reading (replaces the arm file's range) [deg]"}
              description: joint number (1-6) -> [lower, upper] in deg
            tool_length_m: {type: number, minimum: 0, maximum: 1, default: 0.0, description: "the tool point moved this far along the approach axis z6 beyond the DH tool point (a gripper length) [m]"}
  dexterous:
    description: "the dexterous workspace (our definition, the paper gives none): grid cells that the closed-form IK reaches with enough of a cone of gripper approach directions into the crown"
    type: object
    additionalProperties: false
    default: {}
    properties:
      grid_step_m: {type: number, minimum: 0.01, maximum: 0.5, default: 0.05, description: "edge of a grid cell; the Monte Carlo workspace's bounding box and the orchard target volume are gridded with it [m]"}
      cone_half_angle_deg: {type: number, minimum: 0, maximum: 90, default: 15, description: "tilt of the ring directions from the horizontal direction into the crown [deg]"}
      n_ring: {type: integer, minimum: 0, maximum: 64, default: 8, description: "directions on the ring around the nominal one (the cone has 1 + n_ring directions)"}
      min_directions: {type: integer, minimum: 1, maximum: 65, default: 9, description: "a cell is dexterous when at least this many of the 1 + n_ring directions are reachable (at most 1 + n_ring)"}
  orchard:
    description: "the seeded orchard task model (world frame: x along the row, crown on the -y side, z up from the ground): one box-shaped crown with fruit inside, drawn in the paper's ranges"
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_apples: {type: integer, minimum: 1, maximum: 1000, default: 40, description: "seeded orchard apples visited by the orchard picking sequence (nearest first from the home posture)"}
      base_to_canopy_m: {type: number, minimum: 0, maximum: 3, default: 0.4, description: "horizontal distance from the arm's base axis to the crown face (not stated in the paper) [m]"}
      crown_centre_x_m: {type: number, minimum: -3, maximum: 3, default: 0.3, description: "centre of the crown along the row, ahead of the base [m]"}
      crown_base_height_m: {type: number, minimum: 0, maximum: 3, default: 0.5, description: "height of the crown's lower face above the ground [m]"}
      tree_height_m: {$ref: "#/$defs/range", x-range: {exclusiveMinimum: 0}, default: [2.5, 3.0], description: "range of the tree height (the crown's top), drawn uniformly per crown (Guo et al. 2023, Section 2) [m]"}
      row_spacing_m: {$ref: "#/$defs/range", x-range: {exclusiveMinimum: 0}, default: [3.0, 4.0], description: "the paper's row spacing; recorded in the config only (the model has one crown face, the next row is not modelled) [m]"}
      crown_width_m: {$ref: "#/$defs/range", x-range: {exclusiveMinimum: 0}, default: [1.0, 1.5], description: "range of the crown width along the row, drawn uniformly [m]"}
      crown_thickness_m: {$ref: "#/$defs/range", x-range: {exclusiveMinimum: 0}, default: [0.5, 1.0], description: "range of the crown thickness away from its face, drawn uniformly [m]"}
      fruit_height_m: {$ref: "#/$defs/range", x-range: {minimum: 0}, default: [0.6, 2.6], description: "range of the fruit centre's height above the ground, drawn uniformly [m]"}
      fruit_depth_m: {$ref: "#/$defs/range", x-range: {minimum: 0}, default: [0.0, 0.4], description: "range of the fruit centre's depth behind the crown face, drawn uniformly [m]"}
      gripper_horizontal_m: {$ref: "#/$defs/range", x-range: {minimum: 0}, default: [0.0, 1.5], description: "the paper's horizontal working space, read as the span along the row centred on the crown; bounds the target volume of the dexterity check [m]"}
      gripper_vertical_m: {$ref: "#/$defs/range", x-range: {minimum: 0}, default: [0.5, 2.8], description: "the paper's vertical working space, read as height above the ground; bounds the target volume [m]"}
      approach_cone_deg: {type: number, minimum: 0, maximum: 80, default: 30, description: half-angle of the candidate approach directions about the horizontal into the crown}
      approach_rings: {type: integer, minimum: 1, maximum: 10, default: 2, description: rings of 8 candidate directions inside that cone}
      pre_pick_clearance_m: {type: number, minimum: 0, maximum: 1, default: 0.1, description: "the pre-pick pose Pr lies on the approach line this far outside the crown face [m]"}
      safe_clearance_m: {type: number, minimum: 0, maximum: 1, default: 0.15, description: "the safe point H lies on the plane this far outside the crown face [m]"}
      keep_out_margin_m: {type: number, minimum: 0, maximum: 0.5, default: 0.0, description: "the crown's keep-out box is the crown grown by this margin on every side; tool samples inside it are listed as violations [m]"}
  two_apple:
    description: "the paper's two-apple picking sequence (Fig. 7): H0 -> Pr1 -> P1 -> Pr1 -> H -> Pr2 -> P2 -> Pr2 -> H0"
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
    description: "timing of the jtraj quintic segments of every picking sequence"
    type: object
    additionalProperties: false
    default: {}
    properties:
      segment_duration_s: {type: number, exclusiveMinimum: 0, maximum: 60, default: 2.0, description: "duration of every quintic segment of the untimed sequences, and the shortest of the *_timed ones (the paper: 2 s) [s]"}
      dt_s: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.01, description: "sample step of the trajectory tables (at most segment_duration_s) [s]"}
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
          use: {type: boolean, default: false, description: "lengthen the *_timed segments for the torque limits too (off: kinematic limits only)"}
          margin: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.8, description: "fraction of the torque limit a segment may use"}
          which: {enum: [peak, rated], default: peak, description: "the motors' peak or rated joint torque (arm file dynamics.motors) [N m, N prismatic]"}
          samples: {type: integer, minimum: 3, maximum: 100000, default: 101, description: "torque samples per segment, uniform in normalised time"}
  limits:
    description: "speed and acceleration limits of the picking arm (not published; typical of small 6R arms), checked on every sequence and kept by the *_timed ones"
    type: object
    additionalProperties: false
    default: {}
    properties:
      max_joint_speed_rad_s: {$ref: "#/$defs/six", default: [2.0, 2.0, 2.0, 2.0, 2.0, 2.0], description: "largest joint speed, per joint 1-6 [rad/s]"}
      max_joint_accel_rad_s2: {$ref: "#/$defs/six", default: [8.0, 8.0, 8.0, 8.0, 8.0, 8.0], description: "largest joint acceleration, per joint 1-6 [rad/s^2]"}
      max_tool_speed_m_s: {type: number, exclusiveMinimum: 0, maximum: 10, default: 1.5, description: "largest speed of the tool point (the paper's arm speed setting: 1.5 m/s) [m/s]"}
  ik_check:
    description: "the closed-form IK (all 8 branches, pipeline/apple_pick/analytic_ik.py) checked by FK round trips and against the numeric IK engine (ik_check.json)"
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_poses: {type: integer, minimum: 10, maximum: 1000000, default: 2000, description: "random joint vectors within the limits whose FK poses are solved by the closed form"}
      n_numeric: {type: integer, minimum: 1, maximum: 100000, default: 200, description: "of those poses, how many are also solved by the numeric IK (casadi_models.ik.solve_ik from seeded random starts)"}
      tolerance_m: {type: number, exclusiveMinimum: 0, maximum: 1.0e-3, default: 1.0e-9, description: "largest FK round-trip error allowed, position [m] and rotation-matrix entry [1]"}
      numeric_match_rad: {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 1.0e-4, description: "a numeric solution matches a closed-form branch when every joint is within this angle (modulo 2 pi) [rad]"}
