"""Symbolic dynamics against roboticstoolbox's rne and pinocchio's C++ RNEA on random states."""
import numpy as np
import pinocchio as pin
import pytest
import roboticstoolbox as rtb

from casadi_models import available_arms, load_arm
from casadi_models.dynamics import build_dynamics
from casadi_models.inertia import numeric_bodies
from casadi_models.urdf import write_urdf

TOL = 1e-9


def rtb_robot(arm, p):
    """The arm as a roboticstoolbox DHRobot with our bodies (payload included) at design p."""
    links = []
    for j, (m, c, I) in zip(arm.joints, numeric_bodies(arm, p)):
        a, alpha, d, theta = (arm.resolve(e, p) for e in (j.a, j.alpha, j.d, j.theta))
        kw = dict(a=a, alpha=alpha, m=m, r=c, I=I, G=1.0, Jm=0.0, B=0.0, Tc=[0.0, 0.0])
        if j.type == "R":
            cls = rtb.RevoluteDH if arm.convention == "standard" else rtb.RevoluteMDH
            links.append(cls(d=d, offset=theta, **kw))
        else:
            cls = rtb.PrismaticDH if arm.convention == "standard" else rtb.PrismaticMDH
            links.append(cls(theta=theta, offset=d, **kw))
    robot = rtb.DHRobot(links, name=arm.name)
    robot.gravity = np.array(arm.dynamics.gravity)
    return robot


def random_states(arm, rng, n, p=None):
    lo, hi = arm.joint_limits(p)
    q = lo + (hi - lo) * rng.random((n, arm.n))
    return q, rng.uniform(-2, 2, (n, arm.n)), rng.uniform(-5, 5, (n, arm.n))


def random_design(arm, rng):
    lo, hi = arm.design_bounds
    return lo + (hi - lo) * rng.random(lo.size)


# prrpr is left out: roboticstoolbox 1.5.0's rne is wrong for prismatic modified-DH joints
# (same FK, but its M(q) differs from the kinetic-energy M by several kg); the prismatic case is
# checked against pinocchio and against M from the link Jacobians below.
@pytest.mark.parametrize("name", ["tomato7", "apple6", "prubot7", "ur5e", "iiwa14", "panda"])
def test_rnea_matches_roboticstoolbox(name):
    arm = load_arm(name)
    dyn = build_dynamics(arm, coriolis=False)
    rng = np.random.default_rng(16)
    for p in [arm.p0, random_design(arm, rng)]:
        robot = rtb_robot(arm, p)
        q, qd, qdd = random_states(arm, rng, 6, p)
        ours = dyn.rnea(q, qd, qdd, p)
        ref = np.array([robot.rne(q[k], qd[k], qdd[k]) for k in range(len(q))])
        assert np.abs(ours - ref).max() < TOL * max(1.0, np.abs(ref).max())
        M_ref = robot.inertia(q[0]) + np.diag([m.reflected_inertia for m in arm.dynamics.motors])
        assert np.abs(dyn.mass_matrix(q[0], p) - M_ref).max() < TOL
        assert np.abs(dyn.gravity(q[0], p) - robot.gravload(q[0])).max() < TOL * max(1.0, np.abs(ref).max())


@pytest.mark.parametrize("name", available_arms())
def test_rnea_matches_pinocchio_from_exported_urdf(name, tmp_path):
    arm = load_arm(name)
    dyn = build_dynamics(arm, coriolis=False)
    rng = np.random.default_rng(7)
    p = random_design(arm, rng) if arm.design_variables else arm.p0
    model = pin.buildModelFromUrdf(str(write_urdf(arm, tmp_path / f"{name}.urdf", p)))
    # pinocchio's default gravity, -9.81 along the URDF's world z: the exported world_to_base
    # joint turns the base so that this is the arm file's gravity (casadi_models/urdf.py)
    data = model.createData()
    q, qd, qdd = random_states(arm, rng, 5, p)
    ours = dyn.rnea(q, qd, qdd, p)
    for k in range(len(q)):
        ref = pin.rnea(model, data, q[k], qd[k], qdd[k])
        assert np.abs(ours[k] - ref).max() < TOL * max(1.0, np.abs(ref).max())
    M = pin.crba(model, data, q[0])
    M = np.triu(M) + np.triu(M, 1).T
    J = np.diag([m.reflected_inertia for m in arm.dynamics.motors])
    assert np.abs(dyn.mass_matrix(q[0], p) - J - M).max() < TOL


@pytest.mark.parametrize("name", ["prrpr", "ur5e"])
def test_mass_matrix_from_kinetic_energy(name):
    """M = sum m_i Jv_i^T Jv_i + Jw_i^T R_i I_i R_i^T Jw_i from the frames of the kinematics core."""
    from casadi_models import build_kinematics
    arm = load_arm(name)
    kin, dyn = build_kinematics(arm), build_dynamics(arm, coriolis=False)
    q = random_states(arm, np.random.default_rng(5), 1)[0][0]
    F = kin.frames(q)
    M = np.diag([m.reflected_inertia for m in arm.dynamics.motors])
    for i, (m, c, I) in enumerate(numeric_bodies(arm)):
        R, pc = F[i + 1][:3, :3], F[i + 1][:3, :3] @ c + F[i + 1][:3, 3]
        Jv, Jw = np.zeros((3, arm.n)), np.zeros((3, arm.n))
        for j in range(i + 1):
            T = F[j] if arm.convention == "standard" else F[j + 1]
            z, o = T[:3, 2], T[:3, 3]
            if arm.joints[j].type == "R":
                Jv[:, j], Jw[:, j] = np.cross(z, pc - o), z
            else:
                Jv[:, j] = z
        M += m * Jv.T @ Jv + Jw.T @ R @ I @ R.T @ Jw
    assert np.abs(dyn.mass_matrix(q) - M).max() < TOL


