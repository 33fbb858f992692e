"""Study tomato_harvest (Peng et al., Plants 2024, 13, 3211): task-space sampling
of tomato picking models, posture-free picking reachability, NSGA-II over the arm
lengths and the validation of Section 3."""
