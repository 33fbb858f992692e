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
      kind: {enum: [explicit, table, box, cylinder, plant_row, stem_sectors, canopy_face], description: "how the set's target points are made: explicit points, a table file, uniform in a box or a cylinder, about the stems of a plant_row, tomato picking models (stem_sectors) or points on a canopy_face"}
    allOf:
      - if: {properties: {kind: {const: explicit}}}
        then:
          additionalProperties: false
          required: [points]
          properties:
            kind: {}
            points: {type: array, minItems: 1, items: {$ref: "#/$defs/vec3"}, description: "target points [x, y, z] in the file's frame [units.length]"}
            approaches: {type: array, minItems: 1, items: {$ref: "#/$defs/vec3"}, description: "approach (tool z) direction [x, y, z] per point, or one for all points (default: the set's approach); need not be unit length"}
      - if: {properties: {kind: {const: table}}}
        then:
          additionalProperties: false
          required: [file]
          properties:
            kind: {}
            file: {type: string, pattern: "\\.(csv|parquet)$", description: "CSV or Parquet table with columns x, y, z [units.length] and optionally ax, ay, az (the approach per row: all three or none; none: the set's approach); a relative path is read from the task file's folder; other columns are ignored"}
      - if: {properties: {kind: {const: box}}}
        then:
          additionalProperties: false
          required: [x, y, z, n]
          properties:
            kind: {}
            x: {$ref: "#/$defs/range", description: "range of x, points uniform in the box [units.length]"}
            y: {$ref: "#/$defs/range", description: "range of y [units.length]"}
            z: {$ref: "#/$defs/range", description: "range of z [units.length]"}
            n: {$ref: "#/$defs/count", description: "points drawn uniformly in the box (approach: the set's)"}
      - if: {properties: {kind: {const: cylinder}}}
        then:
          additionalProperties: false
          required: [centre, radius, z, n]
          properties:
            kind: {}
            centre: {type: array, items: {type: number}, minItems: 2, maxItems: 2, description: "axis position [x, y] of the vertical cylinder [units.length]"}
            radius: {$ref: "#/$defs/range", description: "range of the distance from the axis, uniform in area [units.length]"}
            z: {$ref: "#/$defs/range", description: "range of the height [units.length]"}
            n: {$ref: "#/$defs/count", description: "points drawn in the cylinder shell"}
            approach_radial: {type: boolean, default: true, description: "true: approach horizontal towards the axis; false: the set's approach"}
      - if: {properties: {kind: {const: plant_row}}}
        then:
          additionalProperties: false
          required: [start, spacing, n_plants, per_plant, radius, z]
          properties:
            kind: {}
            start: {type: array, items: {type: number}, minItems: 2, maxItems: 2, description: "stem position [x, y] of the first plant; the row runs along +x [units.length]"}
            spacing: {type: number, exclusiveMinimum: 0, description: "distance between neighbouring stems along x [units.length]"}
            n_plants: {$ref: "#/$defs/count", description: "plants (vertical stems) in the row"}
            per_plant: {$ref: "#/$defs/count", description: "targets drawn about each stem (approach horizontal towards the stem)"}
            radius: {$ref: "#/$defs/range", description: "range of the target's distance from its stem axis, uniform in area [units.length]"}
            z: {$ref: "#/$defs/range", description: "range of the target height [units.length]"}
            sector: {$ref: "#/$defs/range", description: "range of the azimuth about the stem, from +x (default the full turn) [units.angle]"}
      - if: {properties: {kind: {const: stem_sectors}}}
        then:
          additionalProperties: false
          required: [x, y, z, n_models, n_endpoints, stem_angle, stem_azimuth, stem_length, pick_offset,
                     shoot_length, min_angle_to_stem, sector_counts]
          properties:
            kind: {}
            x: {$ref: "#/$defs/range", description: "range of x of the crossing points of stem and peduncle (Peng et al. 2024's picking models, pipeline/toolkit/stems.py) [units.length]"}
            y: {$ref: "#/$defs/range", description: "range of y of the crossing points [units.length]"}
            z: {$ref: "#/$defs/range", description: "range of z of the crossing points [units.length]"}
            n_models: {$ref: "#/$defs/count", description: "picking models (bunches), one crossing point and main stem each"}
            n_endpoints: {type: integer, minimum: 16, maximum: 1000000, description: "uniform peduncle endpoints drawn per model before the selection per sector"}
            stem_angle: {$ref: "#/$defs/range", description: "range of the main-stem angle to +x [units.angle]"}
            stem_azimuth: {$ref: "#/$defs/range", description: "range of the stem's azimuth about +x from +y (90 deg: in the x-z plane, pointing up) [units.angle]"}
            stem_length: {type: number, exclusiveMinimum: 0, description: "length of the main-stem vector AB [units.length]"}
            pick_offset: {type: number, exclusiveMinimum: 0, description: "picking point O from the crossing point A along the peduncle, |AO| [units.length]"}
            shoot_length: {type: number, exclusiveMinimum: 0, description: "length of the peduncle vector OC [units.length]"}
            min_angle_to_stem: {type: number, minimum: 0, maximum: 89, description: "peduncles closer than this to the stem axis are dropped as unreasonable [units.angle]"}
            sector_counts: {type: array, items: {type: integer, minimum: 0, maximum: 1000}, minItems: 4, maxItems: 4, description: "peduncles kept per model from regions I (front), II (back), III (left), IV (right)"}
            max_redraws: {type: integer, minimum: 0, maximum: 100000, default: 1000, description: "crossing points redrawn when a region has too few candidates, before the file is refused"}
      - if: {properties: {kind: {const: canopy_face}}}
        then:
          additionalProperties: false
          required: [y, x, z, n]
          properties:
            kind: {}
            y: {type: number, description: "the canopy face is the plane y = this value [units.length]"}
            depth: {$ref: "#/$defs/range", description: "range of the distance behind the face along the set's approach (default [0, 0]: on the face) [units.length]"}
            x: {$ref: "#/$defs/range", description: "range of x on the face [units.length]"}
            z: {$ref: "#/$defs/range", description: "range of z on the face [units.length]"}
            n: {$ref: "#/$defs/count", description: "points drawn uniformly on (or behind) the face"}
  target:
    type: object
    required: [kind]
    properties:
      kind: {enum: [position, pose, cone, axis_free], description: "what reaching a target means: position (the tool point only), pose (tool z = the approach, tool x horizontal), cone (tool z within an angle band of the approach, roll free) or axis_free (the pose with a free rotation about a tool-frame axis within bounds)"}
    allOf:
      - if: {properties: {kind: {const: cone}}}
        then:
          additionalProperties: false
          required: [angle]
          properties:
            kind: {}
            angle: {$ref: "#/$defs/range", description: "[lower, upper] angle between tool z and the approach, within 0-180 deg [units.angle]"}
      - if: {properties: {kind: {const: axis_free}}}
        then:
          additionalProperties: false
          required: [axis, bounds]
          properties:
            kind: {}
            axis: {$ref: "#/$defs/vec3", description: "the free rotation axis in the tool frame, e.g. [0, 1, 0] for tool y"}
            bounds: {$ref: "#/$defs/range", description: "symmetric [-b, b]: the free angle counted as reached within b [units.angle]"}
            search_bands: {type: array, minItems: 1, items: {type: number, minimum: 0}, description: "strictly increasing band bounds searched in turn, the last one or an earlier one equal to b (default [b]) [units.angle]"}
            unsolved_deviation: {type: number, minimum: 0, description: "deviation a target no band solves counts with in the mean deviation (default 90 deg; tomato_harvest's Eq. 11 with alpha = 0) [units.angle]"}
      - if: {properties: {kind: {enum: [position, pose]}}}
        then:
          additionalProperties: false
          properties:
            kind: {}
