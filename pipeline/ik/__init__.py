"""The IK benchmark's baselines (:mod:`~pipeline.ik.baselines`): the papers' PSO, per-pose
IPOPT and roboticstoolbox, run on the same targets as the batched engine
(:func:`casadi_models.ik.solve_ik`)."""
