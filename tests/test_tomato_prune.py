"""tomato_prune: posture-optimal IK round trips, the alpha band, hard limits, the reachability
map against per-form solutions, determinism and config errors."""
import copy
import re

import numpy as np
import pytest
import yaml

from casadi_models.arm_files import load_arm
from pipeline.core.config import ROOT, ConfigError
from pipeline.workflow.precheck import check_config, load_config
from pipeline.arms.dh_reference import dh_product
from pipeline.tomato_prune.geometry import prrpr_geometry
from pipeline.tomato_prune.optimisation import optimise_lengths, pareto_front
from pipeline.tomato_prune.posture import axis_cost, solve_posture
from pipeline.tomato_prune.reachability import reach_map
from pipeline.tomato_prune.study import forms, study_settings, task_space_study

ARM = load_arm("prrpr")
G = prrpr_geometry(ARM)
BAND = (np.radians(30), np.radians(150))


@pytest.fixture(scope="module")
def section():
    c = load_config(ROOT / "config/config.yaml", ROOT / "config/smoke.yaml")["tomato_prune"]
    c = copy.deepcopy(c)
    c["task_space"]["n_points"] = 12
    return c


@pytest.fixture(scope="module")
def task(section):
    return task_space_study(section, seed=3)


def test_task_space_has_210_directions_opening_30_to_90_deg(task):
    l = task["directions"]
    assert l.shape == (210, 3)
    np.testing.assert_allclose(np.linalg.norm(l, axis=1), 1.0)
    opening = np.degrees(np.arccos(l[:, 2]))
    assert opening.min() == pytest.approx(30) and opening.max() == pytest.approx(90)
    assert len(np.unique(np.round(l, 9), axis=0)) == 210


@pytest.mark.parametrize("d1max, d4max", [(0.953149, 0.63232), (0.3, 0.45)])
def test_posture_round_trip_band_and_limits(task, d1max, d4max):
    D, l = forms(task)
    r = solve_posture(G, D, l, d1max, d4max, BAND, d1_step=5e-3, iterations=20)
    p = np.array([d1max, d4max])
    lo, hi = ARM.joint_limits(p)
    ok = r.feasible
    assert ok.any()
    assert np.all(r.q[ok] >= lo - 1e-12) and np.all(r.q[ok] <= hi + 1e-12)
    for i in np.flatnonzero(ok)[::97]:
        T = dh_product(ARM, r.q[i], p)                       # independent numpy DH product
        assert np.linalg.norm(T[:3, 3] - D[i]) < 1e-9        # the shear point is on the cut point
        alpha = np.degrees(np.arccos(np.clip(T[:3, 2] @ l[i], -1, 1)))
        assert alpha == pytest.approx(r.alpha[i], abs=1e-6)
        assert abs(T[:3, 0] @ l[i]) < 1e-9                   # X5 perpendicular to the branch
    assert np.all((r.alpha[r.reachable] >= 30 - 1e-9) & (r.alpha[r.reachable] <= 150 + 1e-9))
    assert not np.any(r.reachable & ~ok)


def test_posture_is_the_best_slide_position(task):
    D, l = forms(task)
    idx = np.arange(0, len(D), 41)
    r = solve_posture(G, D[idx], l[idx], 0.953149, 0.63232, BAND, d1_step=2e-3, iterations=30)
    fine = np.linspace(0, 0.953149, 20001)
    brute = axis_cost(G, D[idx, None, :], l[idx, None, :], fine[None, :], 0.63232).min(axis=1)
    beta_brute = np.where(brute <= 1, np.degrees(np.arcsin(np.sqrt(1 - np.minimum(brute, 1) ** 2))), 0)
    assert np.all(r.beta >= beta_brute - 0.05)


