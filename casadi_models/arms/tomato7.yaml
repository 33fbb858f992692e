# 7-DOF anthropomorphic tomato harvesting arm.
# Source: Peng et al., Plants 2024, 13, 3211: Table 2 (modified DH),
# Eq. 4 (joint limits), Eq. 14 (design bounds), Section 2.3.2 (initial design).
name: tomato7
description: 7-DOF tomato bunch harvesting arm (Peng et al. 2024)
source: "Peng et al. 2024, Table 2, Eq. 4, Eq. 14"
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
# Capsule bodies for collision checks (assumption; the paper models no collisions): the 80 mm
# construction tubes, the 175 mm end effector a 30 mm radius capsule whose first 50 mm (the
# cutting blades that must reach the peduncle beside the main stem) is not a body.
collision:
  link_radius: 40
  end_effector: {radius: 30, length: 175, tip: 50}
  source: "assumption: 80 mm tubes (dynamics.construction), 60 mm end effector, 50 mm blades"
notes:
  - "The initial d7 = 400.3 mm lies outside the Eq. 14 bound 275..300 mm; the value is kept as published (a starting design, not a feasible one)."
# Inertial data: the paper states none. A stated construction model (assumption), evaluated
# symbolically so that d1, d3, d5, d7 set the link masses (casadi_models/inertia.py):
dynamics:
  source: "Construction model (assumption; Peng et al. 2024 give no masses, motors or payload)"
  units: {mass: kg}
  gravity: [0, 0, -9.81]      # m/s^2 in the base frame (base upright on the floor, Section 2.2.1)
  construction:
    density: 2700             # kg/m^3, aluminium 6061-T6 tubes along every DH offset
    tube: {outer_diameter: 80, wall: 4}
    # motor + gear module of each joint: a solid cylinder on the joint axis, carried by the
    # body before the joint (joint 1's by the fixed base)
    modules:
      - {mass: 3.0, diameter: 110, length: 120}
      - {mass: 3.0, diameter: 110, length: 120}
      - {mass: 1.8, diameter: 90, length: 100}
      - {mass: 1.8, diameter: 90, length: 100}
      - {mass: 0.8, diameter: 70, length: 80}
      - {mass: 0.8, diameter: 70, length: 80}
      - {mass: 0.8, diameter: 70, length: 80}
  # peduncle-cutting end effector (1.0 kg, its centre 87.5 mm behind the tool point, inside d7)
  # plus a tomato bunch (0.5 kg) at the tool point: 1.5 kg, 58.3 mm behind it
  payload: {mass: 1.5, com: [0, 0, -58.3], radius: 60}
  # harmonic-drive servo classes (assumption): large 100:1, 80/160 N m; medium 100:1, 40/80 N m;
  # small 100:1, 10/25 N m; rotor inertia kg m^2 (motor side); friction not stated (0)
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
    - "Links are aluminium 6061 tubes (2700 kg/m^3, 80 mm outer diameter, 4 mm wall) along the DH offsets; their masses follow the design variables d1, d3, d5, d7."
    - "Motor + gear modules of 3.0 / 1.8 / 0.8 kg (large / medium / small harmonic-drive servos) on the joint axes; payload 1.5 kg (end effector 1.0 kg + tomato bunch 0.5 kg)."
