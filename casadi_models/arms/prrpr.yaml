# PRRPR tomato side-shoot pruning arm.
# Source: Ma et al., Agriculture 2024, 14, 359 (seed 001): Table 1 (modified DH),
# joint ranges of Section 3.1, design variables of Section 4.
name: prrpr
description: PRRPR upward-looking tomato pruning arm (Ma et al. 2024)
source: "Ma et al. 2024 (seed 001), Table 1, Section 3.1, Section 4"
convention: modified
units: {length: mm, angle: deg}
columns: [type, a, alpha, d, theta, lower, upper]
joints:
  # For a prismatic joint the joint variable is d_i and the d column is a constant
  # offset added to it; for a revolute joint theta column is the offset added to q_i.
  #  type  a      alpha  d      theta  lower  upper
  - [P,    0,     -90,   0,     0,     0,     d1max]   # slide along the plant row
  - [R,    0,     90,    137.5, 0,     -90,   90]      # waist
  - [R,    0,     -90,   122,   0,     0,     90]      # shoulder (paper: 0 <= theta3 < pi/2)
  - [P,    172.5, 90,    0,     0,     0,     d4max]   # telescope
  - [R,    0,     0,     390,   0,     0,     180]     # wrist roll
design_variables:
  # value: the prototype ranges of Section 3.1 (d1 <= 320 mm, d4 <= 440 mm).
  # The paper's optimum is d1max = 953.149 mm, d4max = 632.320 mm; it states no search
  # bounds, so the bounds below cover its Fig. 6-7 sweeps (assumption).
  d1max: {value: 320, lower: 100, upper: 1200}
  d4max: {value: 440, lower: 100, upper: 1000}
