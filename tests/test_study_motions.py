"""Every study's arm reaches the FMU: the motions of tomato_prune, tomato_harvest and vine_prune,
their FMU check, same-seed determinism and config errors."""
import copy

import numpy as np
import pytest

from casadi_models import kinematics, load_arm
from pipeline.core.config import ROOT
from pipeline.workflow.precheck import load_config
from pipeline.fmu.build import build_fmu
from pipeline.fmu.servo.check import Tolerances, check_manifest
from pipeline.fmu.servo.codegen import generate_fk_c
from pipeline.fmu.servo.reference import REFERENCE_CASE
from pipeline.toolkit.sampling import rng_from
from pipeline.tomato_harvest import motions as th_motions
from pipeline.tomato_harvest.settings import section_with_defaults as tomato_section
from pipeline.tomato_harvest.settings import settings as tomato_settings
from pipeline.tomato_harvest.task_space import sample_task_space
from pipeline.tomato_prune import motions as tp_motions
from pipeline.tomato_prune.geometry import prrpr_geometry
from pipeline.tomato_prune.posture import solve_posture
from pipeline.tomato_prune.study import forms, task_space_study
from pipeline.toolkit.motion import motion_settings, write_manifest
from pipeline.toolkit.trajectory import joint_arrays
from pipeline.vine_prune import motions as vp_motions

CONFIG = load_config(ROOT / "config/config.yaml", ROOT / "config/smoke.yaml")
TOL = Tolerances(joint_rad=0.01, joint_m=0.005, tool_position_m=0.01, pick_position_m=0.002)
DESIGN = (0.953149, 0.63232)  # the paper's PRRPR design [m]


@pytest.fixture(scope="module")
def prune():
    section = copy.deepcopy(CONFIG["tomato_prune"])
    section["task_space"]["n_points"] = 3
    section["motions"].update(n_trajectories=2, branches_per_trajectory=2)
    task = task_space_study(section, seed=3)
    D, l = forms(task)
    r = solve_posture(prrpr_geometry(load_arm("prrpr")), D, l, *DESIGN, (np.radians(30), np.radians(150)),
                      d1_step=5e-3, iterations=20)
    return section, task, {"q": r.q, "reachable": r.reachable}


def _same(m1, m2):
    a, b = dict(m1), dict(m2)
    a.pop("runtime_s"), b.pop("runtime_s")
    return a == b


def test_prune_motions_are_seeded_and_cut_along_the_telescope(prune):
    section, task, posture = prune
    m1, t1 = tp_motions.motions_study(section, task, posture, DESIGN, seed=5)
    m2, t2 = tp_motions.motions_study(section, task, posture, DESIGN, seed=5)
    m3, _ = tp_motions.motions_study(section, task, posture, DESIGN, seed=6)
    assert _same(m1, m2) and all(t1[k].equals(t2[k]) for k in t1)
    assert m1["scene"]["branches"] != m3["scene"]["branches"]
    assert m1["design"] == {"d1max": DESIGN[0], "d4max": DESIGN[1]}
    assert m1["scene"]["max_cut_point_fk_error_m"] < 1e-9
    for e in m1["trajectories"]:
        assert len(e["events"]) == 2 and e["via_points"][0]["label"] == "H"
        v = {w["label"]: np.array(w["q"]) for w in e["via_points"]}
        for ev in e["events"]:
            cut, pre = v[ev["label"]], v["Pr" + ev["label"][1:]]
            # only the telescope moves between pre-approach and cut
            np.testing.assert_allclose(np.delete(cut - pre, 3), 0.0, atol=1e-12)
            assert 0 <= cut[3] - pre[3] <= section["motions"]["pre_approach_m"] + 1e-12
            assert pre[3] >= min(cut[3], tp_motions.D4_FLOOR)


def test_the_fmu_check_of_the_prrpr_pruning_motions_passes(prune, tmp_path):
    section, task, posture = prune
    manifest, tables = tp_motions.motions_study(section, task, posture, DESIGN, seed=5)
    path = tmp_path / "motions" / "manifest.json"
    write_manifest(path, manifest, tables)
    fk = tmp_path / "fk"
    generate_fk_c(fk)
    fmu = build_fmu("prrpr", tmp_path / "arm_servo_prrpr.fmu", REFERENCE_CASE.servo, fk_dir=fk)
    check, _ = check_manifest(path, {"prrpr": str(fmu)}, REFERENCE_CASE.servo, TOL, 0.01)
    assert check["study"] == "tomato_prune" and len(check["trajectories"]) == 2
    for r in check["trajectories"]:
        assert r["passed"], r["reason"]
        assert r["max_joint_error_m"] < TOL.joint_m and r["max_joint_error_rad"] < TOL.joint_rad
        assert r["max_pick_position_error_m"] < TOL.pick_position_m and len(r["picks"]) == 2
        assert r["peak_velocity_ratio"] <= 1.0
        # among the trajectory's branches: the co-simulated path keeps the margin
        assert r["clearance"]["first_contact_t_s"] is None and r["clearance"]["min_clearance_m"] >= 0
    col = manifest["scene"]["collision"]
    assert 0 < col["collision_free_forms"] <= col["reachable_forms"]
    print("tomato_prune collision", {k: v for k, v in col.items() if k != "planning"},
          {k: (v["planned"], len(v["failed"])) for k, v in col["planning"].items()})


