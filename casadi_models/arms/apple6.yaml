# 6-DOF clamping-pull-off apple picking arm.
# Source: Guo et al., INMATEH 71 (2023): Table 2 (standard DH) with ranges.
name: apple6
description: 6-DOF apple picking arm (Guo et al. 2023)
source: "Guo et al. 2023, Table 2"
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
# Inertial data: the paper states none. A stated construction model (assumption):
dynamics:
  source: "Construction model (assumption; Guo et al. 2023 give no masses, motors or payload)"
  units: {mass: kg}
  gravity: [0, 0, -9.81]      # m/s^2 in the base frame (base upright on the platform)
  construction:
    density: 2700             # kg/m^3, aluminium 6061-T6 tubes along every DH offset
    tube: {outer_diameter: 80, wall: 4}
    modules:                  # motor + gear of each joint, a solid cylinder on its axis
      - {mass: 3.0, diameter: 110, length: 120}
      - {mass: 3.0, diameter: 110, length: 120}
      - {mass: 1.8, diameter: 90, length: 100}
      - {mass: 0.8, diameter: 70, length: 80}
      - {mass: 0.8, diameter: 70, length: 80}
      - {mass: 0.8, diameter: 70, length: 80}
  # clamping pull-off end effector 1.2 kg centred 40 mm behind the tool point, plus an
  # apple 0.25 kg at it: 1.45 kg, 33 mm behind the tool point
  payload: {mass: 1.45, com: [0, 0, -33], radius: 60}
  motor_columns: [gear_ratio, rated_torque, peak_torque, max_speed, rotor_inertia, viscous, coulomb]
  motors:
    - [100, 80, 160, 180, 1.2e-5, 0, 0]
    - [100, 80, 160, 180, 1.2e-5, 0, 0]
    - [100, 40, 80, 180, 6.0e-6, 0, 0]
    - [100, 10, 25, 360, 2.0e-6, 0, 0]
    - [100, 10, 25, 360, 2.0e-6, 0, 0]
    - [100, 10, 25, 360, 2.0e-6, 0, 0]
  assumptions:
    - "Links are aluminium 6061 tubes (2700 kg/m^3, 80 mm outer diameter, 4 mm wall) along the DH offsets; motor + gear modules 3.0 / 1.8 / 0.8 kg on the joint axes; payload 1.45 kg (end effector 1.2 kg + apple 0.25 kg)."
    - "Harmonic-drive servo classes (100:1): large 80/160 N m rated/peak, medium 40/80 N m, small 10/25 N m; friction not stated (0)."
