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
    pattern: "^[A-Za-z0-9][A-Za-z0-9_-]*$"
    maxLength: 64
    description: "folder results/<run_name>/ of this run's outputs (recorded in every summary.json); not _build, logs or benchmarks"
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
      studies this run builds, default every one; the reports show what ran. codesign: the
      cases with their URDFs and FMU checks (torque verdict only for an arm with motors);
      fmu_check: the selected studies' motions and every configured arm's FMUs verified.
      `studies: [codesign]` runs only your cases (docs/usage.md, Design your own arm)
