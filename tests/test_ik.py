"""The batched IK engine: round trips, limits, failures, bad input, determinism, target kinds."""
import math

import numpy as np
import pytest

from casadi_models import codegen
from casadi_models.arm_files import available_arms
from casadi_models.ik import (AxisFreeTarget, ConeTarget, IKOptions, PositionTarget, engine, pose_errors,
                              solve_ik)
from casadi_models.kinematics import build_kinematics, kinematics
from pipeline.ik.baselines import reachable_targets

TOL = IKOptions()


def _rz(a: np.ndarray) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    R = np.zeros((len(a), 3, 3))
    R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1], R[:, 2, 2] = c, -s, s, c, 1.0
    return R


@pytest.mark.parametrize("arm", available_arms())
def test_round_trip_and_limits_every_arm(arm):
    kin = kinematics(arm)
    T, _ = reachable_targets(kin, 300, seed=3)
    res = solve_ik(kin, T, seed=1)
    pos, rot = pose_errors(kin, res.q, T)
    assert res.success.mean() >= 0.99
    # success is never claimed falsely: the independent FK agrees
    assert (pos[res.success] <= TOL.tol_pos_m).all() and (rot[res.success] <= TOL.tol_rot_rad).all()
    np.testing.assert_allclose(res.pos_err_mm, pos * 1e3, atol=1e-9)
    np.testing.assert_allclose(res.rot_err_rad, rot, atol=1e-7)
    lo, hi = kin.arm.joint_limits()
    assert (res.q >= lo).all() and (res.q <= hi).all()


def test_full_pose_success_rate_tomato7_and_apple6():
    for arm in ("tomato7", "apple6"):
        kin = kinematics(arm)
        T, _ = reachable_targets(kin, 1000, seed=11)
        assert solve_ik(kin, T, seed=0).success.mean() >= 0.995


def test_prismatic_limits_hold_on_targets_beyond_the_stroke():
    kin = kinematics("prrpr")
    lo, hi = kin.arm.joint_limits()
    T, Q = reachable_targets(kin, 100, seed=5)
    T[:, 0, 3] += 0.5  # push the slide (and so the target) beyond the rail
    res = solve_ik(kin, T, seed=0, options=IKOptions(restarts=5))
    assert (res.q >= lo).all() and (res.q <= hi).all()
    pos, rot = pose_errors(kin, res.q, T)
    assert not ((pos <= TOL.tol_pos_m) & (rot <= TOL.tol_rot_rad) & ~res.success).any()
    assert not (res.success & (pos > TOL.tol_pos_m)).any()


def test_unreachable_targets_fail_without_exception():
    kin = kinematics("tomato7")
    T, _ = reachable_targets(kin, 20, seed=2)
    T[:, :3, 3] = [5.0, 0.0, 0.0]  # 5 m away: the arm is about 1.5 m long
    res = solve_ik(kin, T, seed=0, options=IKOptions(restarts=3))
    assert not res.success.any()
    assert (res.pos_err_mm > 3000).all()
    assert np.isfinite(res.q).all()


@pytest.mark.parametrize("bad, match", [
    (np.full((3, 4, 4), np.nan), "non-finite"),
    (np.tile(np.eye(4), (2, 1, 1)) * np.array([1, 1, 1, 1])[:, None] + np.inf, "non-finite"),
    (np.eye(4), "shape"),
    (np.zeros((2, 3, 4)), "shape"),
    (np.zeros((0, 4, 4)), "shape"),
    (np.tile(np.diag([1.0, 1.0, -1.0, 1.0]), (2, 1, 1)), "rigid"),
    (np.tile(np.diag([2.0, 1.0, 1.0, 1.0]), (2, 1, 1)), "rigid"),
])
def test_bad_targets_raise_value_error(bad, match):
    with pytest.raises(ValueError, match=match):
        solve_ik(kinematics("tomato7"), bad)


def test_bad_seed_postures_and_partial_targets_raise_value_error():
    kin = kinematics("tomato7")
    T, _ = reachable_targets(kin, 4, seed=2)
    with pytest.raises(ValueError, match="shape"):
        solve_ik(kin, T, q0=np.zeros((3, 7)))
    with pytest.raises(ValueError, match="outside the joint limits"):
        solve_ik(kin, T, q0=np.full(7, 3.5))
    with pytest.raises(ValueError, match="non-finite"):
        solve_ik(kin, PositionTarget(np.array([[np.nan, 0, 0]])))
    with pytest.raises(ValueError, match="unit length"):
        solve_ik(kin, ConeTarget(T[:, :3, 3], (0, 0, 2.0), 0.0, 0.5))
    with pytest.raises(ValueError, match="bounds"):
        solve_ik(kin, AxisFreeTarget(T, (0, 0, 1), 1.0, -1.0))
    with pytest.raises(ValueError, match="IKOptions.max_iter"):
        IKOptions(max_iter=0)


