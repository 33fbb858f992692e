"""Agricultural arm design pipeline: studies, IK, trajectories, FMU check and reports."""
