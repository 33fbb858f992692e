"""The FMU-wrapped arm check: build the ``arm_servo`` co-simulation FMU from
``fmus/arm_servo``, co-simulate planned trajectories with fmpy, check them against
limits, and verify the FMU against the pipeline's FK and an independent scipy
integration of the same equations.
"""
