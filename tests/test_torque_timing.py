"""Torque limits in motion timing and in the co-design registry (issue #16 item 4).

The analytic time scaling against brute-force inverse dynamics after retiming, the friction
bisection, a gravity-infeasible motion refused, retimed motions never shorter than kinematic
ones, torque settings refused by the schema, and the torque objectives deterministic."""
from __future__ import annotations

import copy
import dataclasses
import json

import numpy as np
import pandas as pd
import pytest
import yaml

from casadi_models import kinematics, load_arm
from casadi_models.dynamics import build_dynamics
from pipeline.codesign.settings import case as case_settings
from pipeline.codesign.settings import section_with_defaults
from pipeline.codesign.study import evaluator, motion_study, optimise_study, task_study
from pipeline.core.config import ROOT, ConfigError
from pipeline.workflow.precheck import check_config
from pipeline.toolkit.motion import (Limits, TorqueInfeasible, TorqueSettings, limits_from_arm, motion_settings,
                                     segment_durations, torque_check, torque_durations, torque_report, torque_settings)
from pipeline.toolkit.trajectory import quintic, via_point_trajectory

FULL = yaml.safe_load((ROOT / "config/config.yaml").read_text())
ON = TorqueSettings(use=True, margin=0.8, which="peak", samples=101)


def _waypoints(arm, n: int, seed: int, scale: float = 0.6) -> np.ndarray:
    lo, hi = arm.joint_limits()
    mid, half = (lo + hi) / 2, (hi - lo) / 2
    return mid + scale * half * np.random.default_rng(seed).uniform(-1, 1, (n, arm.n))


def _peak_ratio(tt, Q: np.ndarray, T: np.ndarray) -> np.ndarray:
    """Brute force: the retimed quintics' inverse dynamics at the timing's samples, per segment."""
    u = np.linspace(0.0, 1.0, tt.samples)
    out = []
    for k, Tk in enumerate(T):
        q, qd, qdd = quintic(Q[k], Q[k + 1], Tk, u * Tk)
        out.append(np.max(np.abs(tt.dyn.inverse_dynamics(q, qd, qdd, tt.p)) / tt.limit))
    return np.array(out)


@pytest.mark.parametrize("name, which", [("tomato7", "peak"), ("apple6", "rated"), ("prrpr", "peak")])
def test_analytic_scaling_equals_brute_force_at_the_binding_sample(name, which):
    arm = load_arm(name)
    tt = torque_check(arm, dataclasses.replace(ON, which=which))
    Q = _waypoints(arm, 5, 3)
    T = torque_durations(Q, tt)
    assert np.all(T > 0)
    r = _peak_ratio(tt, Q, T)
    np.testing.assert_allclose(r, tt.margin, rtol=0, atol=1e-9)  # binding: exactly margin x limit
    assert np.all(_peak_ratio(tt, Q, 0.99 * T) > tt.margin)      # and no shorter duration keeps it


def test_design_parameters_change_the_torques():
    arm = load_arm("tomato7")
    Q = _waypoints(arm, 3, 5)
    lo, hi = arm.design_bounds
    a = torque_durations(Q, torque_check(arm, ON, lo))
    b = torque_durations(Q, torque_check(arm, ON, hi))
    assert np.all(b > a)  # longer links: heavier and longer lever arms, slower motions


def test_friction_bisection_keeps_the_limit_and_binds():
    arm = load_arm("tomato7")
    motors = tuple(dataclasses.replace(m, viscous=2.0, coulomb=1.0) for m in arm.dynamics.motors)
    farm = dataclasses.replace(arm, dynamics=dataclasses.replace(arm.dynamics, motors=motors))
    tt = torque_check(farm, ON, dyn=build_dynamics(farm, coriolis=False))
    assert tt.friction
    Q = _waypoints(arm, 4, 8)
    T = torque_durations(Q, tt)
    r = _peak_ratio(tt, Q, T)
    assert np.all(r <= tt.margin * (1 + 1e-9)) and np.all(r >= tt.margin * (1 - 1e-9))
    frictionless = torque_durations(Q, torque_check(arm, ON))
    assert not np.allclose(T, frictionless)  # friction counts (it adds torque speeding up, brakes slowing down)


def test_gravity_infeasible_motion_is_refused():
    arm = load_arm("tomato7")
    tt = torque_check(arm, ON)
    weak = dataclasses.replace(tt, limit=tt.limit * 0.02)
    Q = _waypoints(arm, 3, 1)
    with pytest.raises(TorqueInfeasible, match=r"joint \d needs .* at rest .* no duration keeps the torque limit"):
        torque_durations(Q, weak)
    with pytest.raises(TorqueInfeasible):
        segment_durations(Q, 0.5, 0.01, None, torque=weak)


