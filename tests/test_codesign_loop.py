"""The co-design loop for a new user's arm (issue: design your own arm, for real): a 6-DOF
kinematics-only table-top arm (tests/fixtures/arms/strawberry6.yaml) and task files of targets
made by forward kinematics at the arm file's design (tests/fixtures/tasks/). Reach is trusted
both ways on every shipped arm the loop takes, the optimiser never loses to the start,
total_length counts strokes, a case reaching nothing ends in a summary."""
from __future__ import annotations

import copy
import json
import math
import re

import numpy as np
import pandas as pd
import pytest
import yaml

from casadi_models import kinematics
from casadi_models.arm_files import available_arms, load_arm
from pipeline.codesign.settings import case as case_settings
from pipeline.codesign.settings import section_with_defaults, torque_check_runs
from pipeline.codesign.study import evaluator, motion_study, optimise_study, task_study
from pipeline.codesign.summary import write_case_summary
from pipeline.core.config import ROOT, ConfigError
from pipeline.toolkit.objectives import total_length_mm
from pipeline.toolkit.optimisation import NSGA2Settings, dominates, run_nsga2
from pipeline.toolkit.reach import largest_reach
from pipeline.toolkit.tasks import load_task, sample_task

FIX = ROOT / "tests/fixtures"
ARM = str(FIX / "arms/strawberry6.yaml")
FK_TASK = str(FIX / "tasks/strawberry_fk.yaml")
FAR_TASK = str(FIX / "tasks/strawberry_far.yaml")
LIMITS = yaml.safe_load((ROOT / "config/config.yaml").read_text())["fmu_check"]["limits"]


def _case(**over) -> dict:
    c = {"name": "straw", "arm": ARM, "task": FK_TASK, "objectives": ["unreachability", "total_length"],
         "optimiser": {"pop_size": 8, "n_gen": 2}, "motion": {"n_targets": 2}}
    c.update(over)
    return section_with_defaults({"cases": [c]})["cases"][0]


def _fk_task(tmp_path, arm: str, n: int, seed: int, scale: float = 1.0):
    """A task of ``n`` position + tool-axis targets (roll free) by FK of random joints within the
    limits at the arm file's design; ``scale`` moves every position radially (beyond reach)."""
    kin = kinematics(arm)
    lo, hi = kin.arm.joint_limits()
    T = kin.fk(np.random.default_rng(seed).uniform(lo, hi, (n, kin.n)))
    df = pd.DataFrame(T[:, :3, 3] * scale, columns=["x", "y", "z"])
    df[["ax", "ay", "az"]] = T[:, :3, 2]
    df.to_csv(tmp_path / "fk.csv", index=False, float_format="%.15g")
    task = {"name": "fk", "source": "forward kinematics (test)", "units": {"length": "m", "angle": "deg"},
            "frame": "base", "target_sets": [{"name": "fk", "generator": {"kind": "table", "file": "fk.csv"},
                                              "target": {"kind": "cone", "angle": [0, 0]}}]}
    (tmp_path / "fk.yaml").write_text(yaml.safe_dump(task))
    return kin, str(tmp_path / "fk.yaml")


# --------------------------------------------------------------------------- fixtures are what they say
def test_fixture_tables_are_forward_kinematics_at_the_arm_files_design():
    kin = kinematics(ARM)
    df = pd.read_csv(FIX / "tasks/strawberry_fk.csv")
    q = df[[f"q{i + 1}" for i in range(6)]].to_numpy()
    lo, hi = kin.arm.joint_limits()
    assert len(df) == 200 and np.all((q >= lo) & (q <= hi))
    T = kin.fk(q)
    assert np.allclose(T[:, :3, 3] * 1e3, df[["x", "y", "z"]], atol=1e-6)
    assert np.allclose(T[:, :3, 2], df[["ax", "ay", "az"]], atol=1e-9)
    far = pd.read_csv(FIX / "tasks/strawberry_far.csv").to_numpy() * 1e-3
    r = np.linalg.norm(far, axis=1)
    lo_b, hi_b = kin.arm.design_bounds
    assert len(far) == 50 and r.min() >= 3.0 and r.max() <= 4.0
    assert r.min() > largest_reach(kin.arm, hi_b)  # beyond every design in bounds
    assert load_arm(ARM).dynamics is None