def test_reach_map_matches_per_form_solutions_and_is_monotone(task):
    rm = reach_map(G, task["points"], task["directions"], 1.2, 1.0, BAND, 5e-3, 5e-3, 126 * 5e-3)
    D, l = forms(task)
    for j, k in [(60, 50), (190, 126), (240, 200)]:
        r = solve_posture(G, D, l, rm.d1[j], rm.d4[k], BAND, d1_step=5e-3, iterations=0)
        assert rm.v[j, k] == pytest.approx(r.reachable.mean(), abs=2.0 / len(D))
    assert np.all(np.diff(rm.v, axis=0) >= 0) and np.all(np.diff(rm.v, axis=1) >= 0)
    assert np.all(rm.v_cum <= rm.v + 1e-12)
    assert rm.v_d4_fixed == pytest.approx(rm.v[:, 126], abs=1e-12)
    d = optimise_lengths(rm, 0.5)
    assert d.v >= d.v_target - 1e-12
    d1, d4 = pareto_front(rm, d.v_target)
    assert np.all(d1 + d4 >= d.d1max + d.d4max - 1e-9)


def test_same_seed_same_results(section):
    a, b = task_space_study(section, 5), task_space_study(section, 5)
    assert all(np.array_equal(a[k], b[k]) for k in a)
    assert not np.array_equal(a["points"], task_space_study(section, 6)["points"])
    m1 = reach_map(G, a["points"][:3], a["directions"], 1.2, 1.0, BAND, 1e-2, 1e-2, 0.6)
    m2 = reach_map(G, b["points"][:3], b["directions"], 1.2, 1.0, BAND, 1e-2, 1e-2, 0.6)
    assert np.array_equal(m1.v, m2.v) and np.array_equal(m1.d1_opt, m2.d1_opt)


@pytest.mark.parametrize("patch, field", [
    ({"task_space": {"height_above_ground_mm": [800, 900]}}, "task_space.height_above_ground_mm"),
    ({"posture": {"alpha_band_deg": [150, 30]}}, "posture.alpha_band_deg"),
    ({"paper": {"d1max_mm": 5000}}, "paper.d1max_mm"),
    ({"task_space": {"stem_band_mm": 460}}, "task_space.stem_band_mm"),
    ({"sensitivity": {"variants": {"low": {"height_above_ground_mm": [500, 900]}}}},
     "sensitivity.variants.low.height_above_ground_mm"),
    ({"sensitivity": {"variants": {"wide": {"azimuth_deg": [0, 400]}}}}, "sensitivity.variants.wide.azimuth_deg"),
    ({"sensitivity": {"variants": {"few": {"n_points": 5}}}}, "sensitivity.variants.few.n_points"),
    ({"sensitivity": {"variants": {}}}, "sensitivity.variants"),
    ({"casadi": {"nlp_points": 3, "ipopt_points": 5}}, "casadi.ipopt_points"),
])
def test_bad_settings_name_the_field(section, patch, field):
    c = copy.deepcopy(section)
    for key, sub in patch.items():
        c[key].update(sub)
    with pytest.raises(ValueError, match=rf"tomato_prune\.{field}"):
        study_settings(c)


@pytest.mark.parametrize("patch, field", [
    ({"task_space": {"n_points": 0}}, "tomato_prune.task_space.n_points"),
    ({"posture": {"d1_step_mm": 0.0}}, "tomato_prune.posture.d1_step_mm"),
    ({"arm": "apple7"}, "tomato_prune.arm"),
    ({"casadi": {"n_cold_starts": 0}}, "tomato_prune.casadi.n_cold_starts"),
    ({"casadi": {"minimax_weights": [1.0, -1.0]}}, "tomato_prune.casadi.minimax_weights[1]"),  # list items as [i]
    ({"casadi": {"method": "newton"}}, "tomato_prune.casadi.method"),
    ({"casadi": {"ipopt_points": -1}}, "tomato_prune.casadi.ipopt_points"),
    ({"sensitivity": {"variants": {"x": {"row_gap_mm": 3}}}}, "tomato_prune.sensitivity.variants.x.row_gap_mm"),
])
def test_bad_config_is_refused_by_the_schema(patch, field):
    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    for key, sub in patch.items():
        if isinstance(sub, dict):
            cfg["tomato_prune"][key].update(sub)
        else:
            cfg["tomato_prune"][key] = sub
    with pytest.raises(ConfigError, match=rf"my.yaml.*field '{re.escape(field)}'"):
        check_config(cfg, ["my.yaml"])


