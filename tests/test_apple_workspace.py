"""Monte Carlo and dexterous workspace of apple6."""
import numpy as np
import pytest

from casadi_models import kinematics, load_arm
from pipeline.apple_pick.analytic_ik import admissible, analytic_ik
from pipeline.apple_pick.settings import dexterous_settings, section_with_defaults
from pipeline.apple_pick.workspace import (Hypothesis, cone_directions, extents, reachable_directions,
                                      sample_workspace)
from pipeline.toolkit.sampling import rng_from, sample_joints

ARM = load_arm("apple6")
KIN = kinematics("apple6")


def test_cone_directions_are_unit_and_at_the_angle():
    axis = np.array([0.0, -1.0, 0.0])
    D = cone_directions(axis, np.radians(20), 8)
    assert D.shape == (9, 3) and np.allclose(np.linalg.norm(D, axis=1), 1)
    assert np.allclose(np.degrees(np.arccos(D[1:] @ axis)), 20)


def test_monte_carlo_is_seeded_and_bounded_by_the_reach():
    lo, hi = ARM.joint_limits()
    P1 = sample_workspace(KIN, lo, hi, 5000, rng_from(3, "ws"), chunk=1000)
    P2 = sample_workspace(KIN, lo, hi, 5000, rng_from(3, "ws"))
    assert np.array_equal(P1, P2)
    reach = 0.425 + 0.390 + np.hypot(0.110 + 0.080, 0.090) + 0.09  # links + wrist offsets + d1
    assert np.linalg.norm(P1, axis=1).max() < reach
    # Half-turn theta1 removes the -x half: the X span shrinks, Y does not.
    half = Hypothesis("half", {0: (-90.0, 90.0)})
    Ph = sample_workspace(KIN, *half.limits(ARM), 5000, rng_from(3, "ws"))
    assert extents(Ph)["x"]["span"] < extents(P1)["x"]["span"] - 0.2
    assert extents(Ph)["y"]["span"] == pytest.approx(extents(P1)["y"]["span"], abs=0.1)


def test_reachable_directions_agree_with_fk():
    Q = sample_joints(ARM, 200, rng_from(4, "dex"))
    T = KIN.fk(Q)
    for k in range(0, 200, 20):
        ok = reachable_directions(ARM, T[k:k + 1, :3, 3], T[k:k + 1, :3, 2])
        assert ok[0, 0]
    # A direction that no posture within the ranges gives is refused: check against brute IK.
    P = T[:50, :3, 3]
    up = np.array([[0.0, 0.0, 1.0]])
    got = reachable_directions(ARM, P, up)[:, 0]
    R = np.repeat(np.array([[[1.0, 0, 0], [0, -1.0, 0], [0, 0, 1.0]]]), 50, axis=0)
    Tt = np.zeros((50, 4, 4)); Tt[:, :3, :3] = R; Tt[:, :3, 3] = P; Tt[:, 3, 3] = 1
    S, _ = analytic_ik(ARM, Tt)
    assert np.array_equal(got, admissible(ARM, S, free_joints=(5,))[1].any(axis=1))


def test_dexterous_settings_refuse_more_directions_than_the_set():
    s = section_with_defaults({"dexterous": {"n_ring": 4, "min_directions": 6}})
    with pytest.raises(ValueError, match="apple_pick.dexterous.min_directions"):
        dexterous_settings(s["dexterous"])
