"""pipeline.toolkit.motion: quintic motions through waypoints, limit-keeping timing, manifests."""
import numpy as np
import pytest

from casadi_models import kinematics, load_arm
from pipeline.fmu.servo.check import read_manifest
from pipeline.toolkit.motion import (LIMIT_MARGIN, Limits, Motion, Waypoint, approach_and_back, backed_off,
                                     build_manifest, inside_limits, limits_from_arm, motion_table, segment_durations,
                                     tool_speed, write_manifest)
from pipeline.toolkit.trajectory import joint_arrays

DT = 0.01


def _motion(Q, durations, events=()):
    wps = tuple(Waypoint(f"W{k}", q, event=k in events) for k, q in enumerate(Q))
    return Motion("m", "test motion", wps, durations)


def test_quintic_motion_passes_every_waypoint_at_rest():
    Q = np.array([[0.0, 0.1, -0.2], [0.5, -0.3, 0.4], [0.6, -0.3, 1.0], [0.0, 0.0, 0.0]])
    m = _motion(Q, [1.0, 0.5, 2.0])
    t, q, qd, qdd = joint_arrays(motion_table(m, DT))
    t_way = np.concatenate([[0.0], np.cumsum(m.durations)])
    for k, tk in enumerate(t_way):
        i = int(np.argmin(np.abs(t - tk)))
        assert t[i] == pytest.approx(tk, abs=1e-12)
        np.testing.assert_allclose(q[i], Q[k], atol=1e-12)
        np.testing.assert_allclose(qd[i], 0.0, atol=1e-12)
        np.testing.assert_allclose(qdd[i], 0.0, atol=1e-12)
    assert np.all(np.diff(t) > 0) and m.duration == pytest.approx(3.5)


def test_timing_keeps_joint_and_tool_speed_limits():
    kin = kinematics("tomato7")
    Q = np.array([[0.0] * 7, [1.2, -0.6, 0.4, 1.0, -0.5, 0.8, 2.0], [1.1, -0.5, 0.4, 1.1, -0.5, 0.8, 2.0]])
    lim = Limits(np.full(7, 1.5), np.full(7, 6.0), v_tool_max=0.5, margin=0.9)
    p = kin.arm.p0
    T = segment_durations(Q, 0.2, DT, lim, kin, p)
    assert (T >= 0.2).all()
    np.testing.assert_allclose(T / DT, np.round(T / DT), atol=1e-9)
    _, q, qd, qdd = joint_arrays(motion_table(_motion(Q, T), DT))
    assert (np.abs(qd).max(axis=0) <= 0.9 * 1.5 + 1e-9).all()
    assert (np.abs(qdd).max(axis=0) <= 0.9 * 6.0 + 1e-9).all()
    assert tool_speed(kin, p)(q, qd).max() <= 0.9 * 0.5 * (1 + 1e-2)  # probe resolution of the peak
    # Without limits every segment keeps the minimum duration.
    np.testing.assert_allclose(segment_durations(Q, 0.2, DT), 0.2)


def test_limits_from_arm_tells_prismatic_from_revolute():
    lim = limits_from_arm(load_arm("prrpr"), revolute=(2.0, 8.0), prismatic=(0.5, 2.0))
    np.testing.assert_allclose(lim.qd_max, [0.5, 2.0, 2.0, 0.5, 2.0])
    np.testing.assert_allclose(lim.qdd_max, [2.0, 8.0, 8.0, 2.0, 8.0])


def test_manifest_segments_events_and_fmu_check_reads_it(tmp_path):
    Q = np.array([[0.0] * 6, [0.2] * 6, [0.3] * 6, [0.2] * 6])
    m = _motion(Q, [1.0, 0.5, 0.5], events=(2,))
    manifest, tables = build_manifest("demo", "apple6", {}, [m], DT, {"scene": {"note": "x"}})
    e = manifest["trajectories"][0]
    assert [s["kind"] for s in e["segments"]] == ["transfer", "approach", "retreat"]
    assert e["events"] == [{"t": pytest.approx(1.5), "label": "W2"}]
    write_manifest(tmp_path / "manifest.json", manifest, tables)
    back = read_manifest(tmp_path / "manifest.json")
    assert back["scene"] == {"note": "x"} and (tmp_path / "m.csv").exists()


def test_bad_motions_are_refused():
    with pytest.raises(ValueError, match="at least two waypoints"):
        Motion("x", "", (Waypoint("A", np.zeros(2)),), 1.0)
    with pytest.raises(ValueError, match="durations"):
        _motion(np.zeros((3, 2)), [1.0, 0.0])
    m = _motion(np.zeros((2, 2)), 1.0)
    with pytest.raises(ValueError, match="unique"):
        build_manifest("s", "apple6", {}, [m, m], DT)


def test_visit_waypoints_and_backed_off_pose():
    w = approach_and_back("P3", np.zeros(2), np.ones(2), info={"row": 3})
    assert [x.label for x in w] == ["Pr3", "P3", "Pr3"] and [x.event for x in w] == [False, True, False]
    T = np.eye(4)
    T[:3, :3] = [[0, 0, 1], [0, 1, 0], [-1, 0, 0]]  # tool z along world x
    np.testing.assert_allclose(backed_off(T, 0.1)[:3, 3], [-0.1, 0, 0])
    np.testing.assert_allclose(backed_off(T, 0.1)[:3, :3], T[:3, :3])


def test_inside_limits_moves_waypoints_on_a_limit_just_inside():
    lo, hi = np.array([-1.0, 0.0]), np.array([1.0, 2.0])
    w = inside_limits([Waypoint("A", np.array([1.0, 0.0])), Waypoint("B", np.array([0.5, 1.0]), event=True)], lo, hi)
    assert (w[0].q < hi).all() and (w[0].q > lo).all() and np.abs(w[0].q - [1.0, 0.0]).max() <= LIMIT_MARGIN
    np.testing.assert_array_equal(w[1].q, [0.5, 1.0]) and w[1].event
    with pytest.raises(ValueError, match="waypoint C: joint 2"):
        inside_limits([Waypoint("C", np.array([0.0, 2.1]))], lo, hi)