# --------------------------------------------------------------------------- reach, both ways
def _loop_arms() -> list[str]:
    """Every shipped arm file the loop takes (design variables), and the fixture arm."""
    return [a for a in available_arms() if load_arm(a).design_variables] + [ARM]


@pytest.mark.parametrize("arm", _loop_arms())
def test_default_settings_reach_fk_targets_and_nothing_beyond_reach(tmp_path, arm):
    """400 FK targets at the arm file's design (99.5 % allows 2 misses), and the same directions
    at 1.05 x the design's largest reach (0 %, every one proven unreachable, none escalated)."""
    kin, task = _fk_task(tmp_path, arm, 400, 3)
    case = case_settings(_case(arm=arm, task=task), 0)
    st, _ = task_study(case, 5)
    r = evaluator(case, kin, st, 5, threads=1)(kin.arm.p0)
    assert r.reachability >= 0.995, (arm, r.reachability, r.unsettled)
    assert r.starts[r.reachable & (r.starts == 0)].size > 0  # the first pass did most
    far_dir = tmp_path / "far"
    far_dir.mkdir()
    R = largest_reach(kin.arm, kin.arm.p0)
    T = st.T[:, :3, 3]
    _, far = _fk_task(far_dir, arm, 400, 3, scale=1.0)
    df = pd.read_csv(far_dir / "fk.csv")
    df[["x", "y", "z"]] = T / np.linalg.norm(T, axis=1, keepdims=True) * 1.05 * R
    df.to_csv(far_dir / "fk.csv", index=False)
    case_far = case_settings(_case(arm=arm, task=far), 0)
    rf = evaluator(case_far, kin, task_study(case_far, 5)[0], 5, threads=1)(kin.arm.p0)
    assert rf.reachability == 0.0 and rf.excluded.all() and rf.unsettled == 0 and rf.starts.sum() == 0


def test_escalation_touches_only_the_targets_the_first_pass_missed():
    kin = kinematics(ARM)
    flat = case_settings(_case(reach={"escalation": {"max_starts": 0}}), 0)
    full = case_settings(_case(), 0)
    st, _ = task_study(full, 9)
    a = evaluator(flat, kin, st, 9, threads=1)(kin.arm.p0)
    b = evaluator(full, kin, st, 9, threads=1)(kin.arm.p0)
    first = a.reachable
    assert a.starts is None and a.reachability < 1.0  # the issue: the first pass alone misses some
    assert b.reachability == 1.0 and b.unsettled == 0
    assert np.all(b.starts[first] == 0) and np.all(b.starts[~first] > 0)
    assert np.array_equal(a.q[first], b.q[first])
    assert b.starts.max() <= full.reach.escalation.max_starts


# --------------------------------------------------------------------------- the optimiser never loses to the start
def test_seeded_sampling_puts_the_given_designs_in_the_first_population():
    f = lambda d: ([float(np.sum((d - 0.15) ** 2)), float(d[0])], [])  # noqa: E731
    res = run_nsga2(f, ["a", "b"], [100, 100], [200, 200], ["s", "c"], ["min", "min"], NSGA2Settings(8, 2), 3,
                    initial_mm=np.array([[150.0, 150.0], [250.0, 120.0]]))
    first = res.evaluated[res.evaluated.generation == 1][["a_mm", "b_mm"]].to_numpy()
    assert len(first) == 8 and [150, 150] in first.tolist() and [200, 120] in first.tolist()  # clipped
    assert [150.0, 150.0] in res.front[["a_mm", "b_mm"]].to_numpy().tolist()  # its best sigma, kept


def test_chosen_design_is_never_dominated_by_the_arm_files_design():
    case = case_settings(_case(objectives=["unreachability", "total_length"], choice={"weights": [0.7, 0.3]},
                               reference_designs_mm={"short": {"upper": 200, "fore": 200, "tool": 100}}), 0)
    st, _ = task_study(case, 7)
    res, opt = optimise_study(case, 7, st, threads=1)
    s = opt["start"]
    assert s["seeded"] and s["initial_feasible"] and s["front_dominates_or_equals"]
    assert not s["chosen_dominated_by_initial"]
    assert opt["initial"]["reachability"] >= 0.995  # the arm file's own design reaches its FK targets
    senses = [o["sense"] for o in opt["objectives"].values()]
    for _, row in res.front.iterrows():
        assert not dominates(s["initial"], [row[n] for n in s["objectives"]], senses)
    first = res.evaluated[res.evaluated.generation == 1]
    assert np.isclose(first[["upper_mm", "fore_mm", "tool_mm"]].to_numpy(), [320, 280, 150]).all(axis=1).any()
    assert np.isclose(first[["upper_mm", "fore_mm", "tool_mm"]].to_numpy(), [200, 200, 100]).all(axis=1).any()
    assert opt["reach"]["designs"]["initial"]["unsettled"] == 0
    assert opt["reach"]["designs"]["initial"]["lower_bound"] is False


