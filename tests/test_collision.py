"""The toolkit's collision geometry against coal (the maintained FCL fork, an independent
implementation): body-obstacle and body-body distances on random postures of every shipped
arm in a scene of capsules, spheres, boxes and half-spaces, equal to 1e-9 m."""
import math

import numpy as np
import pytest

from casadi_models import available_arms, kinematics
from pipeline.toolkit.reach import largest_reach
from pipeline.toolkit.collision import (BatchClearance, arm_robot_model, clearance_function, clearances,
                                        pair_clearances, scene_from, segment_box_distance, self_clearances)

coal = pytest.importorskip("coal")
TOL = 1e-9


def _rot(rng) -> np.ndarray:
    Q, R = np.linalg.qr(rng.normal(size=(3, 3)))
    Q = Q @ np.diag(np.sign(np.diag(R)))
    return Q if np.linalg.det(Q) > 0 else -Q


def _scene(rng, reach: float):
    """Obstacles spread over the arm's reach: 3 capsules, 2 spheres, 3 rotated boxes, 2 half-spaces."""
    u = lambda k=3: rng.uniform(-reach, reach, k)  # noqa: E731
    obs = [{"name": f"cap{k}", "kind": "capsule", "a": u(), "b": u(), "radius": rng.uniform(0.01, 0.1)} for k in range(3)]
    obs += [{"name": f"sph{k}", "kind": "sphere", "centre": u(), "radius": rng.uniform(0.02, 0.2)} for k in range(2)]
    obs += [{"name": f"box{k}", "kind": "box", "centre": u(), "rotation": _rot(rng),
             "half_extents": rng.uniform(0.02, 0.3, 3)} for k in range(3)]
    obs += [{"name": "ground", "kind": "half_space", "normal": [0.0, 0.0, 1.0], "offset": -1.5 * reach},
            {"name": "wall", "kind": "half_space", "normal": rng.normal(size=3), "offset": -1.2 * reach}]
    return obs


def _geometry(o: dict):
    """(coal shape, coal transform) of an obstacle mapping."""
    if o["kind"] == "capsule":
        return _capsule(np.asarray(o["a"]), np.asarray(o["b"]), o["radius"])
    if o["kind"] == "sphere":
        return coal.Sphere(o["radius"]), coal.Transform3s(np.eye(3), np.asarray(o["centre"], float))
    if o["kind"] == "box":
        return coal.Box(*(2 * np.asarray(o["half_extents"]))), coal.Transform3s(o["rotation"], np.asarray(o["centre"]))
    n = np.asarray(o["normal"], float)
    # ours: free side n . x >= c, so the solid is n . x < c; coal's half-space is the solid n . x < d
    nn = np.linalg.norm(n)
    return coal.Halfspace(n / nn, o["offset"] / nn), coal.Transform3s()


def _capsule(a: np.ndarray, b: np.ndarray, r: float):
    """A capsule a-b as coal's (centred, along z) shape and pose; a sphere when a = b."""
    d = b - a
    L = float(np.linalg.norm(d))
    if L < 1e-12:
        return coal.Sphere(r), coal.Transform3s(np.eye(3), (a + b) / 2)
    z = d / L
    x = np.cross(z, [1.0, 0, 0] if abs(z[0]) < 0.9 else [0, 1.0, 0])
    x /= np.linalg.norm(x)
    return coal.Capsule(r, L), coal.Transform3s(np.stack([x, np.cross(z, x), z], axis=1), (a + b) / 2)


def _distance(g1, g2) -> float:
    req, res = coal.DistanceRequest(), coal.DistanceResult()
    req.gjk_tolerance = 1e-13
    req.gjk_max_iterations = 1000
    return coal.distance(g1[0], g1[1], g2[0], g2[1], req, res)


