$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  A task file: where an arm stands and what it must reach. Lengths and angles in the
  units the file states (units.length, units.angle); coordinates in the frame the file
  states (frame: base = the arm's base frame, world = the mount below places the base).
type: object
additionalProperties: false
required: [name, source, units, frame, target_sets]
$defs:
  vec3: {type: array, items: {type: number}, minItems: 3, maxItems: 3}
  range: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
  count: {type: integer, minimum: 1, maximum: 1000000}
  generator:
    type: object
    required: [kind]
    properties:
      kind: {enum: [explicit, table, box, cylinder, plant_row, stem_sectors, canopy_face]}
    allOf:
      - if: {properties: {kind: {const: explicit}}}
        then:
          additionalProperties: false
          required: [points]
          properties:
            kind: {}
            points: {type: array, minItems: 1, items: {$ref: "#/$defs/vec3"}}
            approaches: {type: array, minItems: 1, items: {$ref: "#/$defs/vec3"}}
      - if: {properties: {kind: {const: table}}}
        then:
          additionalProperties: false
          required: [file]
          properties:
            kind: {}
            file: {type: string, pattern: "\\.(csv|parquet)$", description: "CSV or Parquet table, a path relative to the folder of this task file (or absolute); columns x, y, z in units.length (base or world frame as frame says) and optionally ax, ay, az (the approach, tool z; all three or none, default: the set's approach); other columns are ignored"}
      - if: {properties: {kind: {const: box}}}
        then:
          additionalProperties: false
          required: [x, y, z, n]
          properties:
            kind: {}
            x: {$ref: "#/$defs/range"}
            y: {$ref: "#/$defs/range"}
            z: {$ref: "#/$defs/range"}
            n: {$ref: "#/$defs/count"}
      - if: {properties: {kind: {const: cylinder}}}
        then:
          additionalProperties: false
          required: [centre, radius, z, n]
          properties:
            kind: {}
            centre: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
            radius: {$ref: "#/$defs/range"}
            z: {$ref: "#/$defs/range"}
            n: {$ref: "#/$defs/count"}
            approach_radial: {type: boolean, default: true}
      - if: {properties: {kind: {const: plant_row}}}
        then:
          additionalProperties: false
          required: [start, spacing, n_plants, per_plant, radius, z]
          properties:
            kind: {}
            start: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
            spacing: {type: number, exclusiveMinimum: 0}
            n_plants: {$ref: "#/$defs/count"}
            per_plant: {$ref: "#/$defs/count"}
            radius: {$ref: "#/$defs/range"}
            z: {$ref: "#/$defs/range"}
            sector: {$ref: "#/$defs/range"}
      - if: {properties: {kind: {const: stem_sectors}}}
        then:
          additionalProperties: false
          required: [x, y, z, n_models, n_endpoints, stem_angle, stem_azimuth, stem_length, pick_offset,
                     shoot_length, min_angle_to_stem, sector_counts]
          properties:
            kind: {}
            x: {$ref: "#/$defs/range"}
            y: {$ref: "#/$defs/range"}
            z: {$ref: "#/$defs/range"}
            n_models: {$ref: "#/$defs/count"}
            n_endpoints: {type: integer, minimum: 16, maximum: 1000000}
            stem_angle: {$ref: "#/$defs/range"}
            stem_azimuth: {$ref: "#/$defs/range"}
            stem_length: {type: number, exclusiveMinimum: 0}
            pick_offset: {type: number, exclusiveMinimum: 0}
            shoot_length: {type: number, exclusiveMinimum: 0}
            min_angle_to_stem: {type: number, minimum: 0, maximum: 89}
            sector_counts: {type: array, items: {type: integer, minimum: 0, maximum: 1000}, minItems: 4, maxItems: 4}
            max_redraws: {type: integer, minimum: 0, maximum: 100000, default: 1000}
      - if: {properties: {kind: {const: canopy_face}}}
        then:
          additionalProperties: false
          required: [y, x, z, n]
          properties:
            kind: {}
            y: {type: number}
            depth: {$ref: "#/$defs/range"}
            x: {$ref: "#/$defs/range"}
            z: {$ref: "#/$defs/range"}
            n: {$ref: "#/$defs/count"}
  target:
    type: object
    required: [kind]
    properties:
      kind: {enum: [position, pose, cone, axis_free]}
    allOf:
      - if: {properties: {kind: {const: cone}}}
        then:
          additionalProperties: false
          required: [angle]
          properties:
            kind: {}
            angle: {$ref: "#/$defs/range"}
      - if: {properties: {kind: {const: axis_free}}}
        then:
          additionalProperties: false
          required: [axis, bounds]
          properties:
            kind: {}
            axis: {$ref: "#/$defs/vec3"}
            bounds: {$ref: "#/$defs/range"}
            search_bands: {type: array, minItems: 1, items: {type: number, minimum: 0}}
            unsolved_deviation: {type: number, minimum: 0}
      - if: {properties: {kind: {enum: [position, pose]}}}
        then:
          additionalProperties: false
          properties:
            kind: {}
properties:
  name: {type: string, pattern: "^[A-Za-z0-9_]+$"}
  description: {type: string}
  source: {type: string, minLength: 1, description: published source of the task dimensions}
  notes: {type: array, items: {type: string}}
  units:
    type: object
    additionalProperties: false
    required: [length, angle]
    properties:
      length: {enum: [m, mm, cm]}
      angle: {enum: [deg, rad]}
  frame: {enum: [base, world]}
  mount:
    type: object
    additionalProperties: false
    default: {}
    properties:
      base_xyz: {$ref: "#/$defs/vec3", default: [0, 0, 0]}
      base_rpy: {$ref: "#/$defs/vec3", default: [0, 0, 0]}
      height_above_ground: {type: number, minimum: 0}
  target_sets:
    type: array
    minItems: 1
    items:
      type: object
      additionalProperties: false
      required: [name, generator, target]
      properties:
        name: {type: string, pattern: "^[A-Za-z0-9_]+$"}
        generator: {$ref: "#/$defs/generator"}
        approach: {$ref: "#/$defs/vec3", default: [0, 1, 0]}
        target: {$ref: "#/$defs/target"}
        pre_approach: {type: number, minimum: 0, default: 0}
  keep_out:
    type: array
    default: []
    items:
      type: object
      required: [name, kind]
      properties:
        name: {type: string}
        kind: {enum: [box, cylinder]}
      allOf:
        - if: {properties: {kind: {const: box}}}
          then:
            additionalProperties: false
            required: [x, y, z]
            properties:
              name: {}
              kind: {}
              x: {$ref: "#/$defs/range"}
              y: {$ref: "#/$defs/range"}
              z: {$ref: "#/$defs/range"}
        - if: {properties: {kind: {const: cylinder}}}
          then:
            additionalProperties: false
            required: [centre, radius, z]
            properties:
              name: {}
              kind: {}
              centre: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
              radius: {type: number, exclusiveMinimum: 0}
              z: {$ref: "#/$defs/range"}
