$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Study baselines: commercial arms (casadi_models/arms/ur5e, iiwa14, panda) on the task sets
  of tomato_harvest, apple_pick and vine_prune, beside the papers' arms. Lengths in mm.
type: object
additionalProperties: false
default: {}
$defs:
  arms:
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: string, pattern: "^[A-Za-z0-9_]+$"}
  range_mm:
    type: array
    minItems: 2
    maxItems: 2
    items: {type: number, minimum: -2000, maximum: 2000}
properties:
  tomato_harvest:
    description: "commercial 7R arms on tomato_harvest's seeded picking poses (posture-free IK in the 60-120 deg band, as the study), in the study's base frame and with a seeded search over base offsets"
    type: object
    additionalProperties: false
    default: {}
    properties:
      arms: {$ref: "#/$defs/arms", default: [iiwa14, panda], description: 7R commercial arm files}
      end_effector_mm:
        type: number
        minimum: 0
        maximum: 1000
        default: 175
        description: cutting end-effector mounted on each flange [mm] (Peng et al. 2024, Eq. 14)
      base_search:
        description: "seeded search for a better base position of each commercial arm: offsets drawn uniformly in a box, ranked by reachability on a subset of the poses"
        type: object
        additionalProperties: false
        default: {}
        properties:
          n_candidates:
            type: integer
            minimum: 0
            maximum: 1000
            default: 12
            description: seeded base offsets tried besides zero (0 = same base frame only)
          n_poses:
            type: integer
            minimum: 1
            maximum: 100000
            default: 400
            description: seeded subset of the poses on which the offsets are ranked
          offset_mm:
            description: "the box the base offsets are drawn from, per axis of the study's base frame [mm]"
            type: object
            additionalProperties: false
            default: {}
            properties:
              x: {$ref: "#/$defs/range_mm", x-range: {}, default: [-150, 150], description: "base offset range along X [mm]"}
              y: {$ref: "#/$defs/range_mm", x-range: {}, default: [-300, 100], description: "base offset range along Y [mm]"}
              z: {$ref: "#/$defs/range_mm", x-range: {}, default: [-300, 300], description: "base offset range along Z (vertical) [mm]"}
  apple_pick:
    description: "commercial 6R arms on apple_pick's orchard apples (the study's seeded canopy and approach directions), solved by the batched IK engine"
    type: object
    additionalProperties: false
    default: {}
    properties:
      arms: {$ref: "#/$defs/arms", default: [ur5e], description: 6R commercial arm files}
      end_effector_mm:
        type: number
        minimum: 0
        maximum: 1000
        default: 0
        description: gripper length added to each flange [mm]
      extra_apples:
        type: integer
        minimum: 0
        maximum: 100000
        default: 400
        description: seeded apples on the study's canopy beyond the study's own
      ik_restarts:
        type: integer
        minimum: 0
        maximum: 1000
        default: 20
        description: seeded random IK restarts per failed target
  vine_prune:
    description: "commercial 7R arms on vine_prune's cut-points (IK reachability) and the isotropy of their 3-joint arm section (joints 2-4), beside the Prubot"
    type: object
    additionalProperties: false
    default: {}
    properties:
      arms: {$ref: "#/$defs/arms", default: [iiwa14, panda], description: 7R commercial arm files}
      end_effector_mm:
        type: number
        minimum: 0
        maximum: 2000
        default: 440
        description: pruning end-effector mounted on each flange [mm] (the paper's 44 cm shears, Section 10)
      n_monte_carlo:
        type: integer
        minimum: 100
        maximum: 10000000
        default: 200000
        description: seeded postures of the arm-section index integrals (joints 2-4)