def test_prune_motions_keep_their_limits(prune):
    section, task, posture = prune
    manifest, tables = tp_motions.motions_study(section, task, posture, DESIGN, seed=5)
    lim = motion_settings(section["motions"], "tomato_prune.motions").limits(load_arm("prrpr"))
    for df in tables.values():
        _, q, qd, qdd = joint_arrays(df)
        assert (np.abs(qd).max(axis=0) <= lim.margin * lim.qd_max + 1e-9).all()
        assert (np.abs(qdd).max(axis=0) <= lim.margin * lim.qdd_max + 1e-9).all()


def test_too_many_prune_trajectories_name_the_field(prune):
    section, task, posture = prune
    s = copy.deepcopy(section)
    s["motions"]["n_trajectories"] = int(posture["reachable"].sum()) + 1
    with pytest.raises(ValueError, match="tomato_prune.motions.n_trajectories"):
        tp_motions.motions_study(s, task, posture, DESIGN, seed=5)


def test_tomato_harvest_motions_pick_within_the_band_and_repeat():
    section = tomato_section({"task_space": {"n_models": 3}, "motions": {"n_bunches": 2, "picks_per_bunch": 2}})
    table = sample_task_space(tomato_settings(section).task, rng_from(7, "tomato_harvest", "task_space"))
    optimum = {"chosen": {"d1": 122.3, "d3": 363.3, "d5": 600.0, "d7": 287.0}}  # the paper's optimum [mm]
    m1, t1 = th_motions.motions_study(section, 7, table, optimum)
    m2, t2 = th_motions.motions_study(section, 7, table, optimum)
    assert _same(m1, m2) and all(t1[k].equals(t2[k]) for k in t1)
    assert m1["design"] == pytest.approx({"d1": 0.1223, "d3": 0.3633, "d5": 0.6, "d7": 0.287})
    sc = m1["scene"]
    assert sc["max_pick_point_error_m"] < 1e-6
    lo, hi = sc["pick_angle_tool_z_peduncle_deg_range"]
    assert 60 - 1e-3 <= lo <= hi <= 120 + 1e-3  # Eq. 15 band
    kin, p = kinematics("tomato7"), load_arm("tomato7").design_vector(m1["design"])
    for e in m1["trajectories"]:
        v = {w["label"]: np.array(w["q"]) for w in e["via_points"]}
        for ev in e["events"]:
            T, Tpre = kin.fk(v[ev["label"]], p), kin.fk(v["Pr" + ev["label"][1:]], p)
            # pre-approach: the same orientation, 5 cm back along the tool Z axis
            np.testing.assert_allclose(Tpre[:3, :3], T[:3, :3], atol=1e-4)
            np.testing.assert_allclose(T[:3, 3] - Tpre[:3, 3], 0.05 * T[:3, 2], atol=1e-4)
    # among the stem: each trajectory carries its bunch's main stem; where nothing failed to plan,
    # the timed reference path keeps the margin (checked at the table's samples)
    from pipeline.toolkit.collision import arm_robot_model, clearances, scene_from
    robot = arm_robot_model(kin)
    plans = {b["trajectory"]: b["planning"] for b in sc["bunches"] if b["trajectory"]}
    for e in m1["trajectories"]:
        assert [o["name"] for o in e["collision"]["obstacles"]] == ["main_stem"]
        Q = t1[e["name"]][[f"q{i + 1}" for i in range(kin.n)]].to_numpy()
        c = clearances(robot, scene_from(e["collision"]["obstacles"]), Q, p)["min"]
        if not plans[e["name"]]["failed"]:
            assert c.min() >= -1e-3, (e["name"], c.min())


