# A crop none of the four papers covers: greenhouse sweet pepper (Capsicum annuum) on a
# glasshouse row, harvested from a trolley in the path between two rows.
name: sweet_pepper
description: Sweet-pepper fruits about the stems of a greenhouse row, cut with the tool axis within 30 deg of horizontal towards the stem
source: >-
  Row geometry: Turk. J. Agric. For. 27(1), article 5 (2003), glasshouse pepper (Capsicum annuum)
  plant density and pruning (https://journals.tubitak.gov.tr/agriculture/vol27/iss1/5/): rows 80 cm
  apart, within-row spacings 15, 30 and 45 cm, one to four shoots per plant (80 x 30 cm used here).
  Fruit band, fruit-to-stem distance, base height and approach cone are our assumptions (notes).
units: {length: mm, angle: deg}
frame: world         # x along the row, y from the aisle towards the row, z up from the floor
mount:
  base_xyz: [0, 0, 900]     # arm base on the trolley, 900 mm above the floor (assumption)
  base_rpy: [0, 0, 0]
  height_above_ground: 900
target_sets:
  - name: fruits
    generator:
      kind: plant_row
      start: [-450, 400]    # first plant; the row 400 mm from the base axis: half the 80 cm row distance (source)
      spacing: 300          # within-row spacing 30 cm (source)
      n_plants: 4
      per_plant: 25
      radius: [40, 120]     # fruit centre from the stem axis (assumption)
      z: [800, 1700]        # harvested fruit band above the floor (assumption)
      sector: [-150, -30]   # the aisle side of each stem (azimuth from +x)
    target:
      kind: cone            # tool axis within 0-30 deg of the horizontal direction to the stem, roll free (assumption)
      angle: [0, 30]
    pre_approach: 100
keep_out:
  - {name: row_canopy, kind: box, x: [-700, 700], y: [450, 700], z: [0, 2500]}   # behind the stems (assumption)
  - {name: heating_pipes, kind: box, x: [-2000, 2000], y: [-100, 800], z: [0, 150]}
obstacles:
  - {name: stems, kind: plant_stems, set: fruits, radius: 7, z: [0, 2000], margin: 10}   # 14 mm stems (assumption)
  - {name: floor, kind: half_space, normal: [0, 0, 1], offset: 0, margin: 20}
notes:
  - "Obstacles: the keep-out boxes, each plant's stem as a 14 mm capsule with a 10 mm margin, the floor (assumptions)."
  - "Values marked assumption are ours (typical high-wire greenhouse values, not taken from the source)."
