"""Batched evaluation of many designs: one engine call for the targets of many candidate
designs gives each design exactly what its own call gives (solve_ik with one design vector
per row, posture_free_many, evaluate_task_many, the tomato_harvest study's evaluate_designs),
and Evaluator.batch's chunks and warm starts."""
from __future__ import annotations

import numpy as np
import pytest

from casadi_models import kinematics
from casadi_models.ik import AxisFreeTarget, ConeTarget, IKOptions, PositionTarget, solve_ik, stream_states
from pipeline.codesign.settings import case as case_settings
from pipeline.codesign.settings import section_with_defaults
from pipeline.codesign.study import evaluator, task_study
from pipeline.core.config import ROOT
from pipeline.toolkit.reach import (DesignRun, Escalation, PostureFree, elbow_limit, posture_free, posture_free_many,
                                    spherical_wrist_filter)
from pipeline.toolkit.tasks import evaluate_task, evaluate_task_many

ARM = str(ROOT / "tests/fixtures/arms/strawberry6.yaml")
FK_TASK = str(ROOT / "tests/fixtures/tasks/strawberry_fk.yaml")


def _same(a, b) -> bool:
    return all(np.array_equal(x, y, equal_nan=True) for x, y in zip(a, b))


def _designs(kin, k: int, seed: int) -> list[np.ndarray]:
    lo, hi = kin.arm.design_bounds
    return [kin.arm.p0] + [np.random.default_rng(seed + i).uniform(lo, hi) for i in range(k - 1)]


def _targets(kin, p, n: int, seed: int) -> np.ndarray:
    lo, hi = kin.arm.joint_limits(p)
    return kin.fk(np.random.default_rng(seed).uniform(lo, hi, (n, kin.n)), p)


@pytest.mark.parametrize("kind", ["axis_free", "cone", "position"])
def test_one_design_per_row_equals_one_call_per_design(kind):
    kin = kinematics("tomato7")
    P = _designs(kin, 3, 1)
    Ts = [_targets(kin, P[(i + 1) % 3], 40, 10 + i) for i in range(3)]  # another design's: some unreachable
    make = {"axis_free": lambda T: AxisFreeTarget(T, (0, 1, 0), -0.3, 0.3),
            "cone": lambda T: ConeTarget(T[:, :3, 3], T[:, :3, 2], 0.0, 0.4),
            "position": lambda T: PositionTarget(T[:, :3, 3])}[kind]
    opts = IKOptions(restarts=4, max_iter=30, threads=2)
    alone = [solve_ik(kin, make(T), p=p, seed=11 + i, options=opts) for i, (T, p) in enumerate(zip(Ts, P))]
    rows = np.concatenate([np.broadcast_to(p, (40, len(p))) for p in P])
    together = solve_ik(kin, make(np.concatenate(Ts)), p=rows, seed=np.repeat([11, 12, 13], 40), options=opts,
                        keys=np.tile(np.arange(40), 3))
    for name in ("q", "success", "iterations", "starts", "free"):
        assert np.array_equal(np.concatenate([getattr(r, name) for r in alone]), getattr(together, name)), name
    assert 0 < together.success.mean() < 1 and together.starts.max() > 1  # solved, not solved, restarted


def test_keys_default_to_the_row_index_and_states_match_the_driver():
    kin = kinematics("tomato7")
    T = _targets(kin, kin.arm.p0, 30, 3)
    tgt = AxisFreeTarget(T, (0, 1, 0), -0.2, 0.2)
    a = solve_ik(kin, tgt, seed=5, options=IKOptions(restarts=3))
    b = solve_ik(kin, tgt, seed=5, options=IKOptions(restarts=3), keys=np.arange(30))
    c = solve_ik(kin, tgt, seed=5, options=IKOptions(restarts=3), keys=np.arange(30) + 1)
    assert np.array_equal(a.q, b.q) and not np.array_equal(a.q[~a.success | (a.starts > 1)],
                                                           c.q[~a.success | (a.starts > 1)])
    s = stream_states(5, np.array([0, 1]), 2)
    assert s[0] == (5 ^ 0xD1B54A32D192ED03) and s[1] == (5 ^ ((2 * 0xD1B54A32D192ED03) % 2**64))


def test_per_row_designs_refuse_wrong_shapes_keys_and_seeds():
    kin = kinematics("tomato7")
    T = _targets(kin, kin.arm.p0, 4, 3)
    with pytest.raises(ValueError, match=r"design vectors p: shape \(3, 4\), expected \(4, 4\)"):
        solve_ik(kin, T, p=np.tile(kin.arm.p0, (3, 1)))
    with pytest.raises(ValueError, match="IK keys"):
        solve_ik(kin, T, keys=np.array([0, 1, 2]))
    with pytest.raises(ValueError, match="IK seed"):
        solve_ik(kin, T, seed=np.array([1, 2, -3, 4]))
    with pytest.raises(ValueError, match="IK seed"):
        solve_ik(kin, T, seed=1.5)


