# 7-DOF anthropomorphic tomato harvesting arm.
# Source: Peng et al., Plants 2024, 13, 3211 (seed 000): Table 2 (modified DH),
# Eq. 4 (joint limits), Eq. 14 (design bounds), Section 2.3.2 (initial design).
name: tomato7
description: 7-DOF tomato bunch harvesting arm (Peng et al. 2024)
source: "Peng et al. 2024 (seed 000), Table 2, Eq. 4, Eq. 14"
convention: modified          # rows give alpha_{i-1}, a_{i-1}, d_i, theta_i (Craig)
units: {length: mm, angle: deg}
columns: [type, a, alpha, d, theta, lower, upper]
joints:
  #  type  a    alpha  d    theta  lower  upper
  - [R,    0,   0,     d1,  0,     -170,  170]
  - [R,    0,   90,    0,   0,     -120,  120]
  - [R,    0,   -90,   d3,  0,     -170,  170]
  - [R,    0,   90,    0,   0,     -120,  120]
  - [R,    0,   -90,   d5,  0,     -170,  170]
  - [R,    0,   90,    0,   0,     -120,  120]
  - [R,    0,   -90,   d7,  0,     -180,  180]
design_variables:
  # value: the paper's initial design (Section 2.3.2); bounds: Eq. 14.
  d1: {value: 341.5, lower: 100, upper: 600}
  d3: {value: 394.0, lower: 100, upper: 500}
  d5: {value: 366.0, lower: 100, upper: 600}
  d7: {value: 400.3, lower: 275, upper: 300}
mount:
  height_above_ground: 653    # base bottom above the greenhouse floor (Section 2.2.1)
# d7 already contains the 175 mm peduncle-cutting end-effector (Eq. 14: d7 > 100 + 175),
# so the tool frame is frame 7 itself.
end_effector_length: 175
notes:
  - "The initial d7 = 400.3 mm lies outside the Eq. 14 bound 275..300 mm; the value is kept as published (a starting design, not a feasible one)."
