"""vine_prune: Jacobian claims of the paper, local and global indices, Eq. 15-16, NSGA-II, config errors."""
import copy

import numpy as np
import pytest
import yaml

from casadi_models.arm_files import arm_path, parse_arm
from casadi_models.kinematics import build_kinematics, kinematics
from casadi_models.views import section_view
from pipeline.core.config import ConfigError
from pipeline.workflow.precheck import check_config
from pipeline.vine_prune import indices as ix
from pipeline.vine_prune.optimisation import DesignSpace, non_dominated, run_nsga2, sample_feasible
from pipeline.vine_prune.settings import section_with_defaults
from pipeline.vine_prune.task_space import reach_bounds, reach_for_shoulder_height

RNG = np.random.default_rng(3)


def _jac(arm, q, p):
    return kinematics(arm).jacobian(q, p)


def _with_l1(name, l1):
    data = yaml.safe_load(open(arm_path("prubot7")))
    data["joints"][0][3] = l1
    arm = parse_arm(data)
    return build_kinematics(arm if name == "prubot7" else section_view(arm, 4, "next_d", {4: np.pi / 2}))


@pytest.mark.parametrize("name", ["prubot_arm4", "prubot7"])
def test_translational_jacobian_independent_of_l1(name):
    kin_a, kin_b = _with_l1(name, 0.45), _with_l1(name, 1.7)
    lo, hi = kin_a.arm.joint_limits()
    Q = RNG.uniform(lo, hi, (50, kin_a.n))
    np.testing.assert_allclose(kin_a.jacobian(Q)[:, :3], kin_b.jacobian(Q)[:, :3], atol=1e-12)
    # the position itself does depend on l1: the test could fail
    assert not np.allclose(kin_a.positions(Q), kin_b.positions(Q))


@pytest.mark.parametrize("name", ["prubot_arm4", "prubot7"])
def test_rotational_jacobian_independent_of_link_lengths(name):
    kin = kinematics(name)
    lo, hi = kin.arm.joint_limits()
    Q = RNG.uniform(lo, hi, (50, kin.n))
    JR1 = kin.jacobian(Q, [0.3, 1.1])[:, 3:]
    JR2 = kin.jacobian(Q, [1.2, 0.2])[:, 3:]
    np.testing.assert_allclose(JR1, JR2, atol=1e-12)
    assert not np.allclose(kin.jacobian(Q, [0.3, 1.1])[:, :3], kin.jacobian(Q, [1.2, 0.2])[:, :3])


def test_local_indices_match_numpy_svd():
    kin = kinematics("prubot_arm4")
    ev = ix.Evaluator(kin)
    lo, hi = kin.arm.joint_limits()
    Q = RNG.uniform(lo, hi, (200, 4))
    p = (0.6, 0.9)
    w, delta = ix.local_indices(*ev.det_trace(Q, p))
    s = np.linalg.svd(kin.jacobian(Q, p)[:, :3], compute_uv=False)  # (N, 3)
    np.testing.assert_allclose(w, s.prod(axis=1), rtol=1e-9, atol=1e-10)
    lam = s**2
    np.testing.assert_allclose(delta, np.cbrt(lam.prod(axis=1)) / lam.mean(axis=1), rtol=1e-8, atol=1e-10)
    assert np.all((delta >= 0) & (delta <= 1 + 1e-12))


def _grid(n=8):
    kin = kinematics("prubot_arm4")
    lo, hi = kin.arm.joint_limits()
    return ix.Evaluator(kin), ix.gauss_legendre_grid(lo, hi, (1, 2, 3), n, {"2": [0], "4": [-90, 90]})


def test_global_indices_scaling_laws():
    ev, g = _grid()
    base, scaled = ix.global_indices(ev, g, (0.5, 0.8)), ix.global_indices(ev, g, (1.0, 1.6))
    assert scaled["w2_mean"] == pytest.approx(2**6 * base["w2_mean"], rel=1e-10)
    assert scaled["w_gosselin"] == pytest.approx(2**3 * base["w_gosselin"], rel=1e-10)
    assert scaled["iso_volume"] == pytest.approx(base["iso_volume"], rel=1e-10)
    assert scaled["iso_uniform"] == pytest.approx(base["iso_uniform"], rel=1e-10)
    # a different ratio gives a different isotropy
    assert ix.global_indices(ev, g, (0.5, 0.4))["iso_volume"] != pytest.approx(base["iso_volume"], rel=1e-3)


