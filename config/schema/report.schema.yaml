$schema: "https://json-schema.org/draft/2020-12/schema"
description: The PDF report (results/report/report.pdf), built from every summary.json and registered figure.
type: object
additionalProperties: false
default: {}
properties:
  title:
    type: string
    minLength: 1
    default: "Agricultural robot arm design: papers versus ours"
    description: title on the first page
  study_order:
    type: array
    uniqueItems: true
    items: {type: string, pattern: "^[A-Za-z0-9_]+$"}
    default: [arms, tomato_harvest, tomato_prune, apple_pick, vine_prune, baselines, ik, fmu_check]
    description: order of the study sections; studies not listed follow alphabetically
  appendix_categories:
    type: array
    uniqueItems: true
    items: {type: string, pattern: "^[A-Za-z0-9_]+$"}
    default: [arms]
    description: figure categories printed as a grid in an appendix instead of a study section
  significant_digits:
    type: integer
    minimum: 3
    maximum: 15
    default: 4
    description: >-
      significant digits of every number printed in the report's registered tables and other
      numbers (the precision a sampled or simulated quantity carries); headline rows print at
      the paper's own precision
  max_table_rows:
    type: integer
    minimum: 1
    maximum: 1000
    default: 40
    description: rows of a registered CSV table printed in the PDF (the file keeps all)
  paper_notes:
    type: string
    pattern: "\\.ya?ml$"
    default: config/paper_notes.yaml
    description: YAML file with the papers per study and the inconsistencies found in them
