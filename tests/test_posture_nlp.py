"""The arm-generic posture NLP and the minimax (casadi_models/posture_nlp.py, minimax.py) against
the closed-form PRRPR reduction, on PRRPR and on two variant arm files (tests/fixtures/arms)."""
from pathlib import Path

import numpy as np
import pytest

from casadi_models.arm_files import load_arm
from casadi_models.minimax import design_limits, minimax_design, smallest_design_limits, smallest_limits
from casadi_models.posture_nlp import build_posture_nlp, solve_batch, solve_forms
from pipeline.arms.dh_reference import dh_product
from pipeline.tomato_prune.casadi_check import agreement, exact_minimax
from pipeline.tomato_prune.geometry import prrpr_geometry
from pipeline.tomato_prune.posture import solve_posture
from pipeline.tomato_prune.settings import TaskSpace
from pipeline.tomato_prune.task_space import branch_directions, sample_points

ARMS = Path(__file__).parent / "fixtures" / "arms"
PRRPR = load_arm("prrpr")
G = prrpr_geometry(PRRPR)
BAND = (np.radians(30), np.radians(150))
PAPER = np.array([0.953149, 0.63232])
TASK = TaskSpace(n_points=3, x=(0.4325, 0.4825), y=(0.0, 1.0), z=(0.63, 0.88), opening=(np.radians(30), np.pi / 2),
                 n_opening=3, n_azimuth=8)


@pytest.fixture(scope="module")
def forms():
    P = sample_points(TASK, 11)
    L, _, _ = branch_directions(TASK)
    return P, L, np.repeat(P, len(L), axis=0), np.tile(L, (len(P), 1))


@pytest.fixture(scope="module")
def nlp():
    return build_posture_nlp(PRRPR)


def _round_trip(arm, q, D, l, p):
    lo, hi = arm.joint_limits(p)
    for qi, Di, li in zip(q, D, l):
        T = dh_product(arm, qi, p)                     # independent numpy DH product
        assert np.linalg.norm(T[:3, 3] - Di) < 1e-6    # the shear point is on the cut point
        assert abs(T[:3, 0] @ li) < 1e-6               # X perpendicular to the branch
        assert np.all(qi >= lo - 1e-9) and np.all(qi <= hi + 1e-9)


def test_nlp_round_trip_and_closed_form_angles(forms, nlp):
    P, L, D, l = forms
    r = solve_forms(nlp, P, L, PAPER, 2, np.random.default_rng(0))
    cf = solve_posture(G, D, l, *PAPER, BAND, d1_step=1e-3, iterations=30)
    ok = r.feasible
    assert ok.mean() > 0.9
    _round_trip(PRRPR, r.q[ok], D[ok], l[ok], PAPER)
    a = agreement(cf, r, (30.0, 150.0))
    assert a["same_verdict"] >= 0.95
    assert a["nlp_better_deg_max"] < 0.05                  # the closed form is the global optimum
    both = cf.feasible & ok
    assert np.mean(np.abs(cf.beta[both] - r.beta[both]) < 0.05) >= 0.9


def test_nlp_keeps_the_closed_form_optimum(forms, nlp):
    """Started at the closed form's answer the NLP stays at the same angle (it is a KKT point)."""
    _, _, D, l = forms
    cf = solve_posture(G, D, l, *PAPER, BAND, d1_step=1e-3, iterations=40)
    f = cf.feasible
    q, ok, c = solve_batch(nlp, D[f], l[f], PAPER, cf.q[f])
    beta = 90 - np.abs(np.degrees(np.arccos(np.clip(c, -1, 1))) - 90)
    assert ok.all()
    np.testing.assert_allclose(beta, cf.beta[f], atol=1e-3)


def test_nlp_on_a_variant_with_the_telescope_one_joint_later(forms):
    """PRRRP (roll before telescope) reaches the same tool frames: same angles as the PRRPR closed form."""
    arm = load_arm(ARMS / "prrrp_telescope_last.yaml")
    with pytest.raises(ValueError, match="PRRPR structure"):
        prrpr_geometry(arm)
    P, L, D, l = forms
    r = solve_forms(build_posture_nlp(arm), P, L, PAPER, 2, np.random.default_rng(0))
    _round_trip(arm, r.q[r.feasible], D[r.feasible], l[r.feasible], PAPER)
    cf = solve_posture(G, D, l, *PAPER, BAND, d1_step=1e-3, iterations=30)
    both = cf.feasible & r.feasible
    assert np.mean(r.reachable((30, 150)) == cf.reachable) >= 0.95
    assert np.mean(np.abs(cf.beta[both] - r.beta[both]) < 0.05) >= 0.9
    # the telescope is now joint 5 and carries d4max
    assert [i for i, _ in design_limits(arm)] == [0, 4]


