# Arm section of the Prubot prototype, used to derive the design indices.
# Source: Molaei & Ghatrehsamani 2022 (seed 003), Table 2; ranges of the first four
# KUKA LBR iiwa joints (Section 6).
name: prubot_arm4
description: 4R arm section of Prubot (Molaei & Ghatrehsamani 2022, Table 2)
source: "Molaei & Ghatrehsamani 2022 (seed 003), Table 2, Section 6"
convention: standard
units: {length: m, angle: deg}
columns: [type, a, alpha, d, theta, lower, upper]
joints:
  #  type  a    alpha  d     theta  lower  upper
  - [R,    0,   90,    0.45, 0,     -170,  170]
  - [R,    0,   90,    0,    0,     -120,  120]
  - [R,    0,   -90,   l2,   0,     -170,  170]
  - [R,    l3,  0,     0,    0,     -120,  120]
design_variables:
  l2: {value: 0.7, lower: 0.1, upper: 1.3}
  l3: {value: 0.7, lower: 0.1, upper: 1.3}
