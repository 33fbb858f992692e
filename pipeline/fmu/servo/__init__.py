"""The ``arm_servo`` FMU (``fmus/arm_servo``): its variables, generated FK, the
co-simulation check of planned trajectories, verification and figures."""
