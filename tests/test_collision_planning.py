"""Done-when of collision-aware co-design: a wall between the base and a target. The straight
motion collides, the planned one does not, and the FMU check confirms both along the simulated
paths; a target reachable only by a colliding posture counts as kinematically reached but not
collision-free."""
from __future__ import annotations

import numpy as np
import pytest
import yaml

from casadi_models import kinematics
from casadi_models.ik import IKOptions
from pipeline.core.config import ROOT
from pipeline.fmu.build import build_fmu
from pipeline.fmu.servo.check import Tolerances, check_manifest
from pipeline.fmu.servo.figures import plot_clearance
from pipeline.fmu.servo.model import ServoSettings
from pipeline.toolkit.collision import arm_robot_model, clearances, scene_from, scene_obstacles
from pipeline.toolkit.collision_reach import collision_check, collision_free_many
from pipeline.toolkit.motion import Motion, Waypoint, build_manifest, limits_from_arm, segment_durations, write_manifest
from pipeline.toolkit.planning import PlanSettings, plan_path, segment_clearance
from pipeline.toolkit.tasks import evaluate_task, load_task, sample_task

FULL = yaml.safe_load((ROOT / "config/config.yaml").read_text())
ARM = "tomato7"
WALL = {"name": "wall", "kind": "box", "centre": [0.0, 0.42, 0.35], "half_extents": [0.5, 0.05, 0.35], "margin": 0.01}


@pytest.fixture(scope="module")
def world():
    kin = kinematics(ARM)
    robot = arm_robot_model(kin)
    scene = scene_from([WALL, {"name": "floor", "kind": "half_space", "normal": [0, 0, 1], "offset": -0.7}])
    return kin, robot, scene


def _pair(kin, robot, scene):
    """A free home posture in front of the wall and a free goal posture behind it whose straight
    joint-space segment enters the wall (seeded search over postures)."""
    lo, hi = kin.arm.joint_limits()
    rng = np.random.default_rng(3)
    Q = rng.uniform(lo, hi, (4000, kin.n))
    free = clearances(robot, scene, Q)["min"] >= 0
    X = kin.positions(Q)
    front = Q[free & (X[:, 1] < 0.25) & (X[:, 2] > 0.2)]
    behind = Q[free & (X[:, 1] > 0.55) & (X[:, 2] < 0.4) & (np.abs(X[:, 0]) < 0.3)]
    for a in front[:20]:
        for b in behind[:20]:
            if segment_clearance(robot, scene, a, b, None, 0.02)[0] < 0:
                return a, b
    raise AssertionError("no colliding straight pair found")


def _motion(kin, Q, name):
    lim = limits_from_arm(kin.arm, (FULL["fmu_check"]["limits"]["revolute"]["velocity"],
                                    FULL["fmu_check"]["limits"]["revolute"]["acceleration"]),
                          (FULL["fmu_check"]["limits"]["prismatic"]["velocity"],
                           FULL["fmu_check"]["limits"]["prismatic"]["acceleration"]), None, 0.8)
    way = tuple(Waypoint(f"W{k}", q) for k, q in enumerate(Q))
    return Motion(name, name, way, segment_durations(np.stack(Q), 1.0, 0.01, lim))


def test_wall_straight_collides_planned_does_not_fmu_confirms(world, tmp_path, fk_dir):
    kin, robot, scene = world
    a, b = _pair(kin, robot, scene)
    c_straight, _ = segment_clearance(robot, scene, a, b, None, 0.005)
    assert c_straight < 0
    vias, rows = plan_path(robot, scene, np.stack([a, b]), None, PlanSettings(resolution=0.02), seed=5)
    assert rows[0]["planned"] and not rows[0]["failed"] and len(vias[0]) >= 1, rows
    path = np.vstack([a, vias[0], b])
    dense = min(segment_clearance(robot, scene, path[k], path[k + 1], None, 0.002)[0] for k in range(len(path) - 1))
    assert dense >= -1e-3 and rows[0]["planned_clearance_m"] >= 0
    # time-parameterised by the limit-keeping timing, co-simulated through the servo FMU
    servo = ServoSettings.from_config({"servo": {"kp_per_s": 20.0, "kv_per_s": 80.0, "internal_step_s": 5e-4},
                                       "limits": FULL["fmu_check"]["limits"], "communication_step_s": 0.01})
    fmu = build_fmu(ARM, tmp_path / "arm_servo.fmu", servo, fk_dir=fk_dir)
    col = {"base_pose": np.eye(4).tolist(), "obstacles": scene_obstacles(scene), "self_collision": True}
    motions = [_motion(kin, [a, b], "straight"), _motion(kin, list(path), "planned")]
    manifest, tables = build_manifest("wall", ARM, {}, motions, 0.01, extra={"collision": col})
    write_manifest(tmp_path / "m" / "manifest.json", manifest, tables)
    check, sims = check_manifest(tmp_path / "m" / "manifest.json", {ARM: str(fmu)}, servo,
                                 Tolerances(0.01, 0.005, 0.01, 0.002), 0.01)
    straight, planned = check["trajectories"]
    plot_clearance(check, sims, manifest, tmp_path / "clearance.png")
    assert (tmp_path / "clearance.png").stat().st_size > 0
    assert not straight["passed"] and straight["clearance"]["first_contact_t_s"] is not None
    assert "enters obstacle" in straight["reason"] and straight["clearance"]["first_contact_obstacle"] == "wall"
    assert planned["passed"], planned["reason"]
    assert planned["clearance"]["first_contact_t_s"] is None and planned["clearance"]["min_clearance_m"] >= 0