# --------------------------------------------------------------------------- lengths
def test_total_length_counts_prismatic_strokes():
    kin = kinematics(ARM)
    # lift stroke 800 - 200, waist offset 80, upper, fore, tool
    assert math.isclose(total_length_mm(kin, kin.arm.p0), 600 + 80 + 320 + 280 + 150)
    p = kin.arm.design_vector({"upper": 0.4})
    assert math.isclose(total_length_mm(kin, p) - total_length_mm(kin, kin.arm.p0), 80.0)
    prrpr = kinematics("prrpr")  # strokes set by design variables d1max, d4max
    base = total_length_mm(prrpr, prrpr.arm.p0)
    assert math.isclose(total_length_mm(prrpr, prrpr.arm.design_vector({"d1max": 0.5})) - base, 180.0)
    t7 = kinematics("tomato7")  # revolute only: Eq. 12's d1 + d3 + d5 + d7, as before
    assert math.isclose(total_length_mm(t7, t7.arm.p0), 341.5 + 394.0 + 366.0 + 400.3)


# --------------------------------------------------------------------------- kinematics-only arms
def test_kinematics_only_arm_runs_the_loop_and_skips_torques_with_the_reason(tmp_path):
    from pipeline.fmu.workflow import check_dynamics_arms

    c = _case()
    check_dynamics_arms([], [c], "mycrop.yaml")  # no torque asked for: not refused
    assert not torque_check_runs(c) and torque_check_runs({"arm": "tomato7"})
    case = case_settings(c, 0)
    st, task = task_study(case, 7)
    res, opt = optimise_study(case, 7, st, threads=1, limits=LIMITS)
    manifest, tables, motion = motion_study(case, 7, st, json.loads(json.dumps(opt)), LIMITS, threads=1)
    assert motion["n_targets"] == 2 and len(manifest["trajectories"]) == 1
    assert "no dynamics block" in motion["torque"]["skipped"] and ARM in motion["torque"]["skipped"]
    fmu = {"trajectories": [{"name": "straw", "passed": True, "reason": "ok"}], "runtime_s": 0.0}
    out = write_case_summary(tmp_path / "summary.json", case, "mycrop", 7, task, opt, motion, fmu)
    assert any("Joint torques skipped" in a for a in out["assumptions"])
    assert not any("torque" in h["quantity"] and "motion set" not in h["quantity"] for h in out["headline"]
                   if h["quantity"].startswith("peak joint torque"))
    start = next(h for h in out["headline"] if h["quantity"].startswith("arm file's design vs"))
    assert start["ours"] == 0


@pytest.mark.parametrize("over, field", [
    ({"objectives": ["unreachability", "peak_torque"]}, "cases[0].objectives"),
    ({"constraints": [{"name": "torque_feasible", "value": 1.0}]}, "cases[0].constraints[0].name"),
    ({"motion": {"n_targets": 2, "torque_limits": {"use": True}}}, "cases[0].motion.torque_limits.use"),
])
def test_kinematics_only_arm_refuses_torques_only_when_asked(over, field):
    from pipeline.fmu.workflow import check_dynamics_arms

    c = _case(**over)
    f = re.escape(field)
    with pytest.raises(ValueError, match=rf"config codesign\.{f}: .*kinematics-only"):
        case_settings(c, 0)
    with pytest.raises(ConfigError, match=rf"mycrop\.yaml\): field 'codesign\.{f}'.*strawberry6\.yaml"):
        check_dynamics_arms([], [c], "mycrop.yaml")


