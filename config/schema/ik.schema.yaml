$schema: "https://json-schema.org/draft/2020-12/schema"
description: Batched IK engine benchmark against Peng et al. 2024's PSO, per-pose IPOPT and roboticstoolbox.
type: object
additionalProperties: false
default: {}
properties:
  arms:
    type: array
    items: {type: string, enum: [tomato7, prrpr, apple6, prubot7, prubot_arm4]}
    minItems: 1
    default: [tomato7, apple6]
    description: arms benchmarked (the issue asks for tomato7 and apple6)
  n_targets:
    type: integer
    minimum: 10
    maximum: 1000000
    default: 1000
    description: reachable full-pose targets per arm, FK of seeded random joint vectors
  pso_targets:
    type: integer
    minimum: 1
    maximum: 100000
    default: 1000
    description: "at most this many of the first targets solved by the PSO baseline (about 100 ms each); fewer when `sizing` needs fewer"
  ipopt_targets:
    type: integer
    minimum: 1
    maximum: 100000
    default: 1000
    description: "at most this many of the first targets solved by per-pose IPOPT (about 10-50 ms each); fewer when `sizing` needs fewer"
  rtb_targets:
    type: integer
    minimum: 0
    maximum: 1000000
    default: 1000
    description: "at most this many of the first targets solved by roboticstoolbox ik_LM (0 = skip the peer); fewer when `sizing` needs fewer"
  sizing:
    type: object
    additionalProperties: false
    default: {}
    description: >
      How many targets each per-pose baseline (PSO, IPOPT, roboticstoolbox) solves: a seeded pilot of the
      first targets, then as many as the stated intervals need (at most the `*_targets` cap). The intervals
      (of the median solve time, which the speed ratio divides by, and the Wilson interval of the success
      rate) are reported beside the values in benchmark.csv and the summary's notes. The success rate
      is counted on as many targets as its interval needs (seeded outcomes only, the same on every
      machine); solves beyond those, for the time interval, give times only.
    properties:
      confidence:
        type: number
        exclusiveMinimum: 0.5
        exclusiveMaximum: 1
        default: 0.95
        description: confidence level of both intervals
      ratio_rel_halfwidth:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.05
        description: relative half-width of the baseline's median solve time interval (the speed ratio to +-5 %)
      success_halfwidth:
        type: number
        exclusiveMinimum: 0
        maximum: 0.5
        default: 0.02
        description: half-width of the success rate's Wilson interval (0.02 = +-2 percentage points)
      pilot:
        type: integer
        minimum: 2
        maximum: 100000
        default: 50
        description: seeded pilot targets per baseline, from which the number needed is computed
  repeats:
    type: integer
    minimum: 1
    maximum: 100
    default: 5
    description: timed repetitions of the engine's batch (median reported)
  tol_pos_m:
    type: number
    exclusiveMinimum: 0
    maximum: 1.0e-2
    default: 1.0e-5
    description: success threshold on the true position error [m]
  tol_rot_rad:
    type: number
    exclusiveMinimum: 0
    maximum: 1.0e-1
    default: 1.0e-5
    description: success threshold on the true rotation error [rad]
  max_iter:
    type: integer
    minimum: 1
    maximum: 10000
    default: 40
    description: engine LM iterations per start
  restarts:
    type: integer
    minimum: 0
    maximum: 10000
    default: 100
    description: engine seeded random restarts, for failures only
  table3_poses:
    type: integer
    minimum: 1
    maximum: 1000
    default: 5
    description: poses of the Table 3 reproduction (the paper uses five)
  table3_iterations:
    type: array
    items: {type: integer, minimum: 1, maximum: 100000}
    minItems: 1
    default: [50, 100, 200, 500, 1000, 5000]
    description: PSO iteration caps of Table 3
  table3_path:
    type: object
    additionalProperties: false
    default: {}
    description: "Table 3 read as PSO along a path (Peng et al. 2024, Section 2.4), the paper's swarm parameters unchanged"
    properties:
      iterations:
        type: array
        items: {type: integer, minimum: 1, maximum: 100000}
        minItems: 1
        default: [50, 200]
        description: iteration caps run along the paths (each solve runs to the cap)
      steps: {type: integer, minimum: 1, maximum: 10000, default: 50, description: equal joint-space steps per path (one PSO solve each)}
      spread_deg: {type: number, exclusiveMinimum: 0, maximum: 360, default: 5.0, description: "each solve's swarm starts within +-spread of the previous posture, deg"}
      starts:
        type: array
        items: {enum: [previous_solution, previous_exact]}
        minItems: 1
        uniqueItems: true
        default: [previous_solution, previous_exact]
        description: "swarm centre: the previous step's PSO solution, or its exact posture on the path"
