"""Closed-form IK of apple6 (Guo et al. 2023, Eq. 4-9): round trips on every branch."""
import numpy as np
import pytest

from casadi_models import kinematics, load_arm
from pipeline.apple_pick.analytic_ik import admissible, analytic_ik, geometry_of, nearest_branch
from pipeline.toolkit.sampling import rng_from, sample_joints

ARM = load_arm("apple6")
KIN = kinematics("apple6")


def _wrapped_dist(A, B):
    return np.max(np.abs(np.mod(A - B + np.pi, 2 * np.pi) - np.pi), axis=-1)


def test_every_branch_reproduces_random_poses():
    # Joints over the full circle, not only the ranges: all eight branches get exercised.
    Q = rng_from(1, "test_ik").uniform(-np.pi, np.pi, (400, 6))
    T = KIN.fk(Q)
    S, exists = analytic_ik(ARM, T)
    assert exists.sum(axis=1).min() >= 2 and (exists.sum(axis=1) == 8).mean() > 0.5
    F = KIN.fk(np.nan_to_num(S.reshape(-1, 6))).reshape(400, 8, 4, 4)
    err = np.abs(F - T[:, None]).max(axis=(2, 3))
    assert err[exists].max() < 1e-10
    # The posture that made the pose is one of the branches.
    assert np.all(np.nanmin(np.where(exists, _wrapped_dist(S, Q[:, None]), np.inf), axis=1) < 1e-8)


def test_branches_are_distinct_solutions():
    T = KIN.fk(np.radians([20, 30, -50, 10, 40, 20]))
    S, exists = analytic_ik(ARM, T)
    assert exists.sum() >= 4
    S = S[exists]
    d = _wrapped_dist(S[:, None], S[None, :]) + np.eye(len(S)) * 10
    assert d.min() > 1e-3


def test_admissible_shifts_theta1_and_flags_ranges():
    q = np.array([3.5, 0.1, 0.2, 0.1, 0.2, 0.1])  # theta1 beyond pi: wrapped IK gives 3.5 - 2 pi
    Qa, ok = admissible(ARM, (q - [2 * np.pi, 0, 0, 0, 0, 0])[None], q_ref=q)
    assert ok[0] and np.allclose(Qa[0], q)
    bad = q.copy(); bad[3] = np.radians(40)  # theta4 in +-30 deg
    assert not admissible(ARM, bad[None])[1][0]
    assert admissible(ARM, bad[None], free_joints=(3,))[1][0]


def test_nearest_branch_returns_the_posture_it_started_from():
    Q = sample_joints(ARM, 50, rng_from(2, "test_ik_nearest"))
    for q in Q:
        got, _ = nearest_branch(ARM, KIN.fk(q), q + 1e-3)
        assert np.allclose(got, q, atol=1e-8)


def test_unreachable_pose_has_no_branch_and_nan_pose_is_refused():
    T = np.eye(4); T[:3, 3] = [3.0, 0.0, 0.0]
    _, exists = analytic_ik(ARM, T)
    assert not exists.any()
    with pytest.raises(ValueError, match="no IK branch"):
        nearest_branch(ARM, T, np.zeros(6))
    T[0, 3] = np.nan
    with pytest.raises(ValueError, match="finite"):
        analytic_ik(ARM, T)


def test_other_structures_are_refused_by_name():
    with pytest.raises(ValueError, match="standard-DH 6R"):
        geometry_of(load_arm("tomato7"))