def test_equations_of_motion_hold():
    """tau = M qdd + C qd + g + motor terms; Mdot - 2C is skew-symmetric; M is symmetric PD."""
    arm = load_arm("tomato7")
    dyn = build_dynamics(arm)
    rng = np.random.default_rng(3)
    q, qd, qdd = random_states(arm, rng, 1)
    q, qd, qdd = q[0], qd[0], qdd[0]
    M, C, g = dyn.mass_matrix(q), dyn.coriolis(q, qd), dyn.gravity(q)
    J = np.array([m.reflected_inertia for m in arm.dynamics.motors])
    assert np.allclose(dyn.inverse_dynamics(q, qd, qdd), M @ qdd + C @ qd + g, atol=1e-10)
    assert np.allclose(dyn.rnea(q, qd, qdd) + J * qdd, M @ qdd + C @ qd + g, atol=1e-10)
    h = 1e-6
    Mdot = (dyn.mass_matrix(q + h * qd) - dyn.mass_matrix(q - h * qd)) / (2 * h)
    S = Mdot - 2 * C
    assert np.abs(S + S.T).max() < 1e-6
    assert np.allclose(M, M.T) and np.linalg.eigvalsh(M).min() > 0


def test_design_variables_flow_into_masses_and_torques():
    """A longer d3 gives a heavier tomato7 link 2 and a larger static shoulder torque."""
    arm = load_arm("tomato7")
    dyn = build_dynamics(arm, coriolis=False)
    short, long_ = arm.design_vector({"d3": 0.2}), arm.design_vector({"d3": 0.5})
    m_short, m_long = numeric_bodies(arm, short)[1][0], numeric_bodies(arm, long_)[1][0]
    tube = 2700 * np.pi * (0.04 ** 2 - 0.036 ** 2) * 0.3  # 0.3 m more aluminium tube
    assert m_long - m_short == pytest.approx(tube, rel=1e-12)
    q = np.zeros(7)
    q[1] = np.pi / 2  # upper arm horizontal
    assert abs(dyn.gravity(q, long_)[1]) > abs(dyn.gravity(q, short)[1])


def test_two_link_gravity_by_hand(write_yaml):
    """A planar 2R arm of point-like bodies: tau_g from the textbook formula."""
    data = {
        "name": "two_link", "convention": "standard", "units": {"length": "m", "angle": "rad"},
        "columns": ["type", "a", "alpha", "d", "theta", "lower", "upper"],
        "joints": [["R", 0.5, 0, 0, 0, -3, 3], ["R", 0.4, 0, 0, 0, -3, 3]],
        "dynamics": {"units": {"mass": "kg"}, "gravity": [0, -9.81, 0],
                     "links": [{"mass": 2.0, "com": [-0.25, 0, 0], "inertia": [1e-4, 1e-2, 1e-2, 0, 0, 0]},
                               {"mass": 1.5, "com": [-0.2, 0, 0], "inertia": [1e-4, 1e-2, 1e-2, 0, 0, 0]}]},
    }
    dyn = build_dynamics(load_arm(write_yaml(data)), coriolis=False)
    q1, q2 = 0.3, -0.7
    g, (m1, m2), (l1, c1, c2) = 9.81, (2.0, 1.5), (0.5, 0.25, 0.2)
    tau2 = m2 * g * c2 * np.cos(q1 + q2)
    tau1 = (m1 * c1 + m2 * l1) * g * np.cos(q1) + tau2
    assert dyn.gravity([q1, q2]) == pytest.approx([tau1, tau2], abs=1e-12)


@pytest.mark.parametrize("name", ["prrpr", "prubot7"])
def test_power_balance(name):
    """dE/dt = qd . tau along the motion tau drives (no friction): the energy of M, C, g is consistent."""
    arm = load_arm(name)
    dyn = build_dynamics(arm, coriolis=False)
    rng = np.random.default_rng(11)
    q, qd, tau = random_states(arm, rng, 1)
    q, qd, tau = q[0], qd[0], tau[0]
    M, h = dyn.mass_matrix(q), dyn.inverse_dynamics(q, qd, np.zeros(arm.n))
    qdd = np.linalg.solve(M, tau - h)
    e = 1e-6
    dE = (dyn.energy(q + e * qd, qd + e * qdd).sum() - dyn.energy(q - e * qd, qd - e * qdd).sum()) / (2 * e)
    assert dE == pytest.approx(qd @ tau, rel=1e-6, abs=1e-6)


def test_compiled_functions_match_the_symbolic_ones(tmp_path):
    arm = load_arm("tomato7")
    dyn = build_dynamics(arm, coriolis=False)
    fast = dyn.compiled(cache_dir=tmp_path)
    q, qd, qdd = random_states(arm, np.random.default_rng(2), 50)
    p = random_design(arm, np.random.default_rng(3))
    assert np.abs(fast.inverse_dynamics(q, qd, qdd, p) - dyn.inverse_dynamics(q, qd, qdd, p)).max() < 1e-10
    assert np.abs(fast.mass_matrix(q, p) - dyn.mass_matrix(q, p)).max() < 1e-12
