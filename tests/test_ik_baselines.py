"""IK baselines (Peng et al.'s PSO, per-pose IPOPT, roboticstoolbox) and the benchmark writer."""
import json
import time

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from casadi_models.arm_files import available_arms
from casadi_models.ik import pose_errors
from casadi_models.kinematics import kinematics
from pipeline.ik.baselines import (PAPER_TABLE3, IpoptSolver, PSOOptions, pso_fitness, pso_single, reachable_targets,
                                   rpy, rtb_available, rtb_robot, run_benchmark, run_engine, solve_pso, solve_rtb,
                                   write_benchmark)
from pipeline.toolkit.sampling import rng_from


def test_rpy_matches_intrinsic_zyx_euler_angles():
    R = Rotation.random(50, random_state=3)
    np.testing.assert_allclose(rpy(R.as_matrix()), R.as_euler("ZYX"), atol=1e-12)


def test_pso_fitness_is_zero_at_the_target_and_positive_elsewhere():
    kin = kinematics("tomato7")
    T, Q = reachable_targets(kin, 3, seed=1)
    F = kin.fk(Q)
    assert np.allclose(pso_fitness(F, T[0, :3, 3], rpy(T[0, :3, :3]))[0], 0.0, atol=1e-12)
    assert (pso_fitness(F[1:], T[0, :3, 3], rpy(T[0, :3, :3])) > 1e-3).all()


def test_pso_is_seeded_within_limits_and_improves_with_iterations():
    kin = kinematics("tomato7")
    T, _ = reachable_targets(kin, 1, seed=2)
    lo, hi = kin.arm.joint_limits()
    runs = [pso_single(kin, T[0], kin.arm.p0, rng_from(0, "t"), PSOOptions(max_iter=m, stop_at_threshold=False))
            for m in (20, 80, 80)]
    (q20, f20, _), (q80, f80, it80), (q80b, f80b, _) = runs
    np.testing.assert_array_equal(q80, q80b)
    assert f80 == f80b and it80 == 80 and f80 <= f20
    assert (q80 >= lo).all() and (q80 <= hi).all()


def test_solve_pso_judges_success_by_true_errors():
    kin = kinematics("apple6")
    T, _ = reachable_targets(kin, 2, seed=3)
    res, fit = solve_pso(kin, T, options=PSOOptions(max_iter=30))
    pos, rot = pose_errors(kin, res.q, T)
    np.testing.assert_allclose(res.pos_err_mm, pos * 1e3)
    assert (res.success == ((pos <= 1e-5) & (rot <= 1e-5))).all() and fit.shape == (2,)


def test_ipopt_solves_reachable_poses():
    kin = kinematics("tomato7")
    T, _ = reachable_targets(kin, 5, seed=4)
    res = IpoptSolver(kin).solve(T)
    assert res.success.sum() >= 3
    lo, hi = kin.arm.joint_limits()
    assert (res.q >= lo - 1e-9).all() and (res.q <= hi + 1e-9).all()


@pytest.mark.skipif(not rtb_available(), reason="roboticstoolbox-python not installed")
@pytest.mark.parametrize("arm", available_arms())
def test_rtb_peer_has_our_kinematics(arm):
    kin = kinematics(arm)
    _, Q = reachable_targets(kin, 5, seed=5)
    robot = rtb_robot(kin)
    np.testing.assert_allclose(np.array([robot.fkine(q).A for q in Q]), kin.fk(Q), atol=1e-12)


@pytest.mark.skipif(not rtb_available(), reason="roboticstoolbox-python not installed")
def test_rtb_success_comes_from_our_residual():
    kin = kinematics("tomato7")
    T, _ = reachable_targets(kin, 10, seed=6)
    res, seconds = solve_rtb(kin, T)
    pos, rot = pose_errors(kin, res.q, T)
    assert (res.success == ((pos <= 1e-5) & (rot <= 1e-5))).all() and seconds > 0


def test_benchmark_writes_tables_and_summary(tmp_path):
    cfg = {"n_targets": 10, "pso_targets": 1, "ipopt_targets": 2, "rtb_targets": 3, "repeats": 1,
           "tol_pos_m": 1e-5, "tol_rot_rad": 1e-5, "max_iter": 40, "restarts": 100,
           "table3_poses": 1, "table3_iterations": [50, 200]}
    result = run_benchmark(["tomato7"], cfg, seed=1, log=lambda *a: None)
    paths = [tmp_path / f for f in ("b.csv", "b.json", "t3.csv", "summary.json")]
    write_benchmark(result, *paths, config_name="test", seed=1, runtime_s=1.0)
    summary = json.loads(paths[3].read_text())
    assert summary["study"] == "ik"
    rows = {h["quantity"]: h for h in summary["headline"]}
    t3 = rows["PSO time per IK solve, 200 iterations (tomato7, Table 3)"]
    assert t3["paper"] == PAPER_TABLE3[200][0] and t3["ours"] > 0
    eng = [r for r in result["rows"] if r["method"].startswith("engine")]
    assert all(r["success_rate"] == 1.0 for r in eng)
    assert [r["max_iterations"] for r in result["table3"]] == [50, 200]


