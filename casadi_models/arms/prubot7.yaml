# 7R 'Prubot' grapevine cane pruning arm.
# Source: Molaei & Ghatrehsamani, AgriEngineering 2022, 4, 606-625 (seed 003):
# Table 1 (standard DH), joint ranges of KUKA LBR iiwa (Section 6), final design
# l2 = l3 = 0.7 m (Section 9), l1 = 0.45 m and l4 = 0.44 m (Section 10).
name: prubot7
description: 7R Prubot vine pruning arm with its 0.44 m end-effector (Molaei & Ghatrehsamani 2022)
source: "Molaei & Ghatrehsamani 2022 (seed 003), Table 1, Sections 6, 8, 10"
convention: standard
units: {length: m, angle: deg}
columns: [type, a, alpha, d, theta, lower, upper]
joints:
  # The extracted Table 1 prints the twist of joints 2, 4, 6 as an over-lined pi/2; Table 2
  # prints joint 2 as +pi/2, so all three are read as +pi/2 (assumption, see notes).
  #  type  a    alpha  d    theta  lower  upper
  - [R,    0,   90,    0.45, 0,    -170,  170]
  - [R,    0,   90,    0,    0,    -120,  120]
  - [R,    0,   -90,   l2,   0,    -170,  170]
  - [R,    0,   90,    0,    0,    -120,  120]
  - [R,    0,   -90,   l3,   0,    -170,  170]
  - [R,    0,   90,    0,    0,    -120,  120]
  - [R,    0,   0,     0.44, 0,    -170,  170]
design_variables:
  # value: the chosen design; bounds: Eq. 20 (0.1 < l2, l3 < 1.3 m).
  l2: {value: 0.7, lower: 0.1, upper: 1.3}
  l3: {value: 0.7, lower: 0.1, upper: 1.3}
notes:
  - "Twist of joints 2, 4 and 6 read as +pi/2: the text extraction shows an over-lined pi/2 and Table 2 shows +pi/2 for joint 2."
