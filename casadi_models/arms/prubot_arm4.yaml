# Arm section of the Prubot prototype (Molaei & Ghatrehsamani 2022, Table 2), used to
# derive the design indices: a view of prubot7.yaml (Table 1), so both share one source of
# lengths, twists and ranges (casadi_models/views.py).
#
# The section is prubot7's joints 1-4 with the wrist centre (joint 5's d5 = l3 along z4) as its
# point; views.py writes that point as Table 2 does, a4 = l3 with twist 0. Two entries of the
# printed Table 2 differ from prubot7 and are read here:
# - Joint 2's twist: Table 2 prints +pi/2, Table 1 an over-lined (garbled) pi/2 that prubot7 reads
#   as -pi/2. The view takes prubot7's. The arm-section indices do not depend on this sign: the
#   +pi/2 reading equals the -pi/2 one at q2 + 180 deg, and det(J J^T) and the volume element
#   depend on q2 through sin^2, cos^2 and sin q2 cos q2 only (tests/test_vine_prune.py; the
#   variant is computed and reported, config vine_prune.readings).
# - Joint 4's zero: Table 2's theta4 = 0 with a4 = l3 puts the forearm at 90 deg to the upper
#   arm at q4 = 0 (prubot7, like the KUKA iiwa, is straight at q4 = 0), and the paper applies the
#   iiwa range +-120 deg to that q4: Eq. 15's printed 15 digits come from exactly this joint box
#   (config/paper_notes.yaml). zero_shift_deg 4: 90 keeps Table 2's q4; the reading with prubot7's
#   q4 (no shift) is computed and reported beside it.
name: prubot_arm4
view_of: prubot7
description: 4R arm section of Prubot (Molaei & Ghatrehsamani 2022, Table 2), a view of prubot7
source: "Molaei & Ghatrehsamani 2022, Table 2, Section 6"
joints: 4
point: next_d
zero_shift_deg: {"4": 90}
notes:
  - "View of prubot7 (joints 1-4, wrist centre l3 along z4): joint 2's twist is prubot7's -pi/2 (Table 2 prints +pi/2; the indices do not depend on the sign); q4 is Table 2's, zero at the 90-deg elbow, with the iiwa range +-120 deg."
