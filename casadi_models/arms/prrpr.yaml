# PRRPR tomato side-shoot pruning arm.
# Source: Ma et al., Agriculture 2024, 14, 359: Table 1 (modified DH),
# joint ranges of Section 3.1, design variables of Section 4.
name: prrpr
description: PRRPR upward-looking tomato pruning arm (Ma et al. 2024)
source: "Ma et al. 2024, Table 1, Section 3.1, Section 4"
convention: modified
units: {length: mm, angle: deg}
columns: [type, a, alpha, d, theta, lower, upper]
joints:
  # For a prismatic joint the joint variable is d_i and the d column is a constant
  # offset added to it; for a revolute joint theta column is the offset added to q_i.
  #  type  a      alpha  d      theta  lower  upper
  - [P,    0,     -90,   0,     0,     0,     d1max]   # slide along the plant row
  - [R,    0,     90,    137.5, 0,     -90,   90]      # waist
  - [R,    0,     -90,   122,   0,     0,     90]      # shoulder (paper: 0 <= theta3 < pi/2)
  - [P,    172.5, 90,    0,     0,     0,     d4max]   # telescope
  - [R,    0,     0,     390,   0,     0,     180]     # wrist roll
design_variables:
  # value: the prototype ranges of Section 3.1 (d1 <= 320 mm, d4 <= 440 mm).
  # The paper's optimum is d1max = 953.149 mm, d4max = 632.320 mm; it states no search
  # bounds, so the bounds below cover its Fig. 6-7 sweeps (assumption).
  d1max: {value: 320, lower: 100, upper: 1200}
  d4max: {value: 440, lower: 100, upper: 1000}
# Inertial data: the paper states none. A stated construction model (assumption); the
# telescope (joint 4) carries a tube as long as its stroke d4max, so d4max sets its mass.
# the 390 mm wrist row (d5) contains the pruning cutter (assumption: 150 mm, its 60 mm blades the
# part that must reach the branch); capsules for collision checks (assumption: the 60 mm tubes)
end_effector_length: 150
collision:
  link_radius: 30
  end_effector: {radius: 30, length: 150, tip: 60}
  source: "assumption: 60 mm tubes (dynamics.construction), a 60 mm cutter with 60 mm blades"
dynamics:
  source: "Construction model (assumption; Ma et al. 2024 give no masses, motors or payload)"
  units: {mass: kg}
  gravity: [0, 0, -9.81]      # m/s^2 in the base frame (z0 up: the arm looks upward)
  construction:
    density: 2700             # kg/m^3, aluminium 6061-T6
    tube: {outer_diameter: 60, wall: 3}
    modules:
      - {mass: 2.5, diameter: 90, length: 150}   # slide carriage drive (fixed rail: on the base)
      - {mass: 1.8, diameter: 90, length: 100}   # waist
      - {mass: 1.8, diameter: 90, length: 100}   # shoulder
      - {mass: 1.5, diameter: 70, length: 150}   # telescope ball-screw drive
      - {mass: 0.8, diameter: 70, length: 80}    # wrist roll
    stroke_tubes: [false, false, false, true, false]
  payload: {mass: 0.65, com: [0, 0, -30], radius: 50}   # pruning cutter 0.6 kg + side shoot 0.05 kg
  # prismatic joints: ball screw of 10 mm lead, gear_ratio 2 pi / 0.01 m = 628.3 rad/m,
  # force N, speed mm/s; revolute: harmonic drive 100:1
  motor_columns: [gear_ratio, rated_torque, peak_torque, max_speed, rotor_inertia, viscous, coulomb]
  motors:
    - [628.3, 300, 600, 500, 6.0e-6, 0, 0]
    - [100, 40, 80, 180, 6.0e-6, 0, 0]
    - [100, 40, 80, 180, 6.0e-6, 0, 0]
    - [628.3, 200, 400, 500, 2.0e-6, 0, 0]
    - [100, 10, 25, 360, 2.0e-6, 0, 0]
  assumptions:
    - "Links are aluminium 6061 tubes (60 mm outer diameter, 3 mm wall) along the DH offsets; the telescope carries a tube of its stroke length d4max; motor modules 2.5 / 1.8 / 1.5 / 0.8 kg; payload 0.65 kg."
    - "Slide and telescope by ball screws of 10 mm lead (300/600 N and 200/400 N rated/peak); revolute joints harmonic drives 100:1; friction not stated (0)."
