"""Self pairs that are structural at a design (MoveIt's allowed-collision rules: touching at the
home posture, or in collision in nearly every sampled posture) are left out at that design only,
the same by numpy and by the compiled batch, and said in the model; the arm file sets the test."""
import numpy as np
import pytest

from casadi_models.arm_files import ArmFileError, arm_from_data
from casadi_models.kinematics import build_kinematics
from pipeline.toolkit.collision import (BatchClearance, BatchSelfPairs, arm_robot_model, clearances, empty_scene,
                                        self_clearances, self_pair_candidates, structural_pairs_many)

HALF_PI = 1.5707963


def _arm(tmp_path, **collision):
    """An offset-wrist 6R arm (metres, radians) whose wrist offset is a design variable: at 60 mm two
    40 mm capsules around it (link3 and link5) overlap in every posture, at 200 mm they do not."""
    doc = {"name": "wristy", "description": "test arm", "source": "tests", "convention": "standard",
           "units": {"length": "m", "angle": "rad"}, "columns": ["type", "a", "alpha", "d", "theta", "lower", "upper"],
           "joints": [["R", 0, HALF_PI, 0.16, 0, -2.9, 2.9], ["R", 0.42, 0, 0, 0, -3.1, 0.0],
                      ["R", 0.39, 0, 0, 0, -2.7, 2.7], ["R", 0, HALF_PI, "wrist", 0, -3.1, 3.1],
                      ["R", 0, -HALF_PI, 0.10, 0, -3.1, 3.1], ["R", 0, 0, 0.09, 0, -3.1, 3.1]],
           "design_variables": {"wrist": {"value": 0.2, "lower": 0.05, "upper": 0.3}}}
    if collision:
        doc["collision"] = {"link_radius": 0.04, "end_effector": {"radius": 0.03}, **collision}
    return build_kinematics(arm_from_data(doc, tmp_path / "wristy.yaml"))


def _pair(model, a, b):
    names = model.body_names
    return next((i, j) for i, j in model.self_pairs if {names[i], names[j]} == {a, b})


def test_a_pair_structural_at_one_design_is_left_out_there_only(tmp_path):
    kin = _arm(tmp_path)
    short, long_ = np.array([0.06]), np.array([0.2])
    cand = self_pair_candidates(kin)
    k = cand.self_pairs.index(_pair(cand, "link3", "link5"))
    lo, hi = kin.arm.joint_limits()
    Q = np.random.default_rng(1).uniform(lo, hi, (400, kin.n))
    assert (self_clearances(cand, Q, short)[:, k] < 0).all()        # the capsule model collides everywhere
    at_short, at_long = arm_robot_model(kin, p=short), arm_robot_model(kin, p=long_)
    assert ("link3", "link5") in {(a, b) for a, b, _ in at_short.ignored}
    assert _pair(cand, "link3", "link5") not in at_short.self_pairs
    assert _pair(cand, "link3", "link5") in at_long.self_pairs and not at_long.ignored
    free = clearances(at_short, empty_scene(), Q, short)["min"] >= 0
    assert free.mean() > 0.3                                          # not every posture in collision any more


def test_the_compiled_batch_decides_as_numpy_for_many_designs(tmp_path):
    kin = _arm(tmp_path)
    cand = self_pair_candidates(kin)
    batch = BatchSelfPairs(cand)
    lo, hi = kin.arm.joint_limits()
    rng = np.random.default_rng(2)
    Q = rng.uniform(lo, hi, (200, kin.n))
    P = rng.uniform(0.05, 0.3, (200, 1))
    ref = np.stack([self_clearances(cand, q[None], p)[0] for q, p in zip(Q, P)])
    np.testing.assert_allclose(batch(Q, P), ref, atol=1e-12)
    designs = [np.array([w]) for w in (0.05, 0.06, 0.08, 0.12, 0.2, 0.3)]
    by_c, by_np = structural_pairs_many(cand, designs, batch), structural_pairs_many(cand, designs)
    for (m1, w1), (m2, w2) in zip(by_c, by_np):
        assert (m1 == m2).all() and w1 == w2
    assert not by_c[0][0].all() and by_c[-1][0].all()


def test_the_batch_clearance_checks_only_the_masked_pairs(tmp_path):
    kin = _arm(tmp_path)
    cand = self_pair_candidates(kin)
    batch = BatchClearance(cand, empty_scene())
    p = np.array([0.06])
    lo, hi = kin.arm.joint_limits()
    Q = np.random.default_rng(3).uniform(lo, hi, (300, kin.n))
    (mask, why), = structural_pairs_many(cand, [p])
    model = arm_robot_model(kin, p=p)
    _, own_all = batch(Q, p)
    _, own = batch(Q, p, mask=mask)
    np.testing.assert_allclose(own_all, clearances(cand, empty_scene(), Q, p)["self"], atol=1e-12)
    np.testing.assert_allclose(own, clearances(model, empty_scene(), Q, p)["self"], atol=1e-12)
    assert (own_all < 0).all() and (own >= 0).any()
    _, none = batch(Q, p, mask=np.zeros_like(mask))
    assert np.isinf(none).all()


def test_the_arm_file_sets_the_test(tmp_path):
    p = np.array([0.06])
    off = arm_robot_model(_arm(tmp_path, always_colliding={"samples": 0}), p=p)
    # with the sampled test off only the home rule is left; here it catches the pair as well
    assert all(why == "touching at the home posture" for _, _, why in off.ignored)
    strict = arm_robot_model(_arm(tmp_path, always_colliding={"fraction": 1.0, "samples": 64, "seed": 7}), p=p)
    assert ("link3", "link5") in {(a, b) for a, b, _ in strict.ignored}
    again = arm_robot_model(_arm(tmp_path, always_colliding={"fraction": 1.0, "samples": 64, "seed": 7}), p=p)
    assert again.ignored == strict.ignored and again.self_pairs == strict.self_pairs
    with pytest.raises(ArmFileError, match="always_colliding.seed"):
        _arm(tmp_path, always_colliding={"seed": -1})