def test_retimed_motion_is_never_shorter_than_the_kinematic_one():
    arm, kin = load_arm("tomato7"), kinematics("tomato7")
    lim = limits_from_arm(arm, (2.0, 8.0), (0.5, 2.0), 0.5, 0.9)
    tt = torque_check(arm, ON)
    longer = 0
    for seed in range(4):
        Q = _waypoints(arm, 4, seed)
        base = segment_durations(Q, 0.5, 0.01, lim, kin)
        # motors just strong enough to hold the arm along the path: the inertial torque binds
        u = np.linspace(0, 1, tt.samples)
        g = np.abs(tt.dyn.gravity(np.concatenate([quintic(Q[k], Q[k + 1], 1.0, u)[0] for k in range(3)]), tt.p))
        tight = dataclasses.replace(tt, limit=(1.2 * g.max(axis=0) + 0.05) / tt.margin)
        for t in (tt, tight):
            d = segment_durations(Q, 0.5, 0.01, lim, kin, torque=t)
            assert np.all(d >= base - 1e-12)
            np.testing.assert_allclose(d / 0.01, np.round(d / 0.01), atol=1e-9)  # whole dt steps
            longer += int(np.any(d > base + 1e-9))
            # the sampled table keeps the torque limit (within the sampling of the timing)
            rep = torque_report(via_point_trajectory(Q, d, 0.01), t)
            assert rep["peak_ratio"] <= t.margin * 1.01
    assert longer >= 4  # the tight motors do lengthen the motions


def test_torque_report_energy_of_a_static_motion_is_zero_and_peak_is_gravity():
    arm = load_arm("apple6")
    tt = torque_check(arm, ON)
    q = _waypoints(arm, 1, 2)[0]
    df = via_point_trajectory(np.stack([q, q]), [1.0], 0.01)
    rep = torque_report(df, tt)
    assert rep["energy_J"] == 0.0
    g = tt.dyn.gravity(q, tt.p)
    assert rep["peak_ratio"] == pytest.approx(float(np.max(np.abs(g) / tt.limit)), rel=1e-12)
    assert rep["payload_kg"] == pytest.approx(1.45)


# --------------------------------------------------------------------------- settings
@pytest.mark.parametrize("block, fieldname, allowed", [
    ({"use": True, "margin": 1.5}, "margin", "maximum"),
    ({"use": True, "margin": 0}, "margin", "minimum"),
    ({"use": True, "which": "max"}, "which", "peak"),
    ({"use": "yes"}, "use", "boolean"),
    ({"use": True, "samples": 2}, "samples", ">= 3"),
    ({"use": True, "torque": 1}, "torque", "known fields"),
])
def test_bad_torque_settings_are_refused_by_the_schema(block, fieldname, allowed):
    cfg = yaml.safe_load((ROOT / "config/config.yaml").read_text())
    cfg["tomato_prune"]["motions"]["torque_limits"] = copy.deepcopy(block)
    with pytest.raises(ConfigError) as info:
        check_config(cfg, ["my.yaml"])
    msg = str(info.value)
    path = f"tomato_prune.motions.torque_limits.{fieldname}"
    assert "my.yaml" in msg and f"field '{path}'" in msg, msg
    assert allowed.lower() in msg.lower(), msg


def test_torque_settings_checks_and_defaults():
    assert torque_settings(None, "x") == TorqueSettings()
    with pytest.raises(ValueError, match=r"config x\.margin: got 2; allowed"):
        torque_settings({"margin": 2}, "x")
    with pytest.raises(ValueError, match=r"config x\.which"):
        torque_settings({"which": "continuous"}, "x")
    c = copy.deepcopy(FULL["tomato_prune"]["motions"])
    c["torque_limits"] = {"use": True, "margin": 0.7, "which": "rated"}
    ms = motion_settings(c, "tomato_prune.motions")
    assert ms.torque == TorqueSettings(True, 0.7, "rated", 101)
    assert ms.torque_timing(load_arm("prrpr")).limit.tolist() == [300.0, 40.0, 40.0, 200.0, 10.0]


