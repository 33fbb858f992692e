# KUKA LBR iiwa 14 R820 (7R collaborative arm), flange frame.
# Source: KUKA, "LBR iiwa 7 R800, LBR iiwa 14 R820 Specification" (dimension drawing:
# base to axis 2 = 360 mm, axis 2 to axis 4 = 420 mm, axis 4 to axis 6 = 400 mm, axis 6 to
# the media flange = 126 mm; axis ranges A1..A7 = +-170, +-120, +-170, +-120, +-170,
# +-120, +-175 deg). Standard DH as in the common iiwa models: a = 0 throughout, twists
# alternating -90, 90, 90, -90, -90, 90, 0 deg (this sign pattern makes the zero posture the
# straight, upright candle posture of KUKA's drawing).
# Check (tests/test_baselines_arms.py): at q = 0 the flange is at (0, 0, 360 + 420 + 400 + 126)
# = (0, 0, 1306) mm with the flange z axis up.
name: iiwa14
description: KUKA LBR iiwa 14 R820, flange frame (no tool)
source: "KUKA LBR iiwa 14 R820 specification (dimensions and axis ranges)"
convention: standard
units: {length: mm, angle: deg}
columns: [type, a, alpha, d, theta, lower, upper]
joints:
  #  type  a   alpha  d    theta  lower  upper
  - [R,    0,  -90,   360, 0,     -170,  170]
  - [R,    0,  90,    0,   0,     -120,  120]
  - [R,    0,  90,    420, 0,     -170,  170]
  - [R,    0,  -90,   0,   0,     -120,  120]
  - [R,    0,  -90,   400, 0,     -170,  170]
  - [R,    0,  90,    0,   0,     -120,  120]
  - [R,    0,  0,     126, 0,     -175,  175]
design_variables: {}
notes:
  - "Flange frame only; a study mounts its own end-effector (tool d) on top."
  - "Same kinematic structure as the Prubot prototype (prubot7), which the vine paper based on the iiwa."
