"""The FMU-wrapped arm check: build the ``arm_servo`` co-simulation FMU from
``fmus/arm_servo``, co-simulate planned trajectories with fmpy, check them against
limits, and verify the FMU against the pipeline's FK and an independent scipy
integration of the same equations. Torque verdicts: the ``arm_dynamics`` FMU from
``fmus/arm_dynamics`` (rigid-body dynamics generated per arm by CasADi; subpackage
``dynamics``: ``codegen``, ``model``, ``verify``, ``check``), and MuJoCo as a second physics
on the exported URDFs (``dynamics.mujoco``, used by the tests). The servo FMU's modules are
in subpackage ``servo``.
"""