# --------------------------------------------------------------------------- registry
TINY_TASK = {
    "name": "tiny", "source": "test fixture", "units": {"length": "mm", "angle": "deg"}, "frame": "world",
    "mount": {"base_xyz": [0, 0, 500], "base_rpy": [0, 0, 0]},
    "target_sets": [{"name": "box", "generator": {"kind": "box", "x": [-150, 150], "y": [450, 600],
                                                  "z": [700, 1100], "n": 6},
                     "approach": [0, 1, 0], "target": {"kind": "cone", "angle": [0, 40]}}],
}


def _case(tmp_path, **over):
    p = tmp_path / "task.yaml"
    p.write_text(yaml.safe_dump(TINY_TASK))
    c = {"name": "tiny", "arm": "tomato7", "task": str(p), "reach": {"restarts": 1, "warm_start": True},
         "objectives": ["unreachability", "peak_torque", "energy"],
         "constraints": [{"name": "torque_feasible", "value": 1.0}],
         "optimiser": {"pop_size": 6, "n_gen": 2}, "motion": {"n_targets": 2, "torque_limits": {"use": True}}}
    c.update(over)
    return section_with_defaults({"cases": [c]})["cases"][0]


def test_torque_objectives_are_deterministic_and_same_seed_runs_identical(tmp_path):
    case = case_settings(_case(tmp_path), 0)
    lim = FULL["fmu_check"]["limits"]
    st, _ = task_study(case, 7)
    kin = kinematics("tomato7")
    p = kin.arm.p0
    a = evaluator(case, kin, st, 7, limits=lim).torques(p)
    b = evaluator(case, kin, st, 7, limits=lim).torques(p)
    assert a == b and a["n_motions"] == 2 and a["peak_torque"] > 0 and a["energy"] > 0
    runs = [optimise_study(case, 7, task_study(case, 7)[0], limits=lim) for _ in range(2)]
    pd.testing.assert_frame_equal(runs[0][0].evaluated, runs[1][0].evaluated)
    ev = runs[0][0].evaluated
    assert np.allclose(ev["g_torque_feasible"], ev["peak_torque"] - 1.0)
    opt = runs[0][1]
    manifest, tables, motion = motion_study(case, 7, st, json.loads(json.dumps(opt)), lim)
    tq = motion["torque"]
    assert tq["timing"] and tq["infeasible"] is None and 0 < tq["peak_ratio"] <= 0.8 * 1.01
    assert motion["duration_s"] >= motion["kinematic_duration_s"]


def test_torque_objectives_need_limits_and_a_reach_objective(tmp_path):
    case = case_settings(_case(tmp_path), 0)
    st, _ = task_study(case, 7)
    with pytest.raises(ValueError, match=r"need the joint limits"):
        optimise_study(case, 7, st)
    with pytest.raises(ValueError, match=r"objectives: got \['total_length', 'energy'\]; allowed: .*unreachability"):
        case_settings(_case(tmp_path, objectives=["total_length", "energy"], constraints=[]), 0)
    with pytest.raises(ValueError, match=r"constraints\[0\]\.value: got 0\.0"):
        case_settings(_case(tmp_path, constraints=[{"name": "torque_feasible", "value": 0}]), 0)


def test_motion_set_mirror_shortcut_equals_the_full_evaluation():
    """Without friction only the ways out are evaluated; the full set gives the same numbers."""
    from pipeline.toolkit.objectives import MotionSet
    from pipeline.toolkit.reach import Reach
    arm, kin = load_arm("tomato7"), kinematics("tomato7")
    K = 3
    r = Reach(phi=np.zeros(K), q=_waypoints(arm, K, 9), acceptable=np.pi)
    lim = limits_from_arm(arm, (2.0, 8.0), (0.5, 2.0), None, 0.8)
    ms = MotionSet(kin, np.arange(K), K, 1.0, 0.01, lim, ON)
    got = ms(arm.p0, r)
    Q = ms.waypoints(arm.p0, r)
    T = segment_durations(Q, 1.0, 0.01, lim)
    tt = torque_check(arm, ON)
    u = np.linspace(0, 1, ON.samples)
    peak, energy = 0.0, 0.0
    for k in range(len(T)):
        q, qd, qdd = quintic(Q[k], Q[k + 1], T[k], u * T[k])
        tau = tt.dyn.inverse_dynamics(q, qd, qdd, tt.p)
        peak = max(peak, float(np.max(np.abs(tau) / tt.limit)))
        energy += float(np.trapezoid(np.abs(tau * qd).sum(axis=1), u * T[k]))
    assert got["n_motions"] == K and got["duration_s"] == pytest.approx(T.sum())
    assert got["peak_torque"] == pytest.approx(peak, rel=1e-9)
    assert got["energy"] == pytest.approx(energy, rel=1e-9)