def test_global_index_independent_of_joint1():
    ev, g = _grid(6)
    Q = g.Q.copy()
    Q[:, 0] = 1.234
    moved = ix.Grid(Q, g.W, g.kind)
    a, b = ix.global_indices(ev, g, (0.7, 0.7)), ix.global_indices(ev, moved, (0.7, 0.7))
    assert a["w2_mean"] == pytest.approx(b["w2_mean"], rel=1e-10)
    assert a["iso_volume"] == pytest.approx(b["iso_volume"], rel=1e-10)


def test_eq15_structure_and_closed_form_a():
    ev, g = _grid()
    fit = ix.fit_eq15(ev, g, np.linspace(0.2, 1.2, 3))
    assert fit["max_rel_residual"] < 1e-9
    assert abs(fit["c_cross"]) < 1e-9 * fit["a"]
    lo, hi = ev.kin.arm.joint_limits()
    assert fit["a"] == pytest.approx(ix.exact_a(lo[1], hi[1], lo[3], hi[3]), rel=1e-9)


def test_quadrature_agrees_with_monte_carlo():
    ev, g = _grid()
    lo, hi = ev.kin.arm.joint_limits()
    mc = ix.monte_carlo_grid(lo, hi, (1, 2, 3), 40000, np.random.default_rng(0))
    a, b = ix.global_indices(ev, g, (0.7, 0.7)), ix.global_indices(ev, mc, (0.7, 0.7))
    se = ix.monte_carlo_stderr(ev, mc, (0.7, 0.7))
    assert abs(a["w2_mean"] - b["w2_mean"]) < 5 * se["w2_mean"]
    assert abs(a["iso_uniform"] - b["iso_uniform"]) < 5 * se["iso_uniform"]


def test_indices_do_not_depend_on_joint2_twist_sign():
    from pipeline.vine_prune.readings import section_arm
    s = section_with_defaults({})
    kin_f = build_kinematics(section_arm(s, {"name": "plus", "joint2_twist_deg": 90}))
    assert kin_f.arm.joints[1].alpha == pytest.approx(np.pi / 2) and kinematics("prubot_arm4").arm.joints[1].alpha < 0
    ev, g = _grid(6)
    a = ix.global_indices(ev, g, (0.6, 0.8))
    b = ix.global_indices(ix.Evaluator(kin_f), g, (0.6, 0.8))
    assert a["w2_mean"] == pytest.approx(b["w2_mean"], rel=1e-9)
    assert a["iso_volume"] == pytest.approx(b["iso_volume"], rel=1e-9)


def test_prubot7_zero_posture_straight_and_elbow_clears_wall():
    kin = kinematics("prubot7")
    np.testing.assert_allclose(kin.fk(np.zeros(7))[:3, 3], [0, 0, 0.45 + 0.7 + 0.7 + 0.44], atol=1e-12)
    # elbow (frame 3 origin) at the joint-2 limit: 0.45 - 0.7 sin(30 deg) = 0.10 m off the wall plane z0 = 0
    q = np.zeros(7)
    q[1] = np.radians(120)
    assert kin.frames(q)[4][2, 3] == pytest.approx(0.10, abs=1e-12)


def test_reach_bounds_eq2_to_4():
    b = reach_bounds(1.0, 1.0, 0.8)
    assert b["reach_m"] == pytest.approx(np.hypot(0.8, 1.0))
    assert (b["lower_m"], b["upper_m"]) == (pytest.approx(1.3), pytest.approx(1.4))
    # h1 = (A + B)/2 minimises max(C, D)
    hs = np.linspace(0.2, 1.8, 161)
    assert hs[np.argmin([reach_for_shoulder_height(1, 1, 0.8, h) for h in hs])] == pytest.approx(1.0)
    with pytest.raises(ValueError, match="R"):
        reach_bounds(1.0, 1.0, -0.8)


def _tiny_objectives(l2, l3):
    return np.exp(-ix.eq15(0.24, 0.35, l2, l3)), -np.exp(-(np.log(l3 / l2) + 0.4) ** 2)


def test_nsga2_same_seed_same_front():
    space = DesignSpace(1.3, 1.4, 0.1, 1.3)
    r1 = run_nsga2(space, _tiny_objectives, 20, 8, 0.8, 0.5, seed=5)
    r2 = run_nsga2(space, _tiny_objectives, 20, 8, 0.8, 0.5, seed=5)
    np.testing.assert_array_equal(r1["X"], r2["X"])
    r3 = run_nsga2(space, _tiny_objectives, 20, 8, 0.8, 0.5, seed=6)
    assert not np.array_equal(r1["X"], r3["X"])
    s = r1["front_X"].sum(axis=1)
    assert np.all((s >= 1.3 - 1e-9) & (s <= 1.4 + 1e-9))


