"""The FMU-wrapped arm check: build the ``arm_servo`` co-simulation FMU from
``fmus/arm_servo``, co-simulate planned trajectories with fmpy, check them against
limits, and verify the FMU against the pipeline's FK and an independent scipy
integration of the same equations. Torque verdicts: the ``arm_dynamics`` FMU from
``fmus/arm_dynamics`` (rigid-body dynamics generated per arm by CasADi; modules
``dynamics_codegen``, ``dynamics_model``, ``dynamics_verify``, ``dynamics_check``), and
MuJoCo as a second physics on the exported URDFs (``mujoco_compare``, used by the tests).
"""
