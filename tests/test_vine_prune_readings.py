"""vine_prune readings (issue 13): the arm section as a view of prubot7, the Gosselin-Angeles
workspace mean that gives Eq. 15's printed digits, the twist and q4-zero readings."""
import numpy as np
import pytest
import yaml

from casadi_models import ArmFileError, build_kinematics, kinematics, load_arm, parse_arm
from casadi_models.views import parse_view
from pipeline.vine_prune import indices as ix
from pipeline.vine_prune.readings import section_arm, write_arm_variant
from pipeline.vine_prune.settings import section_with_defaults
from pipeline.vine_prune.study import elbow_wall_clearance

RNG = np.random.default_rng(13)
# Table 2 exactly as printed (joint 2's twist +90 deg, a4 = l3): the former prubot_arm4.yaml
TABLE2 = {"name": "table2", "convention": "standard", "units": {"length": "m", "angle": "deg"},
          "columns": ["type", "a", "alpha", "d", "theta", "lower", "upper"],
          "joints": [["R", 0, 90, 0.45, 0, -170, 170], ["R", 0, 90, 0, 0, -120, 120],
                     ["R", 0, -90, "l2", 0, -170, 170], ["R", "l3", 0, 0, 0, -120, 120]],
          "design_variables": {"l2": {"value": 0.7, "lower": 0.1, "upper": 1.3},
                               "l3": {"value": 0.7, "lower": 0.1, "upper": 1.3}}}


def test_section_view_point_is_the_wrist_centre_of_prubot7():
    k7, k4 = kinematics("prubot7"), kinematics("prubot_arm4")
    Q = RNG.uniform(*k7.arm.joint_limits(), (40, 7))
    Q4 = Q[:, :4].copy()
    Q4[:, 3] -= np.pi / 2  # Table 2's q4: zero at the 90-deg elbow
    np.testing.assert_allclose(k4.positions(Q4, [0.7, 0.7]), k7.frames(Q)[:, 5, :3, 3], atol=1e-12)


def test_view_gives_table2s_indices():
    g = ix.gauss_legendre_grid(*load_arm("prubot_arm4").joint_limits(), (1, 2, 3), 8, {"2": [0], "4": [-90, 90]})
    a = ix.global_indices(ix.Evaluator(kinematics("prubot_arm4")), g, (0.5, 0.9))
    b = ix.global_indices(ix.Evaluator(build_kinematics(parse_arm(TABLE2))), g, (0.5, 0.9))
    for k in a:
        assert a[k] == pytest.approx(b[k], rel=1e-12), k


def test_volume_element_is_l2_l3sq_cos_q3_cos_sq_q4():
    ev = ix.Evaluator(kinematics("prubot_arm4"))
    Q = RNG.uniform(*ev.kin.arm.joint_limits(), (100, 4))
    vol = ev.evaluate(Q, (0.6, 0.9))[2]
    np.testing.assert_allclose(np.abs(vol), 0.6 * 0.9**2 * np.abs(np.cos(Q[:, 2])) * np.cos(Q[:, 3]) ** 2, atol=1e-12)


def test_workspace_mean_gives_the_printed_eq15_digits():
    from decimal import Decimal

    from pipeline.vine_prune.symbolic import exact_digits
    ex = exact_digits(30)
    half = {k: (Decimal(v) / 2).quantize(Decimal("1e-15")) for k, v in ex["workspace_mean"].items()}
    assert (str(half["a"]), str(half["b"])) == ("0.216436574907681", "0.365860471299765")
    # the joint-box mean (the default) does not give them
    assert ex["paper"]["a"].startswith("0.23931378141")
    # quadrature of the CasADi Jacobian agrees with the closed form
    s = section_with_defaults({})
    lo, hi = load_arm("prubot_arm4").joint_limits()
    g = ix.gauss_legendre_grid(lo, hi, (1, 2, 3), 16, {"2": [0], "3": [-90, 90], "4": [-90, 90]})
    fit = ix.fit_eq15(ix.Evaluator(kinematics("prubot_arm4")), g, np.linspace(0.2, 1.2, 3), "w2_workspace")
    assert fit["a"] == pytest.approx(float(ex["workspace_mean"]["a"]), rel=1e-12)
    assert fit["b"] == pytest.approx(float(ex["workspace_mean"]["b"]), rel=1e-12)
    assert abs(fit["c_cross"]) < 1e-12
    assert s["indices"]["paper_a"] == 0.216436574907681


def test_q4_zero_reading_has_a_cross_term():
    s = section_with_defaults({})
    arm = section_arm(s, {"name": "straight", "q4_zero_shift_deg": 0})
    assert arm.joints[3].theta == pytest.approx(-np.pi / 2)
    lo, hi = arm.joint_limits()
    g = ix.gauss_legendre_grid(lo, hi, (1, 2, 3), 8, {"2": [0], "4": [0]})
    fit = ix.fit_eq15(ix.Evaluator(build_kinematics(arm)), g, np.linspace(0.2, 1.2, 3))
    assert fit["max_rel_residual"] < 1e-9 and fit["c_cross"] > 0.05  # Eq. 15 has no l2^3 l3^3 term


def test_twist_reading_puts_the_elbow_behind_the_wall(tmp_path):
    path = write_arm_variant("prubot7", {"name": "twist2_plus90", "joint2_twist_deg": 90}, tmp_path / "p.yaml")
    assert load_arm(path).joints[1].alpha == pytest.approx(np.pi / 2)
    assert elbow_wall_clearance("prubot7") == pytest.approx(0.10, abs=1e-9)
    assert elbow_wall_clearance(str(path)) == pytest.approx(0.45 - 0.7, abs=1e-9)


def test_bad_view_files_are_named(tmp_path):
    base = yaml.safe_load(open("casadi_models/arms/prubot_arm4.yaml"))
    for change, field in [({"joints": 9}, "joints"), ({"point": "elbow"}, "point"), ({"colour": 1}, "colour"),
                          ({"zero_shift_deg": {"7": 90}}, "zero_shift_deg.7")]:
        with pytest.raises(ArmFileError, match=field):
            parse_view({**base, **change}, tmp_path / "v.yaml", load_arm)


def test_bad_reading_is_named():
    from pipeline.core.config import ConfigError
    from pipeline.workflow.precheck import check_config
    cfg = yaml.safe_load(open("config/config.yaml"))
    cfg["vine_prune"]["readings"] = [{"name": "x", "joint2_twist_deg": 45}]
    with pytest.raises(ConfigError, match="joint2_twist_deg"):
        check_config(cfg)
