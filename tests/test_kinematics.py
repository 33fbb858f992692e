"""CasADi kinematics against an independent DH product, the paper's closed form and
finite differences."""
import numpy as np
import pytest

from casadi_models import available_arms, build_kinematics, load_arm
from pipeline.arms.dh_reference import apple6_closed_form_position, dh_product
from pipeline.toolkit.sampling import rng_from, sample_joints


@pytest.mark.parametrize("name", available_arms())
def test_fk_matches_numpy_dh_product(name):
    arm = load_arm(name)
    kin = build_kinematics(arm)
    rng = rng_from(11, name)
    Q = sample_joints(arm, 50, rng)
    lo, hi = arm.design_bounds
    for p in [arm.p0] + ([lo + (hi - lo) * rng.random(lo.size)] if lo.size else []):
        T = kin.fk(Q, p)
        assert T.shape == (50, 4, 4)
        for q, Tq in zip(Q, T):
            np.testing.assert_allclose(Tq, dh_product(arm, q, p), atol=1e-12)


@pytest.mark.parametrize("name", available_arms())
def test_compiled_tool_positions_equal_the_mapped_function(name):
    """Kinematics.tool_positions (generated C) gives positions' values bit for bit."""
    arm = load_arm(name)
    kin = build_kinematics(arm)
    rng = rng_from(12, name)
    lo, hi = arm.design_bounds
    for p in [None] + ([lo + (hi - lo) * rng.random(lo.size)] if lo.size else []):
        Q = sample_joints(arm, 37, rng)
        assert np.array_equal(kin.tool_positions(Q, p), kin.positions(Q, p))
    assert kin.tool_positions(np.zeros((0, arm.n))).shape == (0, 3)


def test_apple6_matches_paper_closed_form():
    arm = load_arm("apple6")
    kin = build_kinematics(arm)
    Q = sample_joints(arm, 200, rng_from(3))
    P_mm = kin.positions(Q) * 1000.0
    ref = np.stack([apple6_closed_form_position(q) for q in Q])
    assert np.abs(P_mm - ref).max() < 1e-9


def test_tomato7_zero_posture_is_stacked_offsets():
    arm = load_arm("tomato7")
    kin = build_kinematics(arm)
    p = arm.design_vector({"d1": 0.2, "d3": 0.3, "d5": 0.4, "d7": 0.29})
    np.testing.assert_allclose(kin.fk(np.zeros(7), p)[:3, 3], [0, 0, 0.2 + 0.3 + 0.4 + 0.29], atol=1e-15)


def _rotation_log(R):
    """Axis-angle vector of a small rotation."""
    return 0.5 * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])


@pytest.mark.parametrize("name", available_arms())
def test_jacobian_matches_finite_differences(name):
    arm = load_arm(name)
    kin = build_kinematics(arm)
    q = sample_joints(arm, 3, rng_from(5, name))
    h = 1e-6
    for qk in q:
        J = kin.jacobian(qk)
        T0 = kin.fk(qk)
        for i in range(arm.n):
            dq = np.zeros(arm.n); dq[i] = h
            T1 = kin.fk(qk + dq)
            v = (T1[:3, 3] - T0[:3, 3]) / h
            w = _rotation_log(T1[:3, :3] @ T0[:3, :3].T) / h
            np.testing.assert_allclose(J[:3, i], v, atol=1e-5)
            np.testing.assert_allclose(J[3:, i], w, atol=1e-5)


def test_batch_equals_single_and_rejects_bad_shape():
    kin = build_kinematics("apple6")
    Q = sample_joints(kin.arm, 7, rng_from(1))
    T = kin.fk(Q)
    for q, Tq in zip(Q, T):
        np.testing.assert_array_equal(kin.fk(q), Tq)
    assert kin.frames(Q).shape == (7, 8, 4, 4)
    with pytest.raises(ValueError, match="expected 6"):
        kin.fk(np.zeros(5))
