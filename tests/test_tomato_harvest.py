"""Study tomato_harvest: task-space geometry and determinism, Eq. 1-3, Eq. 11-12, posture-free IK,
NSGA-II determinism, choice rule and config errors."""
import math

import numpy as np
import pandas as pd
import pytest

from casadi_models import kinematics
from pipeline.core.config import ROOT, ConfigError
from pipeline.workflow.precheck import load_config
from pipeline.toolkit.sampling import rng_from
from pipeline.tomato_harvest import settings as S
from pipeline.tomato_harvest.optimisation import choose, run_nsga2
from pipeline.tomato_harvest.reachability import (DesignEval, arm_length_mm, discrete_angles, evaluate_design,
                                                  evaluate_discrete)
from pipeline.tomato_harvest.task_space import (acceptable_poses, classify, poses, rot_y, sample_task_space,
                                                stem_vector)

SMALL = {"task_space": {"n_models": 8}}


def _settings(patch=None):
    return S.settings(S.section_with_defaults(patch or SMALL))


def _table(seed=7):
    return sample_task_space(_settings().task, rng_from(seed, "tomato_harvest", "task_space"))


def test_sampling_is_seeded():
    a, b, c = _table(7), _table(7), _table(8)
    pd.testing.assert_frame_equal(a, b)
    assert not np.allclose(a[["O_x", "O_y", "O_z"]], c[["O_x", "O_y", "O_z"]])


def test_sampling_geometry():
    ts, t = _settings().task, _table()
    T = poses(t)
    R = T[:, :3, :3]
    assert np.allclose(np.linalg.det(R), 1.0) and np.allclose(R.transpose(0, 2, 1) @ R, np.eye(3), atol=1e-12)
    s, u = t[["s_x", "s_y", "s_z"]].to_numpy(), t[["u_x", "u_y", "u_z"]].to_numpy()
    stem = np.degrees(np.arccos(s[:, 0]))
    assert stem.min() >= 30 - 1e-9 and stem.max() <= 60 + 1e-9
    A, O = t[["A_x", "A_y", "A_z"]].to_numpy(), T[:, :3, 3]
    assert np.allclose(np.linalg.norm(O - A, axis=1), 0.010)
    assert np.all(O >= ts.lo - 1e-12) and np.all(O <= ts.hi + 1e-12)
    assert np.allclose(ts.lo, [-0.2, 0.5, 0.497]) and np.allclose(ts.hi, [0.2, 0.7, 0.977])
    # Eq. 1: X_e along the peduncle, Z_e normal to stem and peduncle (ideal alpha = 90 deg)
    assert np.allclose(R[:, :, 0], u) and np.allclose(np.einsum("ni,ni->n", R[:, :, 2], s), 0, atol=1e-12)
    assert len(t) == 16 * 8
    for _, g in t.groupby("model"):
        assert np.bincount(g.region, minlength=5)[1:].tolist() == [2, 2, 1, 11]
        assert (classify(g[["u_x", "u_y", "u_z"]].to_numpy(), s[g.index[0]]) == g.region).all()


def test_printed_eq1_is_left_handed_ours_right_handed():
    R = poses(_table())[:, :3, :3]
    X, Z = R[:, :, 0], R[:, :, 2]
    printed = np.stack([X, np.cross(X, Z), Z], axis=-1)  # Y_e = X_e x Z_e as printed
    assert np.allclose(np.linalg.det(printed), -1.0)


def test_regions_follow_the_stem():
    s = stem_vector(math.radians(45), math.pi / 2)
    back, right = np.array([0, 1.0, 0]), np.cross([0, 1.0, 0], s)
    assert classify(np.array([-back, back, -right, right]), s).tolist() == [1, 2, 3, 4]
    assert right[0] > 0 and right[2] < 0  # right = towards +X and down for a stem leaning to +X


def test_acceptable_posture_angle_is_90_minus_eps():
    T = poses(_table())[:10]
    u = T[:, :3, 0]
    for eps in np.radians([-30, -7, 0, 12, 30]):
        Z = acceptable_poses(T, eps)[:, :3, 2]
        assert np.allclose(np.degrees(np.arccos(np.einsum("ni,ni->n", Z, u))), 90 - np.degrees(eps))
    assert np.allclose(rot_y(np.array([0.3]))[0] @ rot_y(np.array([-0.3]))[0], np.eye(3))


