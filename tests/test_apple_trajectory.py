"""Quintic segments, picking plans and trajectory checks of study apple_pick."""
import numpy as np
import pandas as pd
import pytest

from casadi_models import kinematics, load_arm
from pipeline.apple_pick import checks as ck
from pipeline.apple_pick.orchard import apples_from_config, orchard_from_config, sample_canopy
from pipeline.apple_pick.motions import UnreachableViaPoint, plan_picks
from pipeline.apple_pick.settings import section_with_defaults, trajectory_settings
from pipeline.apple_pick.study import trajectory_study
from pipeline.core.config import ConfigError
from pipeline.workflow.precheck import check_config
from pipeline.toolkit.sampling import rng_from
from pipeline.toolkit.trajectory import joint_arrays, quintic, trajectory_frame, via_point_trajectory

ARM = load_arm("apple6")
KIN = kinematics("apple6")
SMALL = {"orchard": {"n_apples": 10}}


def test_quintic_boundaries_and_peaks():
    q0, q1, T = np.array([0.2, -1.0]), np.array([1.4, 0.5]), 2.0
    t = np.linspace(0, T, 20001)
    q, qd, qdd = quintic(q0, q1, T, t)
    assert np.allclose(q[0], q0) and np.allclose(q[-1], q1)
    assert np.allclose(qd[[0, -1]], 0) and np.allclose(qdd[[0, -1]], 0)
    dq = q1 - q0
    k = np.argmax(np.abs(qd[:, 0]))
    assert t[k] == pytest.approx(T / 2) and np.allclose(qd[k], 1.875 * dq / T)
    assert np.allclose(np.abs(qdd).max(axis=0), 10 / np.sqrt(3) * np.abs(dq) / T**2, rtol=1e-6)


def _random_table(seed, dt=0.01):
    Q = rng_from(seed, "test_traj").uniform(-0.5, 0.5, (5, 6))
    return via_point_trajectory(Q, 2.0, dt)


def test_chained_quintics_are_continuous():
    df = _random_table(3)
    assert ck.check_continuity(df, "t") == []


def test_jump_at_a_segment_joint_is_reported_with_segment_and_time():
    df = _random_table(4)
    t, q, qd, qdd = joint_arrays(df)
    seg = df["segment"].to_numpy()
    j = np.flatnonzero(seg == 2)[0]
    q = q.copy(); q[j:, 1] += 0.05  # the later segments start 0.05 rad off
    bad = trajectory_frame(t, seg, q, qd, qdd)
    found = ck.check_continuity(bad, "t")
    assert [(v.check, v.segment, v.joint) for v in found] == [("continuity_position", 2, 2)]
    assert found[0].t_first == pytest.approx(t[j])


def test_out_of_range_via_point_is_reported():
    lo, hi = ARM.joint_limits()
    Q = np.zeros((3, 6)); Q[1, 3] = np.radians(40)  # theta4 limit is 30 deg
    df = via_point_trajectory(Q, 2.0, 0.01)
    found = ck.check_joint_ranges(df, "t", lo, hi)
    assert {(v.segment, v.joint) for v in found} == {(0, 4), (1, 0 + 4)}
    v0 = next(v for v in found if v.segment == 0)
    assert v0.t_worst == pytest.approx(2.0, abs=0.011) and v0.value == pytest.approx(np.radians(10), rel=1e-3)


def test_unreachable_apple_names_the_via_point():
    s = section_with_defaults(SMALL)
    orchard = orchard_from_config(s["orchard"], s["base_height_m"])
    canopy = sample_canopy(orchard, rng_from(0, "c"))
    far = apples_from_config([[3.0, 0.1, 1.5]], canopy, "test")
    with pytest.raises(UnreachableViaPoint, match="Pr0"):
        plan_picks(ARM, KIN, far, orchard, canopy)
    plan = plan_picks(ARM, KIN, far, orchard, canopy, skip_unreachable=True)
    assert len(plan.via) == 1 and plan.skipped[0]["apple"] == 0


def test_peak_and_keep_out_violations_are_reported():
    df = _random_table(5)
    found = ck.check_peaks(df, "t", np.full(6, 1e-3), np.full(6, 1e3))
    assert found and all(v.check == "joint_speed" and v.value > v.limit for v in found)
    P = KIN.positions(joint_arrays(df)[1])
    box_lo, box_hi = P[150] - 0.01, P[150] + 0.01
    segs = [{"id": k, "kind": "transfer"} for k in range(4)]
    hit = ck.check_keep_out(df, "t", P, segs, box_lo, box_hi)
    assert len(hit) == 1 and hit[0].segment == 0 and hit[0].t_first <= df["t"][150] <= hit[0].t_worst + 0.05


@pytest.mark.parametrize("patch, field", [
    ({"segment_duration_s": 0.0, "dt_s": 0.01}, "segment_duration_s"),
    ({"segment_duration_s": float("nan"), "dt_s": 0.01}, "segment_duration_s"),
    ({"segment_duration_s": 2.0, "dt_s": float("inf")}, "dt_s"),
])
def test_bad_trajectory_config_names_the_field(patch, field):
    with pytest.raises(ValueError, match=f"apple_pick.trajectory.{field}"):
        trajectory_settings(patch)


def test_negative_duration_is_refused_by_the_schema():
    cfg = {"run_name": "t", "seed": 1, "arms": ["apple6"], "apple_pick": {"trajectory": {"segment_duration_s": -1}}}
    with pytest.raises(ConfigError, match="apple_pick.trajectory.segment_duration_s.*> 0"):
        check_config(cfg, ["my.yaml"])


def test_nan_apple_pose_names_the_entry():
    s = section_with_defaults({"two_apple": {"apples": [[0.5, 0.1, 1.2], [0.4, float("nan"), 1.9]]}})
    with pytest.raises(ValueError, match=r"apple_pick.two_apple.apples\[1\]"):
        trajectory_study(s, 0)


def test_same_seed_same_trajectories_and_events_at_pick_poses():
    s = section_with_defaults(SMALL)
    m1, t1, scene = trajectory_study(s, 11)
    m2, t2, _ = trajectory_study(s, 11)
    for name in t1:
        pd.testing.assert_frame_equal(t1[name], t2[name])
    assert m1["scene"] == m2["scene"]
    m3, _, _ = trajectory_study(s, 12)
    assert m3["scene"]["orchard_apples"] != m1["scene"]["orchard_apples"]
    base = scene.orchard.base_offset
    for entry in m1["trajectories"]:
        df = t1[entry["name"]]
        vias = {v["label"]: v for v in entry["via_points"]}
        assert entry["events"], entry["name"]
        for e in entry["events"]:
            row = df.iloc[int(np.argmin(np.abs(df["t"] - e["t"])))]
            q = row[[f"q{i}" for i in range(1, 7)]].to_numpy(float)
            assert np.allclose(KIN.positions(q)[0] + base, vias[e["label"]]["position_world_m"], atol=1e-9)


def test_two_apple_sequence_has_the_papers_shape():
    s = section_with_defaults(SMALL)
    m, tables, _ = trajectory_study(s, 0)
    two = next(e for e in m["trajectories"] if e["name"] == "two_apple")
    assert [x["to"] for x in two["segments"]] == ["Pr0", "P0", "Pr0", "H1", "Pr1", "P1"]
    assert tables["two_apple"]["t"].iloc[-1] == pytest.approx(12.0)
    assert ck.check_continuity(tables["two_apple"], "two_apple") == []
    lo, hi = ARM.joint_limits()
    assert ck.check_joint_ranges(tables["two_apple"], "two_apple", lo, hi) == []