@pytest.mark.parametrize("arm", available_arms())
def test_clearances_equal_coal(arm):
    kin = kinematics(arm)
    rng = np.random.default_rng(sum(map(ord, arm)))
    robot = arm_robot_model(kin)
    lo, hi = kin.arm.joint_limits()
    reach = min(largest_reach(kin.arm, kin.arm.p0), 2.0)
    obs = _scene(rng, reach)
    scene = scene_from(obs)
    assert scene.names == tuple(o["name"] for o in obs if o["kind"] == "capsule") + ("sph0", "sph1") \
        + ("ground", "wall") + ("box0", "box1", "box2")
    order = [o for k in ("capsule", "sphere", "half_space", "box") for o in obs if o["kind"] == k]
    Q = rng.uniform(lo, hi, (12, kin.n))
    E = pair_clearances(robot, scene, Q)
    S = self_clearances(robot, Q)
    a, b = robot.capsules(Q)
    checked = penetrating = 0
    for k in range(len(Q)):
        bodies = [_capsule(a[k, li], b[k, li], robot.radii[li]) for li in range(len(robot.radii))]
        for li, body in enumerate(bodies):
            for oi, o in enumerate(order):
                ref = _distance(body, _geometry(o))
                if ref > 1e-6:
                    assert E[k, li, oi] == pytest.approx(ref, abs=TOL), (arm, robot.body_names[li], o["name"])
                    checked += 1
                else:   # penetration: the sign agrees (the depth is a lower bound for boxes)
                    assert E[k, li, oi] <= TOL, (arm, robot.body_names[li], o["name"], ref)
                    penetrating += 1
        for pi, (i, j) in enumerate(robot.self_pairs):
            ref = _distance(bodies[i], bodies[j])
            if ref > 1e-6:
                assert S[k, pi] == pytest.approx(ref, abs=TOL)
                checked += 1
    assert checked > 100, (checked, penetrating)


@pytest.mark.parametrize("arm", ["tomato7", "panda", "prrpr"])
def test_casadi_and_generated_c_equal_numpy(arm):
    kin = kinematics(arm)
    rng = np.random.default_rng(5)
    robot = arm_robot_model(kin)
    reach = min(largest_reach(kin.arm, kin.arm.p0), 2.0)
    scene = scene_from(_scene(rng, reach))
    lo, hi = kin.arm.joint_limits()
    Q = rng.uniform(lo, hi, (300, kin.n))
    c = clearances(robot, scene, Q)
    f = clearance_function(robot, scene)
    e = np.array([[float(v) for v in f(q)] for q in Q])
    np.testing.assert_allclose(e[:, 0], c["environment"], atol=1e-12)
    np.testing.assert_allclose(e[:, 1], c["self"], atol=1e-12)
    batch = BatchClearance(robot, scene)
    env, own = batch(Q, None)
    np.testing.assert_allclose(env, c["environment"], atol=1e-12)
    np.testing.assert_allclose(own, c["self"], atol=1e-12)
    assert np.isfinite(c["min"]).all() and (c["environment"] < 0).any() and (c["environment"] > 0).any()


def test_segment_box_distance_matches_dense_sampling():
    rng = np.random.default_rng(4)
    a, b = rng.normal(size=(2, 400, 3))
    c, h = rng.normal(size=(400, 3)) * 0.3, rng.uniform(0.05, 0.5, (400, 3))
    R = np.stack([_rot(rng) for _ in range(400)])
    d = segment_box_distance(a, b, c, R, h)
    t = np.linspace(0, 1, 2001)[:, None, None]
    P = a + t * (b - a)
    L = np.einsum("nji,tnj->tni", R, P - c)
    dense = np.linalg.norm(np.maximum(np.abs(L) - h, 0), axis=-1).min(0)
    out = dense > 0
    assert np.all(d[out] <= dense[out] + 1e-12) and np.all(dense[out] - d[out] < 2e-3)
    assert np.all(d[~out] <= 0)
    assert math.isclose(float(segment_box_distance(np.array([2.0, 0, 0]), np.array([2.0, 1, 0]), np.zeros(3),
                                                   np.eye(3), np.ones(3))), 1.0)
