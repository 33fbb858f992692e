$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Top-level fields of the workflow configuration. Each study or step has its own
  section, described by <section>.schema.yaml beside this file; pipeline.core.config adds
  those as properties and refuses unknown sections.
type: object
required: [run_name, seed, arms]
properties:
  run_name:
    type: string
    pattern: "^[A-Za-z0-9_.-]+$"
    description: name of this run (recorded in every summary.json)
  seed:
    type: integer
    minimum: 0
    description: root seed; every random generator is spawned from it
  arms:
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: string, pattern: "^[A-Za-z0-9_]+$"}
    description: arm files (casadi_models/arms/<name>.yaml) to build and check
  studies:
    type: array
    minItems: 1
    uniqueItems: true
    items:
      enum: [arms, tomato_harvest, tomato_prune, apple_pick, vine_prune, baselines, ik, fmu_check, codesign]
    default: [arms, tomato_harvest, tomato_prune, apple_pick, vine_prune, baselines, ik, fmu_check, codesign]
    description: >
      What this run builds (default: everything). arms: FK spot checks and URDFs of the arms
      listed in `arms`; tomato_harvest, tomato_prune, apple_pick, vine_prune: the four papers'
      studies (each with the URDF of its chosen design where urdf_check.designs names it);
      baselines: commercial arms on the papers' tasks; ik: the IK benchmark; fmu_check: the
      FMU check of the selected studies' motions, with the servo FMU of every arm in `arms`
      and the dynamics FMU of every arm in fmu_check.dynamics.arms verified; codesign: every
      case of codesign.cases with its chosen design's URDF and the FMU check of its motions
      (servo FMU, and the torque verdict when the case's arm file has a dynamics block with
      motors). The HTML and PDF reports always run and show what ran. A study's inputs from
      another study are built as needed, its summary only when it is selected.
      `studies: [codesign]` runs only your cases.
