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
    description: >-
      name of this run: its outputs go to results/<run_name>/ (recorded in every summary.json);
      one folder name of letters, digits, - and _, not a folder the pipeline writes at the top of
      results/ (_build, logs, benchmarks)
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
