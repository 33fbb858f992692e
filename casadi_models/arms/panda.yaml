# Franka Emika Panda (7R), flange frame.
# Source: Franka Control Interface documentation, "Robot and interface specifications":
# modified (Craig) DH table a, d, alpha per joint: J1 (0, 333, 0), J2 (0, 0, -90),
# J3 (0, 316, 90), J4 (82.5, 0, 90), J5 (-82.5, 384, -90), J6 (0, 0, 90), J7 (88, 0, 90),
# flange d = 107 mm (all mm, deg); joint limits (published in rad, converted here to deg with
# 4 decimals): q1, q3, q5, q7 in [-2.8973, 2.8973], q2 in [-1.7628, 1.7628],
# q4 in [-3.0718, -0.0698], q6 in [-0.0175, 3.7525] rad.
# Check (tests/test_baselines_arms.py): at q = 0 (outside the q4 range, FK only) the flange is
# at (88, 0, 333 + 316 + 384 - 107) = (88, 0, 926) mm with its z axis pointing down.
name: panda
description: Franka Emika Panda, flange frame (no tool)
source: "Franka Control Interface documentation: robot and interface specifications (DH table, joint limits)"
convention: modified          # rows give alpha_{i-1}, a_{i-1}, d_i, theta_i (Craig)
units: {length: mm, angle: deg}
columns: [type, a, alpha, d, theta, lower, upper]
joints:
  #  type  a      alpha  d    theta  lower      upper
  - [R,    0,     0,     333, 0,     -166.0031, 166.0031]
  - [R,    0,     -90,   0,   0,     -101.0010, 101.0010]
  - [R,    0,     90,    316, 0,     -166.0031, 166.0031]
  - [R,    82.5,  90,    0,   0,     -176.0012, -3.9992]
  - [R,    -82.5, -90,   384, 0,     -166.0031, 166.0031]
  - [R,    0,     90,    0,   0,     -1.0027,   215.0024]
  - [R,    88,    90,    0,   0,     -166.0031, 166.0031]
tool: {d: 107}                # the flange, 107 mm along z7 (Franka's "Flange" row)
design_variables: {}
notes:
  - "Tool d = the published flange offset; a study adds its end-effector length on top."
