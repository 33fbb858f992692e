$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  FMU-wrapped arm check: build the arm_servo co-simulation FMU per arm, verify it, and
  co-simulate every planned trajectory listed in the manifests.
type: object
additionalProperties: false
default: {}
properties:
  manifests:
    type: array
    uniqueItems: true
    items: {type: string, pattern: "^[A-Za-z0-9_]+/.+\\.json$"}
    default: [apple_pick/trajectories/manifest.json, tomato_harvest/motions/manifest.json,
              tomato_prune/motions/manifest.json, vine_prune/motions/manifest.json]
    description: trajectory manifests (<study>/.../manifest.json, relative to results/<run_name>/) to co-simulate
  communication_step_s:
    type: number
    minimum: 1.0e-4
    maximum: 0.1
    default: 0.01
    description: fmpy communication (and output) step [s]
  servo:
    description: "the arm_servo FMU's joint servo (fmus/arm_servo/README.md): a P position loop and a P velocity loop with acceleration feedforward, saturated at fmu_check.limits"
    type: object
    additionalProperties: false
    default: {}
    properties:
      kp_per_s: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 20.0,
                 description: "position-loop gain [1/s]"}
      kv_per_s: {type: number, exclusiveMinimum: 0, maximum: 10000, default: 80.0,
                 description: "velocity-loop gain [1/s]"}
      internal_step_s: {type: number, minimum: 1.0e-6, maximum: 0.01, default: 5.0e-4,
                        description: "largest internal RK4 step of the FMU [s]"}
  limits:
    description: "joint speed and acceleration limits of every arm in the FMU check (the papers publish none); the motions of every study are timed to a share of them (motions.margin)"
    type: object
    additionalProperties: false
    default: {}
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
  tolerances:
    description: "pass/fail thresholds of a co-simulated trajectory against its plan (checks.json, pass_fail.csv)"
    type: object
    additionalProperties: false
    default: {}
    properties:
      joint_rad: {type: number, exclusiveMinimum: 0, maximum: 1.0, default: 0.01,
                  description: "largest joint tracking error of a revolute joint [rad]"}
      joint_m: {type: number, exclusiveMinimum: 0, maximum: 1.0, default: 0.005,
                description: "largest joint tracking error of a prismatic joint [m]"}
      tool_position_m: {type: number, exclusiveMinimum: 0, maximum: 1.0, default: 0.01,
                        description: "largest tool position error during the motion [m]"}
      pick_position_m: {type: number, exclusiveMinimum: 0, maximum: 1.0, default: 0.002,
                        description: "largest tool position error at a pick event [m]"}
  verify:
    description: "per-arm verification of the built servo FMU against the pipeline's FK (verify/<arm>.json)"
    type: object
    additionalProperties: false
    default: {}
    properties:
      n_fk: {type: integer, minimum: 1, maximum: 100000, default: 100,
             description: "random postures per design at which FMU FK is compared with the pipeline FK"}
      fk_tolerance_m: {type: number, exclusiveMinimum: 0, maximum: 1.0e-3, default: 1.0e-9,
                       description: "largest allowed pose-entry difference [m or 1]"}
  dynamics:
    type: object
    additionalProperties: false
    default: {}
    description: >
      Torque verdicts: the arm_dynamics FMU (rigid-body dynamics, controller, motor torque
      saturation; fmus/arm_dynamics/README.md) of each arm, and every manifest trajectory
      co-simulated through it.
    properties:
      arms:
        type: array
        uniqueItems: true
        items: {type: string}
        default: [apple6, tomato7, prrpr, prubot7]
        description: >
          arms (with a dynamics block and motors) that get a dynamics FMU: the arms of the
          checked manifests (every codesign case's arm is added)
      controller:
        enum: [computed_torque, pd_gravity, passive]
        default: computed_torque
        description: "torque controller tracking the planned q, qd, qdd (passive: tau = 0)"
      natural_frequency_rad_s: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 20.0,
                                description: "closed-loop natural frequency omega of the error dynamics [rad/s]"}
      damping_ratio: {type: number, exclusiveMinimum: 0, maximum: 10, default: 1.0,
                      description: "damping ratio zeta of the error dynamics [-]"}
      internal_step_s: {type: number, minimum: 1.0e-6, maximum: 0.01, default: 1.0e-3,
                        description: "largest internal RK4 step of the FMU [s]"}
      verify:
        description: "per-arm verification of the dynamics FMU (verify_dynamics/<arm>.json): held postures against CasADi's gravity torques, energy conservation in frictionless free fall, FMI 2.0 against FMI 3.0"
        type: object
        additionalProperties: false
        default: {}
        properties:
          n_static: {type: integer, minimum: 1, maximum: 10000, default: 10,
                     description: "random postures per design at which the held torque is compared with g(q, p)"}
          static_tolerance_rel: {type: number, exclusiveMinimum: 0, maximum: 1.0e-3, default: 1.0e-9,
                                 description: "largest |tau - g| relative to max(1 N m, max |g|)"}
          energy_duration_s: {type: number, exclusiveMinimum: 0, maximum: 60, default: 2.0,
                              description: "free (passive, frictionless) motion whose energy is checked [s]"}
          energy_tolerance_rel: {type: number, exclusiveMinimum: 0, maximum: 0.1, default: 1.0e-6,
                                 description: "largest total-energy drift relative to the largest kinetic energy"}
