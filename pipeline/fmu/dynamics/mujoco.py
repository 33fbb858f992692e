"""MuJoCo as a second physics beside the arm_dynamics FMU, on the exported URDF.

:func:`mujoco_model` loads the URDF that :func:`casadi_models.urdf.write_urdf` writes
(MuJoCo's own URDF importer: the fixed ``world_to_base`` rotation carries the arm file's
gravity, MuJoCo's gravity is the URDF convention -9.81 m/s^2 along world z) and sets it up
like the FMU's passive model: armature = each motor's reflected rotor inertia
(gear_ratio^2 * rotor_inertia, read back from the URDF's ``<transmission>``), no joint
friction or damping, joint limits and contacts disabled, the classic RK4 integrator at the
FMU's internal step ``h_max``. :func:`passive_motion` runs the same free motion in both
(the FMU through fmpy with the passive controller) and returns the joint trajectories and
the mechanical energy of each, evaluated by MuJoCo's ``mj_energyPos`` / ``mj_energyVel``.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from casadi_models.arm import Arm
from casadi_models.urdf import load_urdf_arm, write_urdf


@dataclass
class PassiveMotion:
    """Free motion of one arm from (q0, qd0): time (k,), joint positions/velocities (k, n) of the FMU and
    of MuJoCo, and the energy [J] of each trajectory (k,), both evaluated by MuJoCo."""

    t: np.ndarray
    q_fmu: np.ndarray
    qd_fmu: np.ndarray
    q_mj: np.ndarray
    qd_mj: np.ndarray
    energy_fmu: np.ndarray
    energy_mj: np.ndarray


def mujoco_model(urdf: str | Path, h_max: float):
    """MuJoCo model of an exported URDF set up as the FMU's passive model (module docstring)."""
    import mujoco
    back = load_urdf_arm(urdf, tip_link="tool")   # the motors as the URDF carries them
    model = mujoco.MjModel.from_xml_path(str(urdf))
    if model.nv != back.n:
        raise ValueError(f"{urdf}: MuJoCo has {model.nv} degrees of freedom, the URDF chain {back.n} joints")
    names = [model.joint(i).name for i in range(model.njnt)]
    if names != [f"joint{i + 1}" for i in range(back.n)]:
        raise ValueError(f"{urdf}: MuJoCo joints {names}, expected joint1..joint{back.n} in chain order")
    model.dof_armature[:] = [m.reflected_inertia for m in back.dynamics.motors]
    model.dof_damping[:] = 0.0
    model.dof_frictionloss[:] = 0.0
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT) | int(mujoco.mjtDisableBit.mjDSBL_LIMIT)
    model.opt.enableflags |= int(mujoco.mjtEnableBit.mjENBL_ENERGY)
    model.opt.integrator = int(mujoco.mjtIntegrator.mjINT_RK4)
    model.opt.timestep = float(h_max)
    return model


def energy(model, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """Potential + kinetic energy [J] (k,) of states (k, n) by MuJoCo (gravity, inertias and armature)."""
    import mujoco
    data = mujoco.MjData(model)
    out = np.empty(len(q))
    for k in range(len(q)):
        data.qpos[:], data.qvel[:] = q[k], qd[k]
        mujoco.mj_forward(model, data)
        out[k] = data.energy[0] + data.energy[1]
    return out


def simulate_mujoco(model, q0, qd0, n_steps: int, every: int) -> tuple[np.ndarray, np.ndarray]:
    """MuJoCo free motion from (q0, qd0): states (k, n) every ``every`` steps of ``model.opt.timestep``."""
    import mujoco
    data = mujoco.MjData(model)
    data.qpos[:], data.qvel[:] = q0, qd0
    mujoco.mj_forward(model, data)
    Q, QD = [data.qpos.copy()], [data.qvel.copy()]
    for k in range(1, n_steps + 1):
        mujoco.mj_step(model, data)
        if k % every == 0:
            Q.append(data.qpos.copy())
            QD.append(data.qvel.copy())
    return np.array(Q), np.array(QD)


def passive_motion(arm: Arm, fmu_path: str | Path, urdf_dir: str | Path, q0, qd0=None, *, duration: float = 2.0,
                   step: float = 0.01, h_max: float = 1e-3) -> PassiveMotion:
    """The same passive motion (no torque, no friction) in the dynamics FMU and in MuJoCo on the exported URDF.

    The FMU runs with the passive controller, internal RK4 step ``h_max`` [s] and
    communication step ``step`` [s]; MuJoCo with RK4 at ``h_max`` (``step / h_max`` must be
    an integer). Returns states at every communication point.
    """
    from pipeline.fmu.dynamics.check import DynamicsFMU
    from pipeline.fmu.dynamics.model import DynamicsSettings, dynamics_parameters

    every = round(step / h_max)
    if abs(every * h_max - step) > 1e-12 * step:
        raise ValueError(f"step {step} s is not a multiple of h_max {h_max} s")
    q0 = np.asarray(q0, float)
    qd0 = np.zeros(arm.n) if qd0 is None else np.asarray(qd0, float)
    urdf = write_urdf(arm, Path(urdf_dir) / f"{arm.name}.urdf")
    model = mujoco_model(urdf, h_max)
    n_comm = round(duration / step)
    t = np.arange(n_comm + 1) * step
    params = dynamics_parameters(arm, DynamicsSettings("passive", omega=1.0, zeta=1.0, h_max=h_max), q0=q0, qd0=qd0,
                                 friction=False)
    Z = np.zeros((t.size, arm.n))
    with DynamicsFMU(fmu_path) as f:
        sim = f.simulate(t, Z + q0, Z, Z, params, step)
    if not sim.ok:
        raise RuntimeError(f"{fmu_path}: {sim.message}")
    q_mj, qd_mj = simulate_mujoco(model, q0, qd0, n_comm * every, every)
    q_f, qd_f = sim.signals["q"], sim.signals["qd"]
    return PassiveMotion(t=sim.t, q_fmu=q_f, qd_fmu=qd_f, q_mj=q_mj, qd_mj=qd_mj, energy_fmu=energy(model, q_f, qd_f),
                         energy_mj=energy(model, q_mj, qd_mj))
