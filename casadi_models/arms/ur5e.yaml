# Universal Robots UR5e (6R collaborative arm), flange frame.
# Source: Universal Robots, "DH parameters for calculations of kinematics and dynamics"
# (universal-robots.com support article, UR5e row): standard DH d1 = 162.5, a2 = -425,
# a3 = -392.2, d4 = 133.3, d5 = 99.7, d6 = 99.6 mm, alpha = 90, 0, 0, 90, -90, 0 deg;
# joint ranges +-360 deg for every joint (UR5e technical specifications).
# Check (tests/test_baselines_arms.py): at q = 0 the flange is at
# (a2 + a3, -(d4 + d6), d1 - d5) = (-817.2, -232.9, 62.8) mm, as UR's DH article states.
name: ur5e
description: Universal Robots UR5e, flange frame (no tool)
source: "Universal Robots DH parameter article (UR5e) and UR5e technical specifications"
convention: standard          # rows give a_i, alpha_i, d_i, theta_i
units: {length: mm, angle: deg}
columns: [type, a, alpha, d, theta, lower, upper]
joints:
  #  type  a       alpha  d      theta  lower  upper
  - [R,    0,      90,    162.5, 0,     -360,  360]
  - [R,    -425,   0,     0,     0,     -360,  360]
  - [R,    -392.2, 0,     0,     0,     -360,  360]
  - [R,    0,      90,    133.3, 0,     -360,  360]
  - [R,    0,      -90,   99.7,  0,     -360,  360]
  - [R,    0,      0,     99.6,  0,     -360,  360]
design_variables: {}
notes:
  - "Flange frame only; a study mounts its own end-effector (tool d) on top."
