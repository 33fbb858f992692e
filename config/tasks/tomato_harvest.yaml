# tomato_harvest's picking task (Peng et al., Plants 2024, 13, 3211) as a task file:
# the same numbers as config/config.yaml tomato_harvest.task_space and .picking, so that the
# codesign case tomato_harvest reproduces the study (same seed streams, same loop).
name: tomato_harvest
description: Tomato bunches in a greenhouse row, peduncles cut at 60-120 deg to the tool Z axis
source: "Peng et al. 2024, Section 2.1.3 (|AB|, |AO|, |OC|), Section 2.3.1 (workspace, 100 bunches x 16 peduncles), Eq. 15 (60-120 deg)"
units: {length: mm, angle: deg}
frame: base          # x along the row, y towards the plants, z up; base bottom 653 mm above the floor
mount:
  base_xyz: [0, 0, 0]
  base_rpy: [0, 0, 0]
  height_above_ground: 653
target_sets:
  - name: peduncles
    generator:
      kind: stem_sectors
      x: [-200, 200]
      y: [500, 700]
      z: [497, 977]        # ripe-fruit band 1150-1630 mm above ground minus the 653 mm base height
      n_models: 100
      n_endpoints: 1000
      stem_angle: [30, 60]
      stem_azimuth: [90, 90]
      stem_length: 30
      pick_offset: 10
      shoot_length: 20
      min_angle_to_stem: 20
      sector_counts: [2, 2, 1, 11]
      max_redraws: 1000
    target:
      kind: axis_free      # tool frame R_s Rot(y, eps), |eps| <= 30 deg reached (Eq. 2, 15)
      axis: [0, 1, 0]
      bounds: [-30, 30]
      search_bands: [0, 10, 20, 30, 60, 90]
      unsolved_deviation: 90
    pre_approach: 50       # assumption: the paper states no approach distance
keep_out:
  - {name: plant_row, kind: box, x: [-400, 400], y: [720, 900], z: [0, 1500]}   # assumption: stems behind the workspace
obstacles:
  # each bunch model's main stem through its crossing point A (the models are independent plants)
  - {name: main_stem, kind: plant_stems, set: peduncles, radius: 6, length: 150, margin: 5}
notes:
  - "Obstacles (assumptions): the keep-out box, each model's 12 mm main stem 150 mm either side of A, 5 mm margin."
  - "The keep-out box and the 50 mm pre-approach are our assumptions (the paper plans no motions)."
