# 6-DOF clamping-pull-off apple picking arm.
# Source: Guo et al., INMATEH 71 (2023) (seed 002): Table 2 (standard DH) with ranges.
name: apple6
description: 6-DOF apple picking arm (Guo et al. 2023)
source: "Guo et al. 2023 (seed 002), Table 2"
convention: standard          # rows give a_i, alpha_i, d_i, theta_i (Denavit-Hartenberg)
units: {length: mm, angle: deg}
columns: [type, a, alpha, d, theta, lower, upper]
joints:
  #  type  a    alpha  d    theta  lower  upper
  - [R,    0,   90,    90,  0,     -360,  360]
  - [R,    425, 0,     0,   0,     -90,   90]
  - [R,    390, 0,     0,   0,     -180,  180]
  - [R,    0,   90,    110, 0,     -30,   30]
  - [R,    0,   -90,   90,  0,     -90,   90]
  - [R,    0,   0,     80,  0,     -90,   90]
design_variables: {}