def test_other_arm_structures_are_refused():
    with pytest.raises(ValueError, match="PRRPR structure"):
        prrpr_geometry(load_arm("apple6"))


def test_sensitivity_rows_are_the_study_under_each_reading(section):
    """The default row is the default task space's map; a reading changes only what it names."""
    from pipeline.tomato_prune.reachability import share_at
    from pipeline.tomato_prune.study import sensitivity_study

    c = copy.deepcopy(section)
    c["sensitivity"].update({"n_points": 3, "d1_step_mm": 10.0, "d4_step_mm": 10.0, "paper_solver_forms": 2,
                             "variants": {"default": {}, "base_1200": {"base_height_mm": 1200}}})
    rows = sensitivity_study(c, seed=3)
    assert [r["reading"] for r in rows] == ["default", "base_1200"]
    s = study_settings(c)
    t = s.sensitivity.variants["default"]
    assert t.z == s.task.z and t.n_points == 3
    assert s.sensitivity.variants["base_1200"].z == pytest.approx((0.43, 0.68))
    task = task_space_study({**c, "task_space": {**c["task_space"], "n_points": 3}}, seed=3)
    rm = reach_map(G, task["points"], task["directions"], 1.2, 1.0, BAND, 1e-2, 1e-2, 0.63232)
    assert rows[0]["v_paper_design"] == pytest.approx(share_at(rm, 0.953149, 0.63232)[0])
    assert 0 <= rows[1]["v_paper_solver_subsample"] <= 1 and rows[1]["n_subsample"] == 2


def test_paper_penalty_scalar_form_equals_the_vector_form():
    """The scalar penalty the paper's solver calls equals the NumPy-vector form to round-off,
    inside and outside every limit (each violation term switched on somewhere)."""
    from pipeline.tomato_prune.baseline import _penalised, penalised_vector as _penalised_vector

    g = prrpr_geometry(load_arm("prrpr"))
    rng = np.random.default_rng(5)
    worst, active = 0.0, 0
    for _ in range(3000):
        x = rng.uniform([-0.3, -4.0, -4.0], [1.6, 4.0, 4.0])
        D, l = rng.uniform([-1, 0, 0], [1, 1, 1.2]), rng.normal(size=3)
        l /= np.linalg.norm(l)
        a, b = _penalised(x, g, tuple(D), tuple(l), 0.95, 0.63, 1e3), _penalised_vector(x, g, D, l, 0.95, 0.63, 1e3)
        worst = max(worst, abs(a - b) / max(abs(b), 1.0))
        active += b > 10.0
    assert worst < 1e-14
    assert active > 100  # the limit terms were exercised, not only the angle


def test_grid_cost_shares_the_family_of_a_cut_point_and_equals_axis_cost(task):
    """The slide-grid cost computed once per distinct cut point equals the per-form cost bitwise."""
    from pipeline.tomato_prune.posture import d1_grid, grid_cost

    g = prrpr_geometry(load_arm("prrpr"))
    D, l = forms(task)
    D, l = D[:900], l[:900]                       # several cut points, 210 directions each
    grid = d1_grid(0.95, 0.01)
    a = grid_cost(g, D, l, grid, 0.63)
    b = axis_cost(g, D[:, None, :], l[:, None, :], grid[None, :], 0.63)
    assert a.shape == (900, grid.size) and np.array_equal(a, b)
    assert (a < 2.0).any() and (a == 2.0).any()   # feasible and infeasible postures both occur