def test_posture_free_many_equals_posture_free_for_every_design():
    """Prefilter, warm starts, early-exit hints, escalation with previous postures and given-up
    targets: every design of a batch gets, bit for bit, what its own call gives."""
    kin = kinematics("tomato7")
    P = _designs(kin, 4, 7)
    T = np.concatenate([_targets(kin, P[0], 60, 1), _targets(kin, P[1], 60, 2)])
    T = T @ np.diag([1.0, 1.0, 1.0, 1.0])
    spec = PostureFree((0.0, 1.0, 0.0), tuple(np.radians([0, 10, 30, 90])), np.radians(30) + 0.0,
                       IKOptions(restarts=2, max_iter=30, threads=2))
    esc = Escalation(max_starts=6, neighbours=2, first_round=2)
    first = posture_free(kin, T, P[0], spec, 3)
    rng = np.random.default_rng(0)
    runs = []
    for i, p in enumerate(P):
        pre = spherical_wrist_filter(*p, elbow_limit(kin, p, 4), exact=bool(i % 2))
        runs.append(DesignRun(p, pre, first.q if i else None, first.band if i >= 2 else None,
                              first.q if i == 1 else None, rng.random(len(T)) < 0.2 if i == 3 else None))
    alone = [posture_free(kin, T, r.p, spec, 3, r.prefilter, r.q0, r.hint, esc, r.q_prev, r.gave_up) for r in runs]
    together = posture_free_many(kin, T, runs, spec, 3, esc)
    for a, b in zip(alone, together):
        assert _same((a.phi, a.q, a.band, a.starts, a.excluded), (b.phi, b.q, b.band, b.starts, b.excluded))
    assert sum(int(a.starts.sum()) for a in alone) > 0  # the escalation ran
    assert len({round(a.reachability, 6) for a in alone}) > 1  # the designs differ


def test_evaluate_task_many_equals_evaluate_task_on_point_targets():
    """The strawberry fixture's cone targets (a point set with escalation)."""
    case = case_settings(section_with_defaults({"cases": [{
        "name": "straw", "arm": ARM, "task": FK_TASK, "objectives": ["unreachability", "total_length"],
        "optimiser": {"pop_size": 8, "n_gen": 2}, "motion": {"n_targets": 2}}]})["cases"][0], 0)
    kin = kinematics(case.arm)
    st, _ = task_study(case, 5)
    ev = evaluator(case, kin, st, 5, threads=2)
    P = _designs(kin, 3, 4)
    first = ev(P[0])
    runs = [DesignRun(P[0]), DesignRun(P[1], q0=first.q), DesignRun(P[2], q_prev=first.q, gave_up=~first.reachable)]
    opts = IKOptions(restarts=1, max_iter=30, threads=2)
    esc = Escalation(max_starts=4, neighbours=1, first_round=2)
    alone = [evaluate_task(kin, st, r.p, 9, opts, q0=r.q0, escalation=esc, q_prev=r.q_prev, gave_up=r.gave_up)
             for r in runs]
    together = evaluate_task_many(kin, st, runs, 9, opts, esc)
    for a, b in zip(alone, together):
        assert _same((a.phi, a.q, a.band, a.starts, a.excluded), (b.phi, b.q, b.band, b.starts, b.excluded))


def test_tomato_harvest_generation_batches_give_the_same_sigma():
    from pipeline.tomato_harvest.reachability import evaluate_design, evaluate_designs
    from pipeline.tomato_harvest.settings import settings
    from pipeline.workflow.precheck import load_config
    st = settings(load_config("config/config.yaml")["tomato_harvest"])
    kin = kinematics(st.arm)
    P = _designs(kin, 3, 2)
    T = np.concatenate([_targets(kin, p, 30, 5 + i) for i, p in enumerate(P)])
    alone = [evaluate_design(kin, T, p, st.picking, 4, 2) for p in P]
    together = evaluate_designs(kin, T, P, st.picking, 4, 2)
    assert all(_same((a.phi, a.q), (b.phi, b.q)) for a, b in zip(alone, together))


def test_evaluator_batch_chunks_double_and_warm_from_earlier_chunks():
    case = case_settings(section_with_defaults({"cases": [{
        "name": "straw", "arm": ARM, "task": FK_TASK, "objectives": ["unreachability", "total_length"],
        "reach": {"warm_start": True}, "optimiser": {"pop_size": 8, "n_gen": 2},
        "motion": {"n_targets": 2}}]})["cases"][0], 0)
    kin = kinematics(case.arm)
    st, _ = task_study(case, 5)
    ev = evaluator(case, kin, st, 5, threads=2)
    sizes, inner = [], ev.reach_many
    ev.reach_many = lambda ps, *a: (sizes.append(len(ps)), inner(ps, *a))[1]
    P = _designs(kin, 9, 8)
    out = ev.batch(P + [P[3]])  # a repeated design is evaluated once
    assert sizes == [1, 1, 2, 4, 1] and len(out) == 10 and out[3] is out[9]
    assert ev.batch(P[:2])[0] is out[0]  # cached: no new call
    assert sizes == [1, 1, 2, 4, 1]
    assert [ev(p) for p in P] == out[:9]
    batch_off = case_settings(section_with_defaults({"cases": [{
        "name": "straw", "arm": ARM, "task": FK_TASK, "objectives": ["unreachability", "total_length"],
        "reach": {"batch": False}, "optimiser": {"pop_size": 8, "n_gen": 2},
        "motion": {"n_targets": 2}}]})["cases"][0], 0)
    assert evaluator(batch_off, kin, st, 5).reach_many is None
