$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Study codesign: design your own arm. Each case names an arm file (its design_variables
  are optimised), a task file (pipeline/toolkit/task.schema.yaml), objectives from the
  registry of pipeline/toolkit/objectives.py, NSGA-II settings and motion settings.
  Lengths in mm, angles in deg, times in s unless the field name says otherwise.
type: object
additionalProperties: false
default: {}
properties:
  cases:
    description: "the co-design cases, one results/<run>/codesign/<name>/ folder each; a config's list replaces the shipped one (lists are not merged)"
    type: array
    default: []
    items:
      type: object
      additionalProperties: false
      required: [name, arm, task, objectives]
      properties:
        name: {type: string, pattern: "^[A-Za-z0-9_]+$", description: folder results/<run>/codesign/<name>/}
        description: {type: string, default: "", description: "one line on the case, printed in its summary and the report"}
        arm: {type: string, description: "arm file name (casadi_models/arms/<arm>.yaml) with design_variables"}
        task: {type: string, pattern: "\\.ya?ml$", description: "task file, relative to the workflow root"}
        task_sizes:
          type: object
          default: {}
          description: "per target set: counts overriding the task file's (n, n_models, n_plants, per_plant)"
          additionalProperties:
            type: object
            additionalProperties: false
            properties:
              n: {type: integer, minimum: 1, maximum: 1000000, description: "targets of a box, cylinder or canopy_face generator"}
              n_models: {type: integer, minimum: 1, maximum: 100000, description: "picking models of a stem_sectors generator"}
              n_plants: {type: integer, minimum: 1, maximum: 10000, description: "plants of a plant_row generator"}
              per_plant: {type: integer, minimum: 1, maximum: 10000, description: "targets per plant of a plant_row generator"}
        seed_namespace:
          type: array
          items: {type: string}
          minItems: 1
          description: "keys of the random streams (default [codesign, <name>]); a study's name gives its streams"
        reach:
          description: "the posture-free reachability of a design through the batched IK engine (pipeline/toolkit/reach.py): one IK call per search band of the task's axis_free targets"
          type: object
          additionalProperties: false
          default: {}
          properties:
            restarts: {type: integer, minimum: 0, maximum: 1000, default: 3, description: "seeded random restarts per target after the first start (a warm-started design gets one start only)"}
            max_iter: {type: integer, minimum: 1, maximum: 10000, default: 40, description: "Levenberg-Marquardt iterations per start of the IK engine"}
            tol_pos_mm: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.01, description: "position tolerance of a solved target [mm]"}
            tol_rot_deg: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.001, description: "orientation tolerance of a solved target [deg]"}
            warm_start: {type: boolean, default: false, description: "start each design from the nearest evaluated design's postures"}
            batch:
              type: boolean
              default: true
              description: >
                evaluate the designs of one NSGA-II generation together: one IK engine call per search band
                and escalation step for all of them, each design within its own joint limits. Every design's
                reach is what it would be alone from the same starts; warm starts then come from the designs
                of earlier generations only (the first generation in chunks of 1, 1, 2, 4, ... designs), so
                with warm_start the numbers differ slightly from batch false (one design after another)
            escalation:
              type: object
              additionalProperties: false
              default: {}
              description: >
                extra IK starts for the targets a design's first pass (restarts above) did not reach, and
                only for those: the postures of the nearest solved targets, the previous design's postures,
                then seeded random postures in doubling rounds, every start turned about the arm's base axis
                towards the target (pipeline/toolkit/reach.py). A target is given up when it has used
                max_starts extra starts; targets beyond the design's largest reach or rejected by the
                pre-filter are settled without a start. The summary reports the starts used and the targets
                still unsettled at the budget (then the reached share is a lower bound). max_starts 0: off.
              properties:
                max_starts: {type: integer, minimum: 0, maximum: 100000, default: 32, description: "budget of extra IK starts per target not reached by the first pass"}
                neighbours: {type: integer, minimum: 0, maximum: 100, default: 4, description: "nearest solved targets whose postures are tried first (one start each)"}
                first_round: {type: integer, minimum: 1, maximum: 10000, default: 8, description: "random starts of the first random round (doubled each round)"}
                align_base: {type: boolean, default: true, description: "turn every start about the arm's base axis (first revolute joint, only prismatic joints along it before) so the tool points at the target's azimuth"}
            prefilter:
              type: object
              additionalProperties: false
              required: [kind, shoulder, upper, fore, tool, elbow_joint]
              description: "spherical-wrist pre-filter: design variables of shoulder height, upper arm, forearm, wrist-tool length"
              properties:
                kind: {enum: [spherical_wrist], description: "spherical_wrist: a necessary condition on |wrist centre - shoulder| that skips targets no posture can reach (tomato7-like arms)"}
                shoulder: {type: string, description: "design variable of the shoulder height on the base z axis"}
                upper: {type: string, description: "design variable of the upper-arm length"}
                fore: {type: string, description: "design variable of the forearm length"}
                tool: {type: string, description: "design variable of the wrist-to-tool-point length"}
                elbow_joint: {type: integer, minimum: 1, maximum: 20, description: "joint number (1-based) of the elbow whose range bounds the shoulder-wrist distance"}
        objectives:
          description: "one to four objectives of the registry (pipeline/toolkit/objectives.py: name, unit, minimised or maximised); a torque objective needs unreachability, sigma or the constraint min_reachability beside it; total_length [mm] sums |a| + |d| of every DH row, the stroke upper - lower of every prismatic joint at the design and the tool offset"
          type: array
          minItems: 1
          maxItems: 4
          uniqueItems: true
          items: {enum: [sigma, unreachability, total_length, manipulability, isotropy, joint_travel, minimax_limits, peak_torque, energy]}
        constraints:
          description: "constraints g <= 0 of the NSGA-II problem"
          type: array
          default: []
          items:
            type: object
            additionalProperties: false
            required: [name, value]
            properties:
              name: {enum: [min_reachability, torque_feasible], description: "min_reachability: reachability >= value; torque_feasible: peak |tau| / limit <= value"}
              value: {type: number, minimum: 0, maximum: 1, description: "min_reachability: share of targets; torque_feasible: largest allowed peak |tau| / limit"}
        optimiser:
          description: "seeded NSGA-II (pymoo) over the arm file's design_variables within their bounds"
          type: object
          additionalProperties: false
          default: {}
          properties:
            pop_size: {type: integer, minimum: 4, maximum: 10000, default: 40, description: "population size per generation"}
            n_gen: {type: integer, minimum: 1, maximum: 10000, default: 10, description: generation cap}
            pc: {type: number, minimum: 0, maximum: 1, default: 0.9, description: "SBX crossover probability"}
            pm: {type: number, minimum: 0, maximum: 1, default: 0.1, description: "polynomial-mutation probability per design variable"}
            eta_c: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 15, description: "SBX crossover distribution index (larger: children closer to their parents)"}
            eta_m: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 20, description: "polynomial-mutation distribution index"}
            beta: {type: [number, "null"], exclusiveMinimum: 0, default: null, description: "convergence threshold of the best weighted sum (Peng et al. 2024); null: run n_gen"}
            patience: {type: integer, minimum: 1, maximum: 1000, default: 3, description: "generations in a row with a change below beta before the run stops"}
            seed_designs: {type: boolean, default: true, description: "the arm file's design and every reference_designs_mm entry enter the first population (clipped into the design bounds), so the front is never dominated by them; false: all random (tomato_harvest's study)"}
        choice:
          description: "how the chosen design is picked from the final front"
          type: object
          additionalProperties: false
          default: {}
          properties:
            rule: {enum: [weighted_sum], default: weighted_sum, description: "weighted_sum: the front design with the smallest weighted sum of the objectives normalised over the front"}
            weights: {type: array, items: {type: number, minimum: 0}, description: "per objective (default equal); also weigh the convergence rule"}
        reference_designs_mm:
          type: object
          default: {}
          description: named designs (design variable -> mm) evaluated beside the initial and chosen ones
          additionalProperties: {type: object, additionalProperties: {type: number}}
        motion:
          description: "quintic motions of the chosen design through a seeded sample of its reached targets, co-simulated by the FMU check (study codesign_<name>)"
          type: object
          additionalProperties: false
          default: {}
          properties:
            n_targets: {type: integer, minimum: 1, maximum: 1000, default: 5, description: "seeded sample of reached targets visited (also K of the torque objectives' motion set)"}
            segment_min_s: {type: number, exclusiveMinimum: 0, maximum: 60, default: 1.0, description: "shortest duration of a quintic segment; segments are lengthened to keep the joint limits [s]"}
            dt_s: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.01, description: "sample step of the trajectory table [s]"}
            margin: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.8, description: share of the FMU check's joint limits used}
            torque_limits:
              type: object
              additionalProperties: false
              default: {}
              description: >
                torque-aware timing: each segment is lengthened until every joint torque (inverse dynamics
                of the arm file's inertial data, payload included) stays within margin x the motors' limit
              properties:
                use: {type: boolean, default: false, description: "lengthen each segment of the chosen design's motion for the torque limits too (off: kinematic limits only)"}
                margin: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.8, description: "fraction of the torque limit a segment may use"}
                which: {enum: [peak, rated], default: peak, description: "the motors' peak or rated joint torque (arm file dynamics.motors) [N m, N prismatic]"}
                samples: {type: integer, minimum: 3, maximum: 100000, default: 101, description: "torque samples per segment, uniform in normalised time"}
