name: mushroom_far
description: A second shelf 3 m away, out of reach of any design in bounds
source: "Example: our own geometry"
units: {length: mm, angle: deg}
frame: base
target_sets:
  - name: caps
    generator: {kind: box, x: [3000, 3400], y: [-600, 600], z: [250, 450], n: 50}
    target: {kind: position}
    pre_approach: 50