def test_nlp_on_a_variant_with_one_more_revolute_joint(forms):
    """RPRRPR (base yaw): from the PRRPR optimum at yaw 0 the NLP only gets squarer to the branch."""
    arm = load_arm(ARMS / "rprrpr_base_yaw.yaml")
    _, _, D, l = forms
    cf = solve_posture(G, D, l, *PAPER, BAND, d1_step=1e-3, iterations=30)
    f = cf.feasible
    q0 = np.column_stack([np.zeros(f.sum()), cf.q[f]])
    q, ok, c = solve_batch(build_posture_nlp(arm), D[f], l[f], PAPER, q0)
    assert ok.all()
    _round_trip(arm, q, D[f], l[f], PAPER)
    beta = 90 - np.abs(np.degrees(np.arccos(np.clip(c, -1, 1))) - 90)
    assert np.all(np.abs(c) <= np.abs(np.cos(np.radians(cf.alpha[f]))) + 1e-5)   # |cos| ~ 1e-5: 6e-4 deg
    assert np.any(beta > cf.beta[f] + 0.1)                # the extra joint is used


def test_smallest_limits_is_the_brute_force_maximum():
    rng = np.random.default_rng(4)
    travel = rng.random((50, 3)) * [1.2, 1.0, 3.0]
    t = smallest_limits(travel, np.array([1.0, 2.0, 0.5]))
    np.testing.assert_allclose(t, travel.max(axis=0), atol=1e-9)
    with pytest.raises(ValueError, match="weights"):
        smallest_limits(travel, np.array([1.0, -1.0, 1.0]))
    q = np.column_stack([travel[:, 0], np.zeros(50), np.ones(50), travel[:, 1], np.zeros(50)])
    assert smallest_design_limits(PRRPR, q) == pytest.approx({"d1max": travel[:, 0].max(), "d4max": travel[:, 1].max()})


def test_minimax_design_equals_brute_force_on_a_tiny_form_set(forms, nlp):
    P, L, D, l = forms
    bounds = np.array([1.2, 1.0])
    r = solve_forms(nlp, P[:2], L[::3], bounds, 2, np.random.default_rng(0))
    reach = r.reachable((30, 150))
    Dr, lr = np.repeat(P[:2], len(L[::3]), axis=0)[reach], np.tile(L[::3], (2, 1))[reach]
    assert len(Dr) >= 5
    m = minimax_design(PRRPR, Dr, lr, r.q[reach], (30.0, 150.0))
    assert m.status == "Solve_Succeeded" and m.max_violation < 1e-6
    ex = exact_minimax(G, Dr, lr, *bounds, BAND, 1e-4, (1.0, 1.0))
    assert m.limits.sum() == pytest.approx(sum(ex), abs=1e-3)
    # every form stays reachable inside the limits found (closed form at that design)
    cf = solve_posture(G, Dr, lr, *(m.limits + 1e-6), BAND, d1_step=1e-4, iterations=30)
    assert cf.reachable.all()


def test_minimax_refuses_design_variables_in_the_geometry():
    with pytest.raises(ValueError, match="upper joint limits only"):
        design_limits(load_arm("tomato7"))


# --- the batched SQP in generated C (method "sqp"): same NLP, same driver

@pytest.fixture(scope="module")
def sqp(tmp_path_factory):
    return build_posture_nlp(PRRPR, method="sqp", cache_dir=tmp_path_factory.mktemp("build"))


def test_sqp_round_trip_and_agreement_with_ipopt_and_closed_form(forms, nlp, sqp):
    P, L, D, l = forms
    r = solve_forms(sqp, P, L, PAPER, 2, np.random.default_rng(0))
    ri = solve_forms(nlp, P, L, PAPER, 2, np.random.default_rng(0))
    cf = solve_posture(G, D, l, *PAPER, BAND, d1_step=1e-3, iterations=30)
    _round_trip(PRRPR, r.q[r.feasible], D[r.feasible], l[r.feasible], PAPER)
    a = agreement(cf, r, (30.0, 150.0))
    # 8 azimuths 45 deg apart: warm starts help less than with the study's 30; both local solvers
    # miss a few forms here (IPOPT 2 of 72, the SQP 4), the full run agrees on > 99.5 %
    assert a["same_verdict"] >= 0.9 and a["nlp_better_deg_max"] < 0.05
    both = cf.feasible & r.feasible
    assert np.mean(np.abs(cf.beta[both] - r.beta[both]) < 0.05) >= 0.9
    assert np.mean(r.reachable((30, 150)) == ri.reachable((30, 150))) >= 0.9


def test_sqp_keeps_the_closed_form_optimum_and_finds_it_from_nearby(forms, sqp):
    """From the closed form's answer the SQP stays at its angle (a KKT point); from a start
    perturbed by 0.05 (m, rad) it gets back to the same angle on most forms."""
    _, _, D, l = forms
    cf = solve_posture(G, D, l, *PAPER, BAND, d1_step=1e-3, iterations=40)
    f = cf.feasible
    q, ok, c = solve_batch(sqp, D[f], l[f], PAPER, cf.q[f])
    beta = 90 - np.abs(np.degrees(np.arccos(np.clip(c, -1, 1))) - 90)
    assert ok.all()
    np.testing.assert_allclose(beta, cf.beta[f], atol=1e-3)
    q0 = cf.q[f] + np.random.default_rng(1).uniform(-0.05, 0.05, cf.q[f].shape)
    q, ok, c = solve_batch(sqp, D[f], l[f], PAPER, q0)
    beta = 90 - np.abs(np.degrees(np.arccos(np.clip(c, -1, 1))) - 90)
    assert ok.mean() > 0.9 and np.mean(np.abs(beta[ok] - cf.beta[f][ok]) < 0.01) > 0.8