# --------------------------------------------------------------------------- every case ends in a summary
def test_case_reaching_nothing_ends_in_a_summary_with_the_reason(tmp_path):
    from pipeline.fmu.servo.check import read_manifest
    from pipeline.toolkit.motion import write_manifest
    from pipeline.toolkit.trajectory import write_trajectory

    case = case_settings(_case(name="far", task=FAR_TASK), 0)
    st, task = task_study(case, 7)
    res, opt = optimise_study(case, 7, st, threads=1, limits=LIMITS)
    assert opt["chosen"]["reachability"] == 0.0 and opt["reach"]["designs"]["chosen"]["unsettled"] == 0
    assert opt["reach"]["designs"]["chosen"]["excluded"] == 50 and opt["reach"]["designs"]["chosen"]["extra_starts"] == 0
    manifest, tables, motion = motion_study(case, 7, st, json.loads(json.dumps(opt)), LIMITS, threads=1)
    assert manifest["trajectories"] == [] and "reaches none of the 50 targets" in manifest["empty"]
    write_manifest(tmp_path / "trajectories/manifest.json", manifest, tables)
    write_trajectory(tables["far"], tmp_path / "trajectories/far.csv")
    assert read_manifest(tmp_path / "trajectories/manifest.json")["trajectories"] == []
    assert list(pd.read_csv(tmp_path / "trajectories/far.csv").columns)[:2] == ["t", "q1"]
    fmu = {"trajectories": [], "runtime_s": 0.0}  # the FMU check of an empty manifest
    out = write_case_summary(tmp_path / "summary.json", case, "mycrop", 7, task, opt, motion, fmu)
    assert any(a.startswith("no motion planned: the chosen design reaches none") for a in out["details"]["alerts"])
    reach = next(h for h in out["headline"] if h["quantity"] == "reachability of the chosen design")
    assert reach["ours"] == 0.0 and "every target settled" in reach["note"]
    assert json.loads((tmp_path / "summary.json").read_text())["details"]["alerts"] == out["details"]["alerts"]
    # its designed-arm card (rule design_card): the design at its home posture in one frame, saying
    # there is no motion (the card used to fail on the empty co-simulation)
    from types import SimpleNamespace

    from pipeline.arms.designs import build_card
    from pipeline.codesign.study import targets_table
    from pipeline.core.io import write_json

    write_json(opt, tmp_path / "optimum.json")
    targets_table(st).to_parquet(tmp_path / "targets.parquet")
    write_json({"trajectories": [], "design": None}, tmp_path / "checks.json")
    (tmp_path / "simulated.csv").write_text("trajectory,t,q1\n")
    inp = SimpleNamespace(design=tmp_path / "optimum.json", summary=tmp_path / "summary.json",
                          check=tmp_path / "checks.json", targets=tmp_path / "targets.parquet",
                          simulated=tmp_path / "simulated.csv")
    outs = SimpleNamespace(**{k: str(tmp_path / f"card_{k}.{x}") for k, x in
                              (("card", "json"), ("drawing", "png"), ("keyframes", "png"), ("view", "html"))})
    card = build_card({"kind": "codesign", "case": "far", "arm": ARM, "task": FAR_TASK}, inp, outs)
    assert card["motion"] == {"name": None, "duration_s": 0.0, "passed": None}
    assert "reaches none of its 50 targets" in (tmp_path / "card_view.html").read_text()
    assert all((tmp_path / f"card_{k}.png").stat().st_size > 0 for k in ("drawing", "keyframes"))


def test_task_file_fixtures_load():
    for f in (FK_TASK, FAR_TASK):
        st = sample_task(load_task(f), np.random.default_rng(0))
        assert len(st.T) in (200, 50)
    assert copy.deepcopy(_case())["arm"] == ARM


def test_table_approach_columns_all_or_none(tmp_path):
    pd.DataFrame({"x": [1.0], "y": [2.0], "z": [3.0], "ax": [1.0]}).to_csv(tmp_path / "t.csv", index=False)
    task = {"name": "t", "source": "test", "units": {"length": "mm", "angle": "deg"}, "frame": "base",
            "target_sets": [{"name": "s", "generator": {"kind": "table", "file": "t.csv"}, "target": {"kind": "position"}}]}
    (tmp_path / "t.yaml").write_text(yaml.safe_dump(task))
    # refused when the task file is loaded (before any job), naming the file, the field and the columns
    with pytest.raises(ValueError, match=r"t\.yaml: field 'target_sets\[0\]\.generator\.file': table .*t\.csv: "
                                         r"approach columns \['ax'\] without \['ay', 'az'\]; allowed: all of ax, ay, az or none"):
        load_task(tmp_path / "t.yaml")
