# 7R 'Prubot' grapevine cane pruning arm.
# Source: Molaei & Ghatrehsamani, AgriEngineering 2022, 4, 606-625:
# Table 1 (standard DH), joint ranges of KUKA LBR iiwa (Section 6), final design
# l2 = l3 = 0.7 m (Section 9), l1 = 0.45 m and l4 = 0.44 m (Section 10).
name: prubot7
description: 7R Prubot vine pruning arm with its 0.44 m end-effector (Molaei & Ghatrehsamani 2022)
source: "Molaei & Ghatrehsamani 2022, Table 1, Sections 6, 8, 10"
convention: standard
units: {length: m, angle: deg}
columns: [type, a, alpha, d, theta, lower, upper]
joints:
  # The extracted Table 1 prints the twist of joints 2, 4, 6 as an over-lined pi/2. Joints 4
  # and 6 are read as +pi/2 (with -pi/2 the forearm or hand folds back at zero and the reach
  # l2 + l3 of Eq. 3-4 is never attained). Joint 2 is read as -pi/2, against Table 2's +pi/2:
  # with +pi/2 the upper arm points back through the base (-z0) at zero, i.e. into the wall
  # the base is fixed to (Section 10); with -pi/2 the zero posture is the straight KUKA iiwa
  # posture along +z0 and the elbow clears the wall by l1 - l2 sin(30 deg) = 0.10 m = the link
  # radius at the joint-2 limits +-120 deg, which is the paper's reason for l1 = 0.45 m.
  #  type  a    alpha  d    theta  lower  upper
  - [R,    0,   90,    0.45, 0,    -170,  170]
  - [R,    0,   -90,   0,    0,    -120,  120]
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
  - "Twist of joints 4 and 6 read as +pi/2 and of joint 2 as -pi/2 (the text extraction shows an over-lined pi/2): only this reading gives a straight zero posture along +z0 and the 0.10 m elbow-to-wall clearance behind l1 = 0.45 m (Section 10). The arm-section indices do not depend on this sign (tests/test_vine_prune.py)."
# Inertial data: the paper states none. A stated construction model (assumption); l2 and l3
# set the masses of the upper arm and forearm tubes.
dynamics:
  source: "Construction model (assumption; Molaei & Ghatrehsamani 2022 give no masses, motors or payload)"
  units: {mass: kg}
  # The base is fixed to the wall with z0 towards the vine and y0 up (pipeline/vine_prune/
  # evaluation.py base_pose), so gravity is -y0.
  gravity: [0, -9.81, 0]      # m/s^2 in the base frame
  construction:
    density: 2700             # kg/m^3, aluminium 6061-T6
    tube: {outer_diameter: 0.1, wall: 0.005}   # m (this file's length unit)
    modules:
      - {mass: 3.0, diameter: 0.11, length: 0.12}
      - {mass: 3.0, diameter: 0.11, length: 0.12}
      - {mass: 1.8, diameter: 0.09, length: 0.10}
      - {mass: 1.8, diameter: 0.09, length: 0.10}
      - {mass: 0.8, diameter: 0.07, length: 0.08}
      - {mass: 0.8, diameter: 0.07, length: 0.08}
      - {mass: 0.8, diameter: 0.07, length: 0.08}
  payload: {mass: 1.5, com: [0, 0, -0.1], radius: 0.06}   # electric pruning shears + cut cane
  motor_columns: [gear_ratio, rated_torque, peak_torque, max_speed, rotor_inertia, viscous, coulomb]
  motors:
    - [100, 80, 160, 180, 1.2e-5, 0, 0]
    - [100, 80, 160, 180, 1.2e-5, 0, 0]
    - [100, 40, 80, 180, 6.0e-6, 0, 0]
    - [100, 40, 80, 180, 6.0e-6, 0, 0]
    - [100, 10, 25, 360, 2.0e-6, 0, 0]
    - [100, 10, 25, 360, 2.0e-6, 0, 0]
    - [100, 10, 25, 360, 2.0e-6, 0, 0]
  assumptions:
    - "Links are aluminium 6061 tubes (100 mm outer diameter, 5 mm wall) along the DH offsets, their masses following l2 and l3; motor modules 3.0 / 1.8 / 0.8 kg; payload 1.5 kg (pruning shears and cane) 100 mm behind the tool point."
    - "Harmonic-drive servo classes (100:1): 80/160, 40/80, 10/25 N m rated/peak; friction not stated (0)."