@pytest.mark.parametrize("fixture", ["prrrp_telescope_last.yaml", "rprrpr_base_yaw.yaml"])
def test_sqp_runs_unchanged_on_variant_arms(forms, fixture, tmp_path):
    """The SQP is generated from the arm file: a PRRRP and an RPRRPR compile and solve with no
    code change; the PRRRP reaches the PRRPR's tool frames, so its angles are the closed form's;
    the RPRRPR's extra joint can only make the tool squarer to the branch."""
    arm = load_arm(ARMS / fixture)
    P, L, D, l = forms
    r = solve_forms(build_posture_nlp(arm, method="sqp", cache_dir=tmp_path), P, L, PAPER, 2, np.random.default_rng(0))
    _round_trip(arm, r.q[r.feasible], D[r.feasible], l[r.feasible], PAPER)
    cf = solve_posture(G, D, l, *PAPER, BAND, d1_step=1e-3, iterations=30)
    both = cf.feasible & r.feasible
    assert np.mean(r.feasible == cf.feasible) >= 0.95
    if arm.n == 5:
        assert np.mean(np.abs(cf.beta[both] - r.beta[both]) < 0.05) >= 0.9
    else:
        assert np.mean(r.beta[both] >= cf.beta[both] - 0.05) >= 0.9


def test_bad_posture_settings_are_refused():
    with pytest.raises(ValueError, match="method 'newton'"):
        build_posture_nlp(PRRPR, method="newton")
    with pytest.raises(ValueError, match="tol_pos"):
        build_posture_nlp(PRRPR, tol_pos=0.5)


def test_registry_minimax_objective_is_the_epigraph_route():
    """codesign's minimax_limits and joint_travel read the reached postures through
    casadi_models.minimax: the column maxima (brute force) of the design-limited joints."""
    from casadi_models.kinematics import kinematics
    from pipeline.codesign.settings import case as case_settings
    from pipeline.codesign.settings import section_with_defaults
    from pipeline.toolkit.objectives import Evaluator, objective
    from pipeline.toolkit.reach import Reach

    rng = np.random.default_rng(5)
    lo, hi = PRRPR.joint_limits(PAPER)
    q = lo + (hi - lo) * rng.random((40, 5))
    phi = np.where(rng.random(40) < 0.8, 0.0, np.nan)          # 80 % reached
    ev = Evaluator(kinematics("prrpr"), lambda p, q0, hint: Reach(phi, q, 0.1))
    reached = q[np.isfinite(phi)]
    assert objective("minimax_limits").fn(ev, PAPER) == pytest.approx(1e3 * (reached[:, 0].max() + reached[:, 3].max()))
    assert objective("joint_travel").fn(ev, PAPER) == pytest.approx(1e3 * reached[:, [0, 3]].max())
    bad = section_with_defaults({"cases": [{"name": "t", "arm": "tomato7", "task": "config/tasks/sweet_pepper.yaml",
                                            "objectives": ["minimax_limits"]}]})["cases"][0]
    with pytest.raises(ValueError, match=r"codesign\.cases\[0\]\.objectives.*upper joint limits"):
        case_settings(bad, 0)


def test_minimax_front_then_coupled_nlp_equals_brute_force(forms, sqp):
    """The oracle front (posture NLP at trial designs) is an upper bound near the brute force; the
    coupled epigraph NLP started from it reaches the brute force (to its 0.1 mm slide grid)."""
    from casadi_models.minimax import minimax_front
    from casadi_models.posture_nlp import cold_starts

    P, L, D, l = forms
    bounds = np.array([1.2, 1.0])
    r = solve_forms(sqp, P, L, bounds, 2, np.random.default_rng(0))
    reach = r.reachable((30, 150))
    Dr, lr = D[reach], l[reach]
    fr = minimax_front(sqp, Dr, lr, r.q[reach], (30.0, 150.0), None, 6, 10,
                       cold_starts(sqp, bounds, 6, np.random.default_rng(1)))
    ex = exact_minimax(G, Dr, lr, *bounds, BAND, 1e-4, (1.0, 1.0))
    assert fr.best.sum() >= sum(ex) - 2e-3 and np.all(np.isfinite(fr.q))
    assert np.all(fr.q[:, [0, 3]] <= fr.best + 1e-9)              # the front's postures fit its design
    m = minimax_design(PRRPR, Dr, lr, fr.q, (30.0, 150.0))
    assert m.status == "Solve_Succeeded" and m.max_violation < 1e-6
    assert m.limits.sum() == pytest.approx(sum(ex), abs=1e-3)
    with pytest.raises(ValueError, match="n_grid"):
        minimax_front(sqp, Dr, lr, r.q[reach], (30.0, 150.0), None, 1)
