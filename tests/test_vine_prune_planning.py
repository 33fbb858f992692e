"""Collision model and native OMPL planning of the vine_prune planner comparison."""
import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pipeline.toolkit.collision import clearances, segment_distance
from pipeline.toolkit.ompl_native import PLANNERS, native_clearances
from pipeline.vine_prune.planning import build_world, plan
from pipeline.vine_prune.settings import section_with_defaults

BUDGET = {"resolution_rad": 0.05, "max_checks": 20000, "max_samples": 5000, "time_limit_s": 30}


@pytest.fixture(scope="module")
def world():
    return build_world(section_with_defaults({}))


def test_segment_distance_matches_dense_sampling():
    rng = np.random.default_rng(1)
    a1, b1, a2, b2 = rng.normal(size=(4, 300, 3))
    t = np.linspace(0, 1, 401)[:, None]
    P1, P2 = a1[:, None] + t * (b1 - a1)[:, None], a2[:, None] + t * (b2 - a2)[:, None]
    # every sample pair's distance, coordinate by coordinate (the same sums as a norm over the last
    # axis, without its 300 x 401 x 401 x 3 difference array: 0.4 instead of 5 CPU-s)
    brute = np.sqrt(sum((P1[:, :, None, k] - P2[:, None, :, k]) ** 2 for k in range(3)).min((1, 2)))
    d = segment_distance(a1, b1, a2, b2)
    assert np.all(d <= brute + 1e-12) and np.all(brute - d < 5e-3)
    # parallel segments
    assert segment_distance(np.zeros(3), np.array([1.0, 0, 0]), np.array([0.5, 1, 0]), np.array([2.0, 1, 0])) == pytest.approx(1.0)


def test_known_postures(world):
    # zero posture: the straight arm points through the vine head -> collision
    c = clearances(world.robot, world.scene, np.zeros((1, 7)))
    assert c["environment"][0] < 0
    # the Test 2 start (tool 0.5 m in front of the vine, 1.8 m high) is free
    from pipeline.vine_prune.planning import home_posture
    q = home_posture(world, np.array([0.0, 0.5, 1.8]), seed=1)
    assert world.free(q[None])[0]


def test_casadi_clearance_matches_numpy(world):
    lo, hi = world.kin.arm.joint_limits()
    Q = np.random.default_rng(2).uniform(lo, hi, (200, 7))
    c = clearances(world.robot, world.scene, Q)
    e = np.array([[float(v) for v in world.clearance(q)] for q in Q])
    np.testing.assert_allclose(e[:, 0], c["environment"], atol=1e-12)
    np.testing.assert_allclose(e[:, 1], c["self"], atol=1e-12)
    assert 0.05 < world.free(Q).mean() < 0.95


def test_self_collision_detected(world):
    # forearm folded back along the upper arm: joint 4 at its limit brings the tool to the base link
    lo, hi = world.kin.arm.joint_limits()
    Q = np.random.default_rng(3).uniform(lo, hi, (4000, 7))
    own = clearances(world.robot, world.scene, Q)["self"]
    assert (own < 0).any() and (own > 0).any()


@pytest.fixture(scope="module")
def free_and_bad(world):
    lo, hi = world.kin.arm.joint_limits()
    Q = np.random.default_rng(4).uniform(lo, hi, (400, 7))
    ok = world.free(Q)
    return Q[ok], Q[~ok]


def test_native_clearance_matches_numpy(world):
    lo, hi = world.kin.arm.joint_limits()
    Q = np.random.default_rng(5).uniform(lo, hi, (3000, 7))
    env, own = native_clearances(world.native(), Q)
    c = clearances(world.robot, world.scene, Q)
    np.testing.assert_allclose(env, c["environment"], atol=1e-12)
    np.testing.assert_allclose(own, c["self"], atol=1e-12)
    assert 0.05 < (env >= 0).mean() < 0.95


def _segments_free(world, Q, step):
    """Every straight joint-space segment of the path, sampled at ``step`` rad, is free."""
    pts = [a + t * (b - a) for a, b in zip(Q[:-1], Q[1:])
           for t in np.linspace(0, 1, max(2, int(np.ceil(np.linalg.norm(b - a) / step)) + 1))]
    return bool(world.free(np.array(pts)).all())


@pytest.mark.parametrize("planner", list(PLANNERS))
def test_each_planner_solves_an_easy_query_and_fails_an_impossible_one(world, free_and_bad, planner):
    free, bad = free_and_bad
    # easy: two free postures a short collision-free straight line apart
    q0 = free[0]
    q1 = next(q for q in free[1:] if _segments_free(world, np.array([q0, q]), 0.02))
    r = plan(world, planner, q0, q1, BUDGET, seed=11)
    assert r["success"] and r["terminated_by"] == "solution" and r["checks"] <= BUDGET["max_checks"]
    Q = r["Q"]
    np.testing.assert_allclose(Q[0], q0, atol=1e-12)
    np.testing.assert_allclose(Q[-1], q1, atol=1e-12)
    assert world.free(Q).all() and r["path_length_rad"] >= np.linalg.norm(q1 - q0) - 1e-9
    # a goal posture in collision is refused before any search
    r = plan(world, planner, q0, bad[0], BUDGET, seed=11)
    assert not r["success"] and r["terminated_by"] == "invalid start or goal" and r["checks"] <= 2


