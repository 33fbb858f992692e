"""Limit-keeping segment durations for quintic via-point trajectories."""
import numpy as np
import pytest

from pipeline.toolkit.trajectory import joint_arrays, limit_durations, via_point_trajectory


def test_durations_keep_the_limits_and_never_go_below_the_minimum():
    Q = np.array([[0.0, 0.0], [3.0, 0.1], [3.0, 0.2], [-1.0, 2.0]])
    qd_max, qdd_max, dt = np.array([2.0, 1.0]), np.array([8.0, 8.0]), 0.01
    T = limit_durations(Q, 2.0, dt, qd_max, qdd_max, margin=0.9)
    assert T[1] == pytest.approx(2.0)  # a slow segment keeps the minimum
    assert (T >= 2.0).all()
    np.testing.assert_allclose(T / dt, np.round(T / dt), atol=1e-9)  # whole steps
    _, _, qd, qdd = joint_arrays(via_point_trajectory(Q, T, dt))
    assert (np.abs(qd).max(axis=0) <= 0.9 * qd_max + 1e-12).all()
    assert (np.abs(qdd).max(axis=0) <= 0.9 * qdd_max + 1e-12).all()
    # Segment 0 is speed-bound: 1.875 * 3 rad / T = 0.9 * 2 rad/s, up to the dt rounding.
    assert T[0] == pytest.approx(1.875 * 3.0 / 1.8, abs=dt)


def test_a_speed_function_stretches_its_segment():
    Q = np.array([[0.0], [1.0]])
    base = limit_durations(Q, 1.0, 0.01, [10.0], [100.0])
    # "tool speed" = 2 m per rad: peak 2 * 1.875 / T must stay below 1.5 m/s
    T = limit_durations(Q, 1.0, 0.01, [10.0], [100.0], speed_fn=lambda q, qd: 2 * np.abs(qd[:, 0]), v_max=1.5)
    assert base[0] == pytest.approx(1.0) and T[0] == pytest.approx(2.5, abs=0.011)


def test_margin_outside_range_is_refused():
    with pytest.raises(ValueError, match="margin"):
        limit_durations(np.zeros((2, 1)), 1.0, 0.01, [1.0], [1.0], margin=0.0)