def test_feasible_samples_and_non_dominated():
    space = DesignSpace(1.3, 1.4, 0.1, 1.3)
    X = sample_feasible(space, 5000, np.random.default_rng(1), batch=20000)
    assert X.shape == (5000, 2) and (space.constraints(X[:, 0], X[:, 1]) <= 0).all()
    F = np.column_stack(_tiny_objectives(X[:, 0], X[:, 1]))
    m = non_dominated(F)
    for i in np.flatnonzero(m):  # no sample dominates a front member
        assert not ((F <= F[i]).all(axis=1) & (F < F[i]).any(axis=1)).any()


def test_bad_config_values_are_named():
    base = yaml.safe_load(open("config/config.yaml"))
    bad = copy.deepcopy(base)
    bad["vine_prune"]["optimisation"]["crossover_prob"] = 1.5
    with pytest.raises(ConfigError, match="vine_prune.optimisation.crossover_prob.*<= 1"):
        check_config(bad)
    bad = copy.deepcopy(base)
    bad["vine_prune"]["indices"]["isotropy_weighting"] = "area"
    with pytest.raises(ConfigError, match="isotropy_weighting"):
        check_config(bad)
    with pytest.raises(ValueError, match="design_bounds_m"):
        section_with_defaults({"optimisation": {"design_bounds_m": [1.3, 0.1]}})
    with pytest.raises(ValueError, match="breakpoints_deg.4"):
        section_with_defaults({"indices": {"breakpoints_deg": {"4": [90, -90]}}})


@pytest.mark.parametrize("twist_deg", [None, 90.0])
def test_affine_basis_equals_the_casadi_gram(twist_deg):
    """The affine-basis path (J_T = J_T(q, 0) + sum p_k dJ_T/dp_k, NumPy per design) gives the
    CasADi Function's det, trace and volume element, and the same global indices, to round-off."""
    data = yaml.safe_load(open(arm_path("prubot7")))
    if twist_deg is not None:
        data["joints"][1][2] = twist_deg
    kin = build_kinematics(section_view(parse_arm(data), 4, "next_d", {4: np.pi / 2}))
    fast, ref = ix.Evaluator(kin), ix.Evaluator(kin, affine=False)
    assert fast.basis_fn is not None and ref.basis_fn is None
    lo, hi = kin.arm.joint_limits()
    g = ix.gauss_legendre_grid(lo, hi, (1, 2, 3), 6, {"2": [0], "3": [-90, 90], "4": [-90, 90]})
    for p in [(0.7, 0.7), (0.1, 1.3), (1.3, 0.1)]:
        A, B = fast.evaluate(g.Q, p), ref.evaluate(g.Q, p)
        np.testing.assert_allclose(A, B, rtol=1e-12, atol=1e-14 * np.abs(B).max())
        a, b = ix.global_indices(fast, g, p), ix.global_indices(ref, g, p)
        assert a.keys() == b.keys()
        for k in a:
            assert a[k] == pytest.approx(b[k], rel=1e-12), k
    assert fast.basis(g.Q)[0] is fast.basis(g.Q)[0]  # one basis per grid, reused for every design


def test_affine_basis_refuses_a_design_that_enters_nonlinearly():
    """A design entering J_T nonlinearly (here a 2R arm whose second link is p^2) gets the CasADi path."""
    import casadi as ca
    from types import SimpleNamespace

    q, p = ca.SX.sym("q", 2), ca.SX.sym("p", 1)
    pos = ca.vertcat(ca.cos(q[0]) + p**2 * ca.cos(q[0] + q[1]), ca.sin(q[0]) + p**2 * ca.sin(q[0] + q[1]), 0)
    J = ca.vertcat(ca.jacobian(pos, q), ca.SX.zeros(3, 2))
    kin = SimpleNamespace(q=q, p=p, n=2, arm=SimpleNamespace(name="two_link"),
                          jac_fn=ca.Function("J", [q, p], [J]))
    ev = ix.Evaluator(kin, joints=(0, 1))
    assert ix.affine_basis_fn(kin) is None and ev.basis_fn is None
    Q = RNG.uniform(-3, 3, (30, 2))
    det, tr = ev.det_trace(Q, [1.3])
    Jn = np.array([[[-np.sin(a) - 1.69 * np.sin(a + b), -1.69 * np.sin(a + b)],
                    [np.cos(a) + 1.69 * np.cos(a + b), 1.69 * np.cos(a + b)]] for a, b in Q])
    np.testing.assert_allclose(tr, np.einsum("nij,nij->n", Jn, Jn), rtol=1e-12)
    np.testing.assert_allclose(det, 0.0, atol=1e-12)  # rank 2 in 3-D: det(J J^T) = 0
