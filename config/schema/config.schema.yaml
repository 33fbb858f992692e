$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  Configuration of the agricultural arm design workflow. Each study or step has
  its own section, described in a schema file of its own beside this one.
type: object
additionalProperties: false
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
  fk_check:
    $ref: fk_check.schema.yaml