def test_vine_waypoints_follow_the_path_and_stop_at_the_first_unsolved_segment():
    kin = kinematics("prubot7")
    lo, hi = kin.arm.joint_limits()
    mid = (lo + hi) / 2
    home, pre = mid, mid + 0.3 * (hi - mid)
    path = np.linspace(home, pre, 4)
    wps, done, why = vp_motions.side_waypoints(kin, home, {0: path}, 2, 0.1, seed=1)
    assert done == [0] and "cut-point 1" in why
    labels = [w.label for w in wps]
    assert labels == ["H", "S0.1", "S0.2", "Pr0", "C0", "Pr0"] and [w.event for w in wps] == [0, 0, 0, 0, 1, 0]
    np.testing.assert_allclose(wps[1].q, path[1])
    T_pre, T_cut = kin.fk(pre), kin.fk(wps[4].q)
    np.testing.assert_allclose(T_cut[:3, 3] - T_pre[:3, 3], 0.1 * T_pre[:3, 2], atol=1e-5)


def test_vine_motions_refuse_a_planner_that_did_not_run():
    section = copy.deepcopy(CONFIG["vine_prune"])
    section["motions"]["planner"] = "EST"
    planning = {"planners": ["RRTConnect", "KPIECE"]}
    with pytest.raises(ValueError, match=r"vine_prune.motions.planner.*RRTConnect"):
        vp_motions.motions_study(section, 0, planning, {"schema": "vine_prune/planning_paths/1", "paths": []})


def test_motion_settings_errors_name_the_field():
    c = copy.deepcopy(CONFIG["tomato_prune"]["motions"])
    c["dt_s"] = 1.0
    with pytest.raises(ValueError, match="tomato_prune.motions.dt_s"):
        motion_settings(c, "tomato_prune.motions")
    c = copy.deepcopy(CONFIG["tomato_prune"]["motions"])
    c["limits"]["revolute"]["velocity"] = float("nan")
    with pytest.raises(ValueError, match="limits.revolute.velocity"):
        motion_settings(c, "tomato_prune.motions")


def test_vine_shortcut_keeps_a_collision_free_subset_of_the_planned_path():
    from pipeline.vine_prune.planning import build_world, plan
    from pipeline.vine_prune.settings import section_with_defaults
    world = build_world(section_with_defaults({}))
    lo, hi = world.kin.arm.joint_limits()
    Q = np.random.default_rng(4).uniform(lo, hi, (400, 7))
    free = Q[world.free(Q)]
    c = {"resolution_rad": 0.05, "max_checks": 20000, "max_samples": 20000, "time_limit_s": 20}
    r = plan(world, "RRT", free[0], free[1], c, seed=11)
    assert r["success"] and len(r["Q"]) == r["waypoints"]
    P = np.asarray(r["Q"])
    S = vp_motions.shortcut(world, P, 0.05)
    np.testing.assert_array_equal(S[0], P[0]) and np.testing.assert_array_equal(S[-1], P[-1])
    rows = [int(np.flatnonzero((P == s).all(axis=1))[0]) for s in S]
    assert rows == sorted(rows)  # a subset of the planned waypoints, in order
    assert all(vp_motions.segment_free(world, a, b, 0.05) for a, b in zip(S[:-1], S[1:]))
    assert vp_motions.path_length(S) <= vp_motions.path_length(P) + 1e-12


def test_study_summaries_give_collision_free_shares_and_executed_clearances():
    """The tomato studies' summaries carry their motions' collision rows: the collision-free share
    and the smallest clearance of the segments as executed (a planned segment's path, else the
    straight one, also where planning failed)."""
    from pipeline.toolkit.planning import executed_clearance
    from pipeline.tomato_harvest.summary import motion_rows as harvest_rows
    from pipeline.tomato_prune.summary import motion_rows as prune_rows

    report = {"use": True, "segments": [
        {"straight_clearance_m": 0.02, "planned": False},
        {"straight_clearance_m": -0.05, "planned": True, "failed": False, "planned_clearance_m": 0.004},
        {"straight_clearance_m": 0.01, "planned": True, "failed": True}]}
    assert executed_clearance(report) == (0.004, 2, 3)
    harvest = {"scene": {"bunches": [{"picked_rows": [1, 2], "skipped_rows": [3], "planning": report},
                                     {"picked_rows": [4], "skipped_rows": [], "planning": report}]}}
    share, clear = harvest_rows(harvest)
    assert share.ours == pytest.approx(75.0) and share.unit == "%" and "3 of 4 peduncles" in share.note
    assert clear.ours == pytest.approx(0.004) and "6 segments" in clear.note and "4 of them planned" in clear.note
    prune = {"scene": {"collision": {"use": True, "reachable_forms": 200, "collision_free_forms": 150,
                                     "collision_free_share": 0.75, "planning": {"prune_0": report}}}}
    share, clear = prune_rows(prune)
    assert share.ours == pytest.approx(75.0) and clear.ours == pytest.approx(0.004)
    assert prune_rows({"scene": {"collision": {"use": False}}}) == [] and harvest_rows(None) == []