def test_objectives_hand_checked():
    pk = _settings().picking
    ev = DesignEval(np.radians([0.0, 10.0, -30.0, np.nan, 45.0]), np.zeros((5, 7)), pk.half_width)
    assert np.allclose(ev.alpha_deg, [90, 80, 60, 0, 45])
    assert ev.sigma_deg == pytest.approx((0 + 10 + 30 + 90 + 45) / 5)
    assert ev.reachability == pytest.approx(3 / 5)
    assert arm_length_mm(np.array([0.1223, 0.3633, 0.6, 0.287])) == pytest.approx(1372.6)  # not 403.3507


def _fk_poses(n, eps_deg, seed=3):
    """Ideal poses T_s such that T_s Rot(y, eps) is an FK pose of the paper's design."""
    kin = kinematics("tomato7")
    d = np.array([0.1223, 0.3633, 0.6, 0.287])
    rng = np.random.default_rng(seed)
    lo, hi = kin.arm.joint_limits(kin.arm.design_vector(d))
    F = kin.fk(lo + (hi - lo) * (0.3 + 0.4 * rng.random((n, 7))), kin.arm.design_vector(d))
    return kin, d, acceptable_poses(F, -math.radians(eps_deg))


def test_banded_ik_solves_within_the_first_feasible_band():
    pk = _settings().picking
    for eps in (0.0, 17.0, 45.0):
        kin, d, T = _fk_poses(20, eps)
        ev = evaluate_design(kin, T, d, pk, seed=1, threads=1)
        assert ev.solved.all()
        band = next(b for b in np.degrees(pk.bands) if b >= eps - 1e-9)  # the constructed angle is feasible here
        assert np.all(np.abs(np.degrees(ev.eps)) <= band + 1e-6)
        # the returned posture realises the acceptable posture T_s Rot(y, eps) of Eq. 2-3
        F = kin.fk(ev.q, kin.arm.design_vector(d))
        assert np.allclose(F, acceptable_poses(T, ev.eps), atol=1e-4)
        assert ev.reachable.all() == (np.abs(np.degrees(ev.eps)) <= 30 + 1e-9).all()
        if eps == 0.0:
            assert np.allclose(ev.eps, 0.0) and ev.sigma_deg == pytest.approx(0.0, abs=1e-9)


def test_discrete_search_follows_algorithm_1():
    assert np.allclose(np.degrees(discrete_angles(math.radians(2), math.radians(6))), [0, 2, -2, 4, -4, 6, -6])
    kin, d, T = _fk_poses(10, 4.0)
    ev = evaluate_discrete(kin, T, d, _settings().picking, seed=1, limit=math.radians(10), threads=1)
    # eps = 4 deg is feasible and comes 4th in the order, so a solution is found at |eps| <= 4 on the grid
    assert ev.solved.all() and np.all(np.isin(np.round(np.degrees(ev.eps), 9), [0, 2, -2, 4]))
    assert np.allclose(kin.fk(ev.q, kin.arm.design_vector(d)), acceptable_poses(T, ev.eps), atol=1e-4)


def _toy(d):
    return float(np.sum((d - 0.3) ** 2) * 1e3), float(np.sum(d) * 1e3)


def test_nsga2_same_seed_same_front():
    nsga = S.NSGA2(pop_size=10, n_gen=3, pc=0.9, pm=0.1, eta_c=15, eta_m=20)
    lo, hi = np.array([100, 100, 100, 275.0]), np.array([600, 500, 600, 300.0])
    a, b, c = (run_nsga2(_toy, lo, hi, nsga, seed) for seed in (5, 5, 6))
    pd.testing.assert_frame_equal(a.front, b.front)
    pd.testing.assert_frame_equal(a.evaluated, b.evaluated)
    assert not a.evaluated.equals(c.evaluated)
    assert len(a.history) == 3 and a.evaluated.generation.max() == 3
    X = a.evaluated[["d1_mm", "d3_mm", "d5_mm", "d7_mm"]].to_numpy()
    assert np.all(X >= lo) and np.all(X <= hi)


