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