@pytest.fixture(scope="module")
def blocked(world, free_and_bad):
    """An impossible query with valid ends: all joints but one pinned (bounds 1e-6 rad wide), and a
    band of colliding postures along the free joint between start and goal."""
    free, _ = free_and_bad
    lo, hi = world.kin.arm.joint_limits()
    for q in free:
        for k in range(7):
            t = np.linspace(lo[k], hi[k], 721)
            Q = np.repeat(q[None], len(t), 0)
            Q[:, k] = t
            ok = world.free(Q)
            i = int(np.searchsorted(t, q[k]))
            bad = np.flatnonzero(~ok[i:])
            if bad.size and ok[i + bad[0]:].any():
                j = i + bad[0] + int(np.flatnonzero(ok[i + bad[0]:])[0])
                if j - (i + bad[0]) >= 20:       # >= 20 grid steps of collision in between
                    a, b = q.copy(), q.copy()
                    b[k] = t[j + 1] if j + 1 < len(t) and ok[j + 1] else t[j]
                    lo_, hi_ = q - 1e-6, q + 1e-6
                    lo_[k], hi_[k] = lo[k], hi[k]
                    return a, b, lo_, hi_
    pytest.skip("no blocked joint found")


@pytest.mark.parametrize("planner", list(PLANNERS))
def test_each_planner_fails_an_impossible_query_within_its_budget(world, blocked, planner):
    from pipeline.toolkit.ompl_native import plan_native
    a, b, lo, hi = blocked
    small = {**BUDGET, "max_checks": 3000, "max_samples": 1000}
    r = plan_native(world.native(), planner, lo, hi, a, b, small, seed=11)
    assert not r["success"] and len(r["Q"]) == 0
    assert r["terminated_by"] in ("checks", "samples", "no solution"), r["terminated_by"]
    assert r["checks"] <= small["max_checks"] + 200 and r["samples"] <= small["max_samples"] + 10


def test_same_seed_same_path_other_seed_other_path(world, free_and_bad):
    free, _ = free_and_bad
    solved = 0
    for p in ("RRT", "LazyRRT", "KPIECE", "SBL"):
        a, b, c = (plan(world, p, free[0], free[2], BUDGET, seed=s) for s in (7, 7, 8))
        assert np.array_equal(a["Q"], b["Q"]) and a["success"] == b["success"]
        assert (a["checks"], a["samples"], a["vertices"]) == (b["checks"], b["samples"], b["vertices"])
        assert (a["checks"], a["samples"]) != (c["checks"], c["samples"])
        solved += a["success"]
    assert solved >= 3


def test_python_callback_baseline_runs(world, free_and_bad):
    from pipeline.vine_prune.ompl_python import available_planners, plan_python
    free, bad = free_and_bad
    lo, hi = world.kin.arm.joint_limits()
    r = plan_python(world.clearance, True, "RRTConnect", lo, hi, free[0], free[1], BUDGET, seed=3)
    assert r["success"] and r["checks"] <= BUDGET["max_checks"] and world.free(r["Q"]).all()
    av = available_planners(list(PLANNERS))
    assert av["RRT"] and av["KPIECE"]


SCRIPT = """
import json
from pipeline.vine_prune.settings import section_with_defaults
from pipeline.vine_prune.planning import planning_study
from pipeline.vine_prune.summary import planning_headline
s = section_with_defaults({"planning": {"max_checks": 3000, "max_samples": 1000, "time_limit_s": 60,
    "test1_runs": 1, "cut_points": {"left": {"trunk": 1, "head": 1, "cane": 0}, "right": {"trunk": 0, "head": 0, "cane": 1}}}})
res, table, rows, paths = planning_study(s, 5)
print(json.dumps({"headline": [h.as_dict() for h in planning_headline(res)], "details": res, "paths": paths}))
"""


def _compare_module():
    path = Path(__file__).parent / "fake_cluster" / "compare.py"
    spec = importlib.util.spec_from_file_location("fake_cluster_compare", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_two_runs_differ_only_in_timings():
    """Two processes with different OpenMP thread counts: same paths, and a summary identical
    apart from its timing fields (the rule tests/fake_cluster/compare.py applies)."""
    out = []
    for threads in ("1", "2"):
        env = {**os.environ, "OMP_NUM_THREADS": threads}
        p = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, check=True, env=env)
        out.append(json.loads(p.stdout.strip().splitlines()[-1]))
    a, b = out
    assert a["paths"] == b["paths"] and len(a["paths"]["paths"]) >= 8 * 4
    assert {r["planner"] for r in a["paths"]["paths"]} == set(PLANNERS)
    # the paths file's schema (read by the FMU check's time parameterisation)
    doc = a["paths"]
    assert doc["schema"] == "vine_prune/planning_paths/1" and doc["units"] == "rad" and len(doc["joints"]) == 7
    solved = [r for r in doc["paths"] if r["success"]]
    assert solved and all(np.allclose(r["waypoints_rad"][0], r["q_start_rad"]) and
                          np.allclose(r["waypoints_rad"][-1], r["q_goal_rad"]) for r in solved)
    assert all(r["waypoints_rad"] == [] for r in doc["paths"] if not r["success"])
    strip = _compare_module().strip
    assert strip(a["headline"]) == strip(b["headline"]) and strip(a["details"]) == strip(b["details"])
    # timing rows are in seconds (or ratios of two timings), and no quantity names a planner chosen by a time
    assert all(h["unit"] == "s" or "time ratio" in h["quantity"] for h in a["headline"] if "time" in h["quantity"])
    assert [h["quantity"] for h in a["headline"]] == [h["quantity"] for h in b["headline"]]


def test_bad_config_is_rejected():
    with pytest.raises(Exception, match="planners|max_checks"):
        section_with_defaults({"planning": {"max_checks": 10}})
    with pytest.raises(Exception, match="max_samples"):
        section_with_defaults({"planning": {"max_samples": 0}})