def test_nsga2_on_real_objective_is_deterministic():
    st = _settings()
    kin, T = kinematics("tomato7"), poses(_table())[:24]
    nsga = S.NSGA2(pop_size=4, n_gen=2, pc=0.9, pm=0.1, eta_c=15, eta_m=20)

    def f(d):
        return evaluate_design(kin, T, d, st.picking, seed=2, threads=1).sigma_deg, arm_length_mm(d)

    lo, hi = np.array([100, 100, 100, 275.0]), np.array([600, 500, 600, 300.0])
    a, b = run_nsga2(f, lo, hi, nsga, 1), run_nsga2(f, lo, hi, nsga, 1)
    pd.testing.assert_frame_equal(a.evaluated, b.evaluated)


def test_choice_rules():
    front = pd.DataFrame({"sigma_deg": [20.0, 10.0, 6.0, 5.9], "L_mm": [800.0, 1000.0, 1300.0, 1500.0]})
    assert choose(front, S.Choice("min_sigma", 0.3)) == 3
    # normalised: sigma_hat = [1, .29, .007, 0], L_hat = [0, .29, .71, 1]; 0.3 L + 0.7 sigma -> row 2
    assert choose(front, S.Choice("weighted_sum", 0.3)) == 2
    assert choose(front, S.Choice("weighted_sum", 1.0)) == 0


@pytest.mark.parametrize("patch, field", [
    ({"task_space": {"region_counts": [2, 2, 1, 500], "n_endpoints": 100}}, "task_space.region_counts"),
    ({"task_space": {"stem_angle_deg": [60, 30]}}, "task_space.stem_angle_deg"),
    ({"picking": {"acceptable_deg": [50, 120]}}, "picking.acceptable_deg"),
    ({"picking": {"bands_deg": [0, 10, 20]}}, "picking.bands_deg"),
    ({"picking": {"bands_deg": [0, 30, 20]}}, "picking.bands_deg"),
    ({"validation": {"sweep_mm": {"d1": [600, 100], "d3": [100, 500], "d5": [100, 600], "d7": [275, 300]}}},
     "validation.sweep_mm.d1"),
])
def test_bad_settings_name_the_field(patch, field):
    with pytest.raises(ValueError, match=f"tomato_harvest.{field}"):
        _settings(patch)


@pytest.mark.parametrize("patch, field", [
    ({"task_space": {"n_models": 0}}, "tomato_harvest.task_space.n_models"),
    ({"nsga2": {"pc": 1.5}}, "tomato_harvest.nsga2.pc"),
    ({"choice": {"rule": "knee"}}, "tomato_harvest.choice.rule"),
    ({"typo": 1}, "tomato_harvest.typo"),
])
def test_bad_config_names_file_and_field(tmp_path, patch, field):
    import yaml

    f = tmp_path / "bad.yaml"
    f.write_text(yaml.safe_dump({"tomato_harvest": patch}))
    with pytest.raises(ConfigError, match=f"bad.yaml.*field '{field}'"):
        load_config(ROOT / "config/config.yaml", f)


def test_wrist_prefilter_never_rejects_a_reachable_pose():
    from pipeline.tomato_harvest.reachability import wrist_feasible

    kin = kinematics("tomato7")
    rng = np.random.default_rng(11)
    lo_d, hi_d = kin.arm.design_bounds
    for _ in range(5):
        d = lo_d + (hi_d - lo_d) * rng.random(4)
        p = kin.arm.design_vector(d)
        lo, hi = kin.arm.joint_limits(p)
        F = kin.fk(lo + (hi - lo) * rng.random((400, 7)), p)
        eps = rng.uniform(-math.radians(30), math.radians(30), 400)
        T = acceptable_poses(F, -eps)  # F = T Rot(y, eps): a solution exists with this eps
        assert wrist_feasible(T, d, math.radians(30), math.radians(120)).all()
    # and it does reject poses far beyond the reach
    T = np.tile(np.eye(4), (3, 1, 1))
    T[:, :3, 3] = [[3.0, 0, 0], [0, 3.0, 0], [0, 0, 3.0]]
    assert not wrist_feasible(T, np.array([0.1223, 0.3633, 0.6, 0.287]), math.radians(30), math.radians(120)).any()