def test_same_seed_identical_and_thread_count_irrelevant():
    kin = kinematics("apple6")  # apple6 needs restarts, so the restart stream is exercised
    T, _ = reachable_targets(kin, 300, seed=4)
    a = solve_ik(kin, T, seed=9)
    b = solve_ik(kin, T, seed=9)
    c = solve_ik(kin, T, seed=9, options=IKOptions(threads=1))
    assert (a.starts > 1).any()
    for r in (b, c):
        np.testing.assert_array_equal(a.q, r.q)
        np.testing.assert_array_equal(a.iterations, r.iterations)
    d = solve_ik(kin, T, seed=10)
    restarted = a.starts > 1
    assert not np.array_equal(a.q[restarted], d.q[restarted])


def test_seed_posture_selects_the_solution_of_a_redundant_arm():
    kin = kinematics("tomato7")
    T, Q = reachable_targets(kin, 200, seed=8)
    near = np.clip(Q + 0.05, *kin.arm.joint_limits())
    res = solve_ik(kin, T, q0=near, seed=0)
    assert res.success.all()
    # starting next to a known solution, LM returns (nearly) that solution, not another branch
    assert np.median(np.abs(res.q - Q).max(axis=1)) < 0.2


def test_design_vector_is_an_input_of_one_compiled_engine():
    kin = kinematics("tomato7")
    p = kin.arm.design_vector({"d1": 0.2, "d3": 0.45, "d5": 0.5, "d7": 0.28})
    T, _ = reachable_targets(kin, 200, seed=6, p=p)
    path = engine(kin).path
    res = solve_ik(kin, T, p=p, seed=0)
    assert engine(kin).path == path
    pos, rot = pose_errors(kin, res.q, T, p)
    assert res.success.mean() >= 0.99 and (pos[res.success] <= 1e-5).all()
    pos0, _ = pose_errors(kin, res.q, T)  # the same joints on the nominal design miss: p was used
    assert (pos0 > 1e-3).all()


def test_position_targets():
    kin = kinematics("prubot7")
    T, _ = reachable_targets(kin, 200, seed=1)
    res = solve_ik(kin, PositionTarget(T[:, :3, 3]), seed=0)
    pos = np.linalg.norm(kin.fk(res.q)[:, :3, 3] - T[:, :3, 3], axis=1)
    assert res.success.all() and (pos <= 1e-5).all() and res.free.shape == (200, 0)


def test_axis_free_target_returns_the_free_angle_within_bounds():
    kin = kinematics("tomato7")
    T, _ = reachable_targets(kin, 200, seed=12)
    phi_true = np.random.default_rng(0).uniform(-0.5, 0.5, 200)
    Tt = T.copy()
    Tt[:, :3, :3] = T[:, :3, :3] @ _rz(-phi_true)  # so that T = Tt Rz(phi_true)
    res = solve_ik(kin, AxisFreeTarget(Tt, (0, 0, 1), -1.0, 1.0), seed=0)
    assert res.free_names == ("phi",) and res.success.mean() >= 0.99
    phi = res.free[:, 0]
    assert (phi >= -1.0).all() and (phi <= 1.0).all()
    F = kin.fk(res.q)
    ok = res.success
    np.testing.assert_allclose(F[ok, :3, :3], Tt[ok, :3, :3] @ _rz(phi[ok]), atol=1e-5)
    np.testing.assert_allclose(F[ok, :3, 3], Tt[ok, :3, 3], atol=1e-5)


def test_cone_target_band_of_tomato_harvest():
    kin = kinematics("tomato7")
    T, _ = reachable_targets(kin, 200, seed=13)
    lo, hi = math.radians(60), math.radians(120)
    d = np.random.default_rng(1).normal(size=(200, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    res = solve_ik(kin, ConeTarget(T[:, :3, 3], d, lo, hi), seed=0)
    F = kin.fk(res.q)
    angle = np.arccos(np.clip(np.einsum("ni,ni->n", F[:, :3, 2], d), -1, 1))
    ok = res.success
    assert ok.mean() >= 0.8  # a random band is not always reachable at a given position
    assert (angle[ok] >= lo - 1e-5).all() and (angle[ok] <= hi + 1e-5).all()
    np.testing.assert_allclose(res.free[ok, 0], angle[ok], atol=1e-5)
    # a zero-width cone about the reached tool axis is a pure pointing target: always solvable
    res0 = solve_ik(kin, ConeTarget(T[:, :3, 3], T[:, :3, 2], 0.0, 0.0), seed=0)
    assert res0.success.mean() >= 0.99


def test_compiled_library_is_cached_and_not_rebuilt(tmp_path, monkeypatch):
    kin = build_kinematics("prubot_arm4")
    first = engine(kin, "position", cache_dir=tmp_path).path
    assert first.startswith(str(tmp_path))

    def no_compiler(*args, **kwargs):
        raise AssertionError("gcc called on a cache hit")

    monkeypatch.setattr(codegen.subprocess, "run", no_compiler)
    kin2 = build_kinematics("prubot_arm4")  # a new object: only the disk cache can help
    assert engine(kin2, "position", cache_dir=tmp_path).path == first