def test_the_engine_job_s_rows_enter_the_benchmark_as_they_were_timed():
    """Rule ik_engine times the engine on every core, rule ik_benchmark the baselines and the
    engine's one-thread row on one: the all-cores row (through JSON, as between the jobs) is the
    benchmark's, ratios computed on it."""
    cfg = {"n_targets": 10, "pso_targets": 1, "ipopt_targets": 2, "rtb_targets": 0, "repeats": 1,
           "tol_pos_m": 1e-5, "tol_rot_rad": 1e-5, "max_iter": 40, "restarts": 100,
           "table3_poses": 1, "table3_iterations": [50]}
    engine = json.loads(json.dumps(run_engine(["tomato7"], cfg, seed=1, log=lambda *a: None)))
    result = run_benchmark(["tomato7"], cfg, seed=1, log=lambda *a: None, engine=engine)
    rows = [r for r in result["rows"] if r["method"].startswith("engine")]
    assert len(engine["rows"]["tomato7"]) == 1 and len(rows) == 2
    assert rows[0]["solves_per_s"] == engine["rows"]["tomato7"][0]["solves_per_s"]
    assert rows[-1]["threads"] == 1 and result["cores"] == engine["cores"]
    pso = next(r for r in result["rows"] if r["method"] == "PSO")
    assert rows[0]["ratio_vs_pso"] == pytest.approx(rows[0]["solves_per_s"] / pso["solves_per_s"])
    with pytest.raises(ValueError, match="engine timing is of arms"):
        run_benchmark(["apple6"], cfg, seed=1, log=lambda *a: None, engine=engine)


def test_wilson_interval_matches_scipy():
    from scipy.stats import binomtest

    from pipeline.ik.baselines import wilson_interval

    for k, n in [(0, 93), (65, 100), (993, 1000), (50, 50)]:
        ci = binomtest(k, n).proportion_ci(confidence_level=0.95, method="wilson")
        assert wilson_interval(k, n, 1.959963984540054) == pytest.approx((ci.low, ci.high), abs=1e-12)


def _stand_in(seed: int, spread: float):
    """A stand-in solve: its "time" is spent (lognormal, the given spread), its success is every third target."""
    times = iter(np.random.default_rng(seed).lognormal(-3, spread, 5000))

    def solve(k):
        end = time.perf_counter() + next(times) / 100
        while time.perf_counter() < end:
            pass
        return k % 3 == 0
    return solve


def test_baseline_sizing_runs_as_many_targets_as_the_intervals_need():
    from pipeline.ik.baselines import Sizing, needed_for_success, sized_run

    wide = Sizing(ratio_rel_halfwidth=0.5, success_halfwidth=0.4, pilot=20)
    out, secs, size = sized_run(_stand_in(2, 0.5), lambda o: np.array(o), 400, wide)
    assert size["n"] == len(out) == len(secs) == size["n_timed"] == 20 and size["needed"] <= 20  # the pilot is enough
    tight = Sizing(success_halfwidth=0.02, pilot=20)
    out, secs, size = sized_run(_stand_in(2, 0.5), lambda o: np.array(o), 400, tight)
    assert size["needed"] > 400 and size["n"] == 400 == len(out)                    # capped, and says so
    assert size["success_halfwidth"] > 0.02 and size["success_interval"][0] < 1 / 3 < size["success_interval"][1]
    # the Wilson half-width at p = 1/3 reaches 2 pp near n = 2130; a perfect record near n = 93
    assert 2000 < needed_for_success(17, 50, Sizing()) < 2300
    assert 85 < needed_for_success(50, 50, Sizing()) < 100


def test_the_counted_sample_does_not_depend_on_solve_times():
    """Timings vary with load; the counted targets (success rate) must not: a calm and a noisy
    machine count the same targets, and the noisy one only times more solves."""
    from pipeline.ik.baselines import Sizing, sized_run

    sz = Sizing(ratio_rel_halfwidth=0.05, success_halfwidth=0.1, pilot=20)
    calm = sized_run(_stand_in(3, 0.01), lambda o: np.array(o), 300, sz)
    noisy = sized_run(_stand_in(4, 1.5), lambda o: np.array(o), 300, sz)
    assert calm[0] == noisy[0] and calm[2]["n"] == noisy[2]["n"] and calm[2]["needed"] == noisy[2]["needed"]
    assert calm[2]["success_interval"] == noisy[2]["success_interval"]
    assert noisy[2]["n_timed"] > noisy[2]["n"] and len(noisy[1]) == noisy[2]["n_timed"]  # more solves timed only