def test_planning_failure_is_reported_not_raised(world):
    kin, robot, scene = world
    a, b = _pair(kin, robot, scene)
    vias, rows = plan_path(robot, scene, np.stack([a, b]), None,
                           PlanSettings(resolution=0.02, max_checks=100, max_samples=100), seed=5)
    assert rows[0]["planned"] and rows[0]["failed"] and len(vias[0]) == 0


def _reached(tmp_path, task: dict):
    """(kinematics, sampled task, IK options, kinematic reach at the arm file's design) of a task mapping."""
    f = tmp_path / "task.yaml"
    f.write_text(yaml.safe_dump(task))
    st = sample_task(load_task(f), np.random.default_rng(0))
    kin = kinematics(ARM)
    opts = IKOptions(restarts=5)
    return kin, st, opts, evaluate_task(kin, st, None, 1, opts)


def test_target_reached_only_by_colliding_posture(tmp_path):
    """Two position targets: one 70 mm deep inside a block (a fruit in a dense canopy: tomato7's
    end effector body begins 50 mm behind the tool point, so every posture reaching it enters the
    block), one in free space. Both are kinematically reached; only the free one is
    collision-free, although the first gets further postures."""
    task = {"name": "wall_task", "source": "test", "units": {"length": "mm", "angle": "deg"}, "frame": "base",
            "target_sets": [{"name": "pts", "generator": {"kind": "explicit", "points": [[0, 680, 400], [0, 450, 700]]},
                             "target": {"kind": "position"}}],
            "obstacles": [{"name": "block", "kind": "box", "centre": [0, 710, 400], "size": [400, 200, 400]}]}
    kin, st, opts, r = _reached(tmp_path, task)
    check = collision_check(kin, st, tries=16)
    out = collision_free_many(check, kin, st, [r], [kin.arm.p0], 2, opts)[0]
    assert out.reachable.tolist() == [True, True]
    assert out.collision_free.tolist() == [False, True]
    assert out.clearance[0] < 0 <= out.clearance[1]
    assert out.reachability == 1.0 and out.collision_free_reachability == 0.5


def test_motion_targets_skip_a_colliding_pre_approach(tmp_path, monkeypatch):
    """A target whose own posture is free can have a pre-approach posture that collides (the
    motion through it would fail its FMU check): the motion's seeded pick skips it, says so, and
    keeps colliding ones only when too few others pass."""
    import pipeline.codesign.study as study
    task = {"name": "pre_task", "source": "test", "units": {"length": "mm", "angle": "deg"}, "frame": "base",
            "target_sets": [{"name": "pts", "generator": {"kind": "explicit",
                                                           "points": [[0, 450, 700], [100, 450, 650], [-100, 450, 650]]},
                             "target": {"kind": "position"}, "pre_approach": 50}],
            "obstacles": [{"name": "floor", "kind": "half_space", "normal": [0, 0, 1], "offset": -800}]}
    kin, st, opts, r = _reached(tmp_path, task)
    r = collision_free_many(collision_check(kin, st, tries=4), kin, st, [r], [kin.arm.p0], 2, opts)[0]
    assert r.collision_free.all()
    real = study.closest
    checked = []

    def closest(robot, scene, Q, p, self_collision, G=None, *a):   # target 1's pre-approach "collides"
        out = real(robot, scene, Q, p, self_collision, G, *a)
        checked.append(Q[0])
        if len(checked) and np.allclose(Q[0], pre[1]):
            out["clearance"] = np.array([-0.01])
        return out

    pre = {i: study._pre_approach(kin, st, r.q_free[i], i, kin.arm.p0, 5, opts) for i in range(3)}
    monkeypatch.setattr(study, "closest", closest)
    picks, notes = study.pick_targets(kin, st, r, kin.arm.p0, np.arange(3), 2, np.random.default_rng(1), 5, opts)
    assert 1 not in picks and len(picks) == 2 and "skipped" in notes[0]["note"] and "[1]" in notes[0]["note"]
    picks, notes = study.pick_targets(kin, st, r, kin.arm.p0, np.arange(3), 3, np.random.default_rng(1), 5, opts)
    assert sorted(picks.tolist()) == [0, 1, 2] and "colliding ones kept" in notes[-1]["note"]
