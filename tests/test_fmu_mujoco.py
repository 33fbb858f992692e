"""MuJoCo as a second physics: every arm with dynamics moves passively for 1.5 s in MuJoCo
(on the exported URDF, through MuJoCo's own URDF importer) and in the arm_dynamics FMU from
the same state; joint trajectories and energy agree.

Tolerance, and why: both integrate the same ODE (M(q) qdd + h(q, qd) = 0 with M including
each motor's reflected rotor inertia, MuJoCo's armature) with the same classic RK4 at the
same step (h_max = 1 ms, no contacts, limits or friction), so a step differs only by
rounding (1e-16) from the different evaluation orders (CasADi RNEA + Cholesky against
MuJoCo's composite rigid body + LTDL). The passive arms are chaotic multi-link pendulums
that amplify rounding about 1e4-fold per second (measured on iiwa14: 2.5e-11 rad at 1 s,
3.6e-9 rad at 1.5 s, 5.3e-7 rad at 2 s, 12 rad at 3 s). Over 1.5 s the largest measured difference of
all arms is 3.6e-9 rad and 7.5e-8 rad/s (iiwa14), energies agree to 5.8e-11 J: the tolerances
1e-7 rad (m), 1e-5 rad/s (m/s) and 1e-8 J leave a factor 28 or more, while a modelling
difference (armature left out, gravity along the wrong axis) is far beyond them
(:func:`test_leaving_out_the_armature_is_seen`). Each energy drifts by RK4's truncation
error only, at most 2.4e-5 J over 1.5 s (tolerance 1e-4 J). Start: the joint ranges' middle
40 % drawn with seed 0, at rest.
"""
from __future__ import annotations

import numpy as np
import pytest

from casadi_models import available_arms, load_arm

mujoco = pytest.importorskip("mujoco")

from pipeline.fmu.dynamics.model import DynamicsSettings, build_dynamics_fmu  # noqa: E402
from pipeline.fmu.dynamics.mujoco import mujoco_model, passive_motion, simulate_mujoco  # noqa: E402

H_MAX = 1e-3
DURATION = 1.5
TOL_Q, TOL_QD, TOL_E, TOL_DRIFT = 1e-7, 1e-5, 1e-8, 1e-4
ARMS = [a for a in available_arms() if load_arm(a).dynamics is not None
        and load_arm(a).dynamics.motors]


def _start(arm, seed: int = 0) -> np.ndarray:
    lo, hi = arm.joint_limits()
    return lo + (hi - lo) * np.random.default_rng(seed).uniform(0.3, 0.7, arm.n)


@pytest.fixture(scope="module")
def dyn_fmus(tmp_path_factory):
    d = tmp_path_factory.mktemp("mujoco_fmus")
    settings = DynamicsSettings("passive", omega=1.0, zeta=1.0, h_max=H_MAX)
    return {a: build_dynamics_fmu(a, d / f"arm_dynamics_{a}.fmu", settings) for a in ARMS}


def test_every_arm_with_dynamics_is_compared():
    assert set(ARMS) >= {"apple6", "iiwa14", "panda", "prrpr", "prubot7", "tomato7", "ur5e"}


@pytest.mark.parametrize("name", ARMS)
def test_mujoco_agrees_with_the_dynamics_fmu_in_free_motion(name, dyn_fmus, tmp_path):
    arm = load_arm(name)
    r = passive_motion(arm, dyn_fmus[name], tmp_path, _start(arm), duration=DURATION, h_max=H_MAX)
    assert r.t[-1] == pytest.approx(DURATION) and np.ptp(r.q_fmu, axis=0).max() > 0.5   # the arm really moves
    assert np.abs(r.q_fmu - r.q_mj).max() <= TOL_Q
    assert np.abs(r.qd_fmu - r.qd_mj).max() <= TOL_QD
    assert np.abs(r.energy_fmu - r.energy_mj).max() <= TOL_E
    for E in (r.energy_fmu, r.energy_mj):
        assert np.abs(E - E[0]).max() <= TOL_DRIFT


def test_leaving_out_the_armature_is_seen(dyn_fmus, tmp_path):
    """The comparison is sensitive: MuJoCo without the reflected rotor inertia leaves the tolerance at once."""
    arm = load_arm("prubot7")
    q0 = _start(arm)
    r = passive_motion(arm, dyn_fmus["prubot7"], tmp_path, q0, duration=0.2, h_max=H_MAX)
    model = mujoco_model(tmp_path / "prubot7.urdf", H_MAX)
    assert model.dof_armature == pytest.approx([m.reflected_inertia for m in arm.dynamics.motors])
    model.dof_armature[:] = 0.0
    q, _ = simulate_mujoco(model, q0, np.zeros(arm.n), 200, 10)
    assert np.abs(q - r.q_fmu).max() > 1e3 * TOL_Q