properties:
  name: {type: string, pattern: "^[A-Za-z0-9_]+$", description: "task name (letters, digits, underscores), shown in the codesign summary"}
  description: {type: string, description: "one line on the task, printed with the case"}
  source: {type: string, minLength: 1, description: published source of the task dimensions}
  notes: {type: array, items: {type: string}, description: "remarks on the task, e.g. which values are assumptions; copied into the case's task.json"}
  units:
    description: "units of every length and angle in the file; the pipeline converts to m and rad when it loads the file"
    type: object
    additionalProperties: false
    required: [length, angle]
    properties:
      length: {enum: [m, mm, cm], description: "unit of every length (coordinates, radii, offsets, table columns x, y, z)"}
      angle: {enum: [deg, rad], description: "unit of every angle (sectors, cone bands, bounds, stem angles, base_rpy)"}
  frame: {enum: [base, world], description: "frame of every coordinate in the file: base (the arm's base frame) or world (the mount places the base in it)"}
  mount:
    description: "where the arm's base stands in the world frame"
    type: object
    additionalProperties: false
    default: {}
    properties:
      base_xyz: {$ref: "#/$defs/vec3", default: [0, 0, 0], description: "base origin in the world frame [units.length]"}
      base_rpy: {$ref: "#/$defs/vec3", default: [0, 0, 0], description: "base orientation in the world frame as roll, pitch, yaw about x, y, z [units.angle]"}
      height_above_ground: {type: number, minimum: 0, description: "height of the base above the ground, recorded with the case (task.json) [units.length]"}
  target_sets:
    description: "the target sets; every target of every set is solved for each candidate design"
    type: array
    minItems: 1
    items:
      type: object
      additionalProperties: false
      required: [name, generator, target]
      properties:
        name: {type: string, pattern: "^[A-Za-z0-9_]+$", description: "set name (unique in the file), the set column of targets.parquet"}
        generator: {$ref: "#/$defs/generator", description: "how the set's points (and approaches) are made"}
        approach: {$ref: "#/$defs/vec3", default: [0, 1, 0], description: "default approach direction (tool z) of the set's targets, in the file's frame; need not be unit length"}
        target: {$ref: "#/$defs/target", description: "the kind of target and its tolerances"}
        pre_approach: {type: number, minimum: 0, default: 0, description: "the pre-approach point of the motions lies this far back from the target along tool z [units.length]"}
  obstacles:
    description: "collision geometry in the file's frame, each with a clearance margin: the arm's capsule bodies (arm file collision block) must stay this far from it for a target to count as collision-free reached and along every motion (docs/task-files.md#obstacles). The keep_out volumes are obstacles too"
    type: array
    default: []
    items:
      type: object
      required: [name, kind]
      properties:
        name: {type: string, pattern: "^[A-Za-z0-9_ -]+$", description: "name of the obstacle, shown in the summaries and figures (unique in the file)"}
        kind: {enum: [box, capsule, cylinder, sphere, half_space, plant_stems, canopy], description: "box (centre, size, rpy), capsule (segment a-b, radius), cylinder (vertical: centre, radius, z; or a, b, radius), sphere (centre, radius), half_space (the free side normal . x >= offset), plant_stems (the stems of a plant_row or stem_sectors target set), canopy (a slab behind a canopy_face set)"}
        margin: {type: number, minimum: 0, maximum: 1000, default: 0, description: "clearance the arm's bodies must keep from the obstacle's surface [units.length]"}
      allOf:
        - if: {properties: {kind: {const: box}}}
          then:
            additionalProperties: false
            required: [centre, size]
            properties:
              name: {}
              kind: {}
              margin: {}
              centre: {$ref: "#/$defs/vec3", description: "centre of the box [units.length]"}
              size: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 3, maxItems: 3, description: "edge lengths along the box's own x, y, z [units.length]"}
              rpy: {$ref: "#/$defs/vec3", default: [0, 0, 0], description: "orientation of the box as roll, pitch, yaw about x, y, z [units.angle]"}
        - if: {properties: {kind: {const: capsule}}}
          then:
            additionalProperties: false
            required: [a, b, radius]
            properties:
              name: {}
              kind: {}
              margin: {}
              a: {$ref: "#/$defs/vec3", description: "one end of the capsule's axis [units.length]"}
              b: {$ref: "#/$defs/vec3", description: "the other end of the capsule's axis [units.length]"}
              radius: {type: number, exclusiveMinimum: 0, description: "radius of the capsule [units.length]"}
        - if: {properties: {kind: {const: cylinder}}}
          then:
            additionalProperties: false
            required: [radius]
            properties:
              name: {}
              kind: {}
              margin: {}
              centre: {type: array, items: {type: number}, minItems: 2, maxItems: 2, description: "axis position [x, y] of a vertical cylinder (with z) [units.length]"}
              z: {$ref: "#/$defs/range", description: "range of z of a vertical cylinder (with centre) [units.length]"}
              a: {$ref: "#/$defs/vec3", description: "one end of the axis of a cylinder in any direction (with b) [units.length]"}
              b: {$ref: "#/$defs/vec3", description: "the other end of the axis (with a) [units.length]"}
              radius: {type: number, exclusiveMinimum: 0, description: "radius of the cylinder (modelled as a capsule: conservative at the ends) [units.length]"}
        - if: {properties: {kind: {const: sphere}}}
          then:
            additionalProperties: false
            required: [centre, radius]
            properties:
              name: {}
              kind: {}
              margin: {}
              centre: {$ref: "#/$defs/vec3", description: "centre of the sphere [units.length]"}
              radius: {type: number, exclusiveMinimum: 0, description: "radius of the sphere [units.length]"}
        - if: {properties: {kind: {const: half_space}}}
          then:
            additionalProperties: false
            required: [normal, offset]
            properties:
              name: {}
              kind: {}
              margin: {}
              normal: {$ref: "#/$defs/vec3", description: "normal pointing to the free side (need not be unit length; non-zero)"}
              offset: {type: number, description: "the free side is normal . x >= offset, with the normal made unit [units.length]"}
        - if: {properties: {kind: {const: plant_stems}}}
          then:
            additionalProperties: false
            required: [set, radius]
            properties:
              name: {}
              kind: {}
              margin: {}
              set: {type: string, description: "a target set with a plant_row generator (a vertical stem at each plant) or stem_sectors (each model's main stem, an obstacle of that model's targets only)"}
              radius: {type: number, exclusiveMinimum: 0, description: "stem radius [units.length]"}
              z: {$ref: "#/$defs/range", description: "plant_row: range of z of the stems (default: the set's z range) [units.length]"}
              length: {type: number, exclusiveMinimum: 0, description: "stem_sectors: length of the stem on each side of the crossing point (default 3 x stem_length) [units.length]"}
        - if: {properties: {kind: {const: canopy}}}
          then:
            additionalProperties: false
            required: [set, thickness]
            properties:
              name: {}
              kind: {}
              margin: {}
              set: {type: string, description: "a target set with a canopy_face generator: the slab starts behind its deepest targets (depth upper bound along the approach) and spans the face's x and z ranges"}
              thickness: {type: number, exclusiveMinimum: 0, description: "thickness of the canopy slab along the approach [units.length]"}
  keep_out:
    description: "volumes in the file's frame the tool should stay out of; targets and motion tool samples inside them are counted in the case's summary, and each is an obstacle (box, or a cylinder modelled as a capsule) with its margin"
    type: array
    default: []
    items:
      type: object
      required: [name, kind]
      properties:
        name: {type: string, description: "name of the volume, shown in the task-space figure and the counts"}
        kind: {enum: [box, cylinder], description: "box (axis-aligned ranges x, y, z) or cylinder (vertical, centre, radius, z)"}
        margin: {type: number, minimum: 0, maximum: 1000, default: 0, description: "clearance margin of the volume as an obstacle [units.length]"}
      allOf:
        - if: {properties: {kind: {const: box}}}
          then:
            additionalProperties: false
            required: [x, y, z]
            properties:
              name: {}
              kind: {}
              margin: {}
              x: {$ref: "#/$defs/range", description: "range of x of the box [units.length]"}
              y: {$ref: "#/$defs/range", description: "range of y of the box [units.length]"}
              z: {$ref: "#/$defs/range", description: "range of z of the box [units.length]"}
        - if: {properties: {kind: {const: cylinder}}}
          then:
            additionalProperties: false
            required: [centre, radius, z]
            properties:
              name: {}
              kind: {}
              margin: {}
              centre: {type: array, items: {type: number}, minItems: 2, maxItems: 2, description: "axis position [x, y] of the vertical cylinder [units.length]"}
              radius: {type: number, exclusiveMinimum: 0, description: "radius of the cylinder [units.length]"}
              z: {$ref: "#/$defs/range", description: "range of z of the cylinder [units.length]"}
