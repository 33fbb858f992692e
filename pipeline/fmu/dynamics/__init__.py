"""The ``arm_dynamics`` FMU (``fmus/arm_dynamics``): its variables, the per-arm generated
dynamics, torque verdicts of planned trajectories and verification."""
