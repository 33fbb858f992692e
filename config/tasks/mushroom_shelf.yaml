# Mushroom caps on one growing shelf in front of the arm (test fixture of tests/test_selection.py).
name: mushroom_shelf
description: Mushroom caps on a 1.2 m wide growing shelf, reached by position only
source: "Test fixture: our own shelf geometry (no paper)"
units: {length: mm, angle: deg}
frame: base
target_sets:
  - name: caps
    generator: {kind: box, x: [300, 700], y: [-600, 600], z: [250, 450], n: 200}
    target: {kind: position}
    pre_approach: 50
