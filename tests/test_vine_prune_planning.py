"""Collision model and OMPL planning of the vine_prune planner comparison."""
import json
import subprocess
import sys

import numpy as np
import pytest

from pipeline.vine_prune.collision import clearances, segment_distance
from pipeline.vine_prune.planning import available_planners, build_world, plan
from pipeline.vine_prune.settings import section_with_defaults


@pytest.fixture(scope="module")
def world():
    return build_world(section_with_defaults({}))


def test_segment_distance_matches_dense_sampling():
    rng = np.random.default_rng(1)
    a1, b1, a2, b2 = rng.normal(size=(4, 300, 3))
    t = np.linspace(0, 1, 401)[:, None]
    P1, P2 = a1[:, None] + t * (b1 - a1)[:, None], a2[:, None] + t * (b2 - a2)[:, None]
    brute = np.linalg.norm(P1[:, :, None] - P2[:, None], axis=-1).min((1, 2))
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


def test_plan_solves_free_query_and_path_is_valid(world):
    from ompl import util as ou
    ou.setLogLevel(ou.LOG_ERROR)
    lo, hi = world.kin.arm.joint_limits()
    Q = np.random.default_rng(4).uniform(lo, hi, (400, 7))
    free = Q[world.free(Q)]
    c = {"resolution_rad": 0.05, "max_checks": 20000, "time_limit_s": 20}
    r = plan(world, "RRTConnect", free[0], free[1], c)
    assert r["success"] and r["checks"] <= 20000 and r["path_length_rad"] >= np.linalg.norm(free[1] - free[0]) - 1e-9
    # a goal in collision is never reached
    bad = Q[~world.free(Q)][0]
    r = plan(world, "RRT", free[0], bad, {**c, "max_checks": 500})
    assert not r["success"] and r["terminated_by"] in ("checks", "time")


def test_available_planners_reports_missing():
    av = available_planners(["RRT", "RRTConnect", "KPIECE", "LazyRRT"])
    assert av["RRT"] and av["RRTConnect"] and av["KPIECE"]
    assert isinstance(av["LazyRRT"], bool)


SCRIPT = """
import json
from pipeline.vine_prune.settings import section_with_defaults
from pipeline.vine_prune.planning import planning_study
s = section_with_defaults({"planning": {"planners": ["RRT", "KPIECE"], "max_checks": 1500, "time_limit_s": 60,
    "test1_runs": 1, "cut_points": {"left": {"trunk": 1, "head": 1, "cane": 0}}}})
res, table, rows = planning_study(s, 5)
print(json.dumps([[r["success"], r["checks"], r["path_length_rad"]] for r in rows]))
"""


def test_same_seed_same_pattern():
    runs = [subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, check=True).stdout
            for _ in range(2)]
    a, b = (json.loads(r.strip().splitlines()[-1]) for r in runs)
    assert a == b and len(a) >= 3


def test_bad_config_is_rejected():
    with pytest.raises(Exception, match="planners|max_checks"):
        section_with_defaults({"planning": {"max_checks": 10}})
