"""Study tomato_prune (Ma et al., Agriculture 2024, 14, 359): posture-optimal IK of
the PRRPR pruning arm over 210,000 branch growth forms, reachability v(d1max, d4max) and the
design of the two prismatic lengths."""
