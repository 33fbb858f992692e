"""Study codesign and the toolkit's task files: schema errors, the loop end to end on a tiny
case (through the FMU), the tomato_harvest case equal to the study, same-seed determinism."""
from __future__ import annotations

import copy
import re
import json
import math

import numpy as np
import pandas as pd
import pytest
import yaml

from pipeline.codesign.settings import case as case_settings
from pipeline.codesign.settings import section_with_defaults
from pipeline.codesign.study import motion_study, optimise_study, read_targets, targets_table, task_study
from pipeline.core.config import ROOT, ConfigError
from pipeline.workflow.precheck import check_config
from pipeline.fmu.build import build_fmu
from pipeline.fmu.servo.check import Tolerances, check_manifest
from pipeline.fmu.servo.model import ServoSettings
from pipeline.toolkit.sampling import rng_from
from pipeline.tomato_harvest.settings import section_with_defaults as tomato_defaults
from pipeline.tomato_harvest.study import optimise_study as tomato_optimise
from pipeline.tomato_harvest.study import task_space_study
from pipeline.toolkit.stems import poses
from pipeline.toolkit.tasks import TaskFileError, in_keep_out, load_task, sample_task
from pipeline.toolkit.motion import write_manifest

FULL = yaml.safe_load((ROOT / "config/config.yaml").read_text())

TINY_TASK = {
    "name": "tiny", "source": "test fixture", "units": {"length": "mm", "angle": "deg"}, "frame": "world",
    "mount": {"base_xyz": [0, 0, 500], "base_rpy": [0, 0, 0]},
    "target_sets": [
        {"name": "box", "generator": {"kind": "box", "x": [-150, 150], "y": [450, 600], "z": [700, 1100], "n": 6},
         "approach": [0, 1, 0], "target": {"kind": "cone", "angle": [0, 40]}, "pre_approach": 60},
        {"name": "listed", "generator": {"kind": "explicit", "points": [[0, 550, 900], [100, 500, 1000]]},
         "target": {"kind": "position"}},
    ],
    "keep_out": [{"name": "wall", "kind": "box", "x": [-1000, 1000], "y": [900, 1000], "z": [0, 2000]}],
}


def _write(tmp_path, data, name="task.yaml"):
    p = tmp_path / name
    p.write_text(yaml.safe_dump(data))
    return p


def _case(tmp_path, **over):
    c = {"name": "tiny", "arm": "tomato7", "task": str(_write(tmp_path, TINY_TASK)),
         "objectives": ["unreachability", "total_length"], "reach": {"restarts": 1, "warm_start": True},
         "optimiser": {"pop_size": 6, "n_gen": 2}, "motion": {"n_targets": 2}}
    c.update(over)
    return section_with_defaults({"cases": [c]})["cases"][0]


# --------------------------------------------------------------------------- task files
@pytest.mark.parametrize("patch, field, allowed", [
    (lambda d: d["units"].update(length="inch"), "units.length", "one of"),
    (lambda d: d["target_sets"][0]["generator"].update(n=0), "target_sets[0].generator.n", ">= 1"),
    (lambda d: d["target_sets"][0]["generator"].update(x=[150, -150]), "target_sets[0].generator.x", "lower <= upper"),
    (lambda d: d["target_sets"][0]["target"].update(angle=[0, 200]), "target_sets[0].target.angle", "<= 180"),
    (lambda d: d["target_sets"][1]["target"].update(kind="axis_free", axis=[0, 1, 0], bounds=[-10, 30]),
     "target_sets[1].target.bounds", "symmetric"),
    (lambda d: d.pop("source"), "source", ""),
    (lambda d: d["target_sets"][0].update(colour="red"), "target_sets[0].colour", "known fields"),
    (lambda d: d.update(obstacles=[{"name": "s", "kind": "plant_stems", "set": "box", "radius": 5}]),
     "obstacles[0].set", "plant_row or stem_sectors"),
    (lambda d: d.update(obstacles=[{"name": "g", "kind": "half_space", "normal": [0, 0, 0], "offset": 0}]),
     "obstacles[0].normal", "non-zero"),
    (lambda d: d.update(obstacles=[{"name": "c", "kind": "cylinder", "radius": 5, "centre": [0, 0], "z": [0, 1],
                                    "a": [0, 0, 0], "b": [0, 0, 1]}]), "obstacles[0]", "not both"),
    (lambda d: d.update(obstacles=[{"name": "wall", "kind": "sphere", "centre": [0, 0, 0], "radius": 5}]),
     "keep_out", "unique names"),
    (lambda d: d.update(obstacles=[{"name": "b", "kind": "box", "centre": [0, 0, 0], "size": [1, 0, 1]}]),
     "obstacles[0].size[1]", "> 0"),
    (lambda d: d.update(obstacles=[{"name": "b", "kind": "sphere", "centre": [0, 0, 0], "radius": 5, "margin": -1}]),
     "obstacles[0].margin", ">= 0"),
])
def test_task_file_errors_name_file_field_and_range(tmp_path, patch, field, allowed):
    d = copy.deepcopy(TINY_TASK)
    patch(d)
    p = _write(tmp_path, d)
    with pytest.raises(TaskFileError) as e:
        load_task(p)
    msg = str(e.value)
    assert str(p) in msg and f"'{field}'" in msg and allowed in msg


def test_config_check_loads_task_files_up_front(tmp_path):
    bad = copy.deepcopy(TINY_TASK)
    bad["frame"] = "moon"
    cfg = copy.deepcopy(FULL)
    cfg["codesign"]["cases"][1]["task"] = str(_write(tmp_path, bad))
    with pytest.raises(ConfigError, match=r"codesign\.cases\[1\]\.task.*'frame'"):
        check_config(cfg)


def test_task_sampling_frames_units_and_keep_out(tmp_path):
    task = load_task(_write(tmp_path, TINY_TASK))
    a, b = (sample_task(task, rng_from(3, "t")) for _ in range(2))
    assert np.array_equal(a.T, b.T) and len(a.T) == 8
    X = a.T[:, :3, 3] + [0, 0, 0.5]  # world = base + mount
    assert np.all((X[:6] >= np.array([-0.15, 0.45, 0.7]) - 1e-12) & (X[:6] <= np.array([0.15, 0.6, 1.1]) + 1e-12))
    assert np.allclose(X[6], [0, 0.55, 0.9]) and np.allclose(a.T[:, :3, 2], [0, 1, 0])
    assert np.allclose(np.linalg.det(a.T[:, :3, :3]), 1.0)
    assert in_keep_out(task, np.array([[0, 0.95, 0.0], [0, 0, 0]])).tolist() == [0, -1]  # base frame points


def test_shipped_task_files_load():
    for f in sorted((ROOT / "config/tasks").glob("*.yaml")):
        t = load_task(f)
        assert t.source and t.sets


# --------------------------------------------------------------------------- the loop
@pytest.fixture(scope="module")
def tomato7_fmu(tmp_path_factory, fk_dir):
    d = tmp_path_factory.mktemp("fmu")
    fmu = FULL["fmu_check"]
    servo = ServoSettings.from_config({"servo": {"kp_per_s": 20.0, "kv_per_s": 80.0, "internal_step_s": 5e-4},
                                       "limits": fmu["limits"], "communication_step_s": 0.01})
    return build_fmu("tomato7", d / "arm_servo_tomato7.fmu", servo, fk_dir=fk_dir), servo


def test_tiny_case_end_to_end_through_the_fmu(tmp_path, tomato7_fmu):
    case = case_settings(_case(tmp_path), 0)
    st, task = task_study(case, 7)
    st = read_targets(targets_table(st), case)  # the parquet round trip of the workflow
    res, opt = optimise_study(case, 7, st)
    assert opt["n_evaluations"] == len(res.evaluated) and len(res.front) >= 1
    assert 0 <= opt["chosen"]["reachability"] <= 1 and opt["chosen"]["reachability"] > 0
    manifest, tables, motion = motion_study(case, 7, st, json.loads(json.dumps(opt)), FULL["fmu_check"]["limits"])
    assert motion["n_targets"] == 2 and len(manifest["trajectories"][0]["events"]) == 2
    write_manifest(tmp_path / "m" / "manifest.json", manifest, tables)
    fmu, servo = tomato7_fmu
    check, _ = check_manifest(tmp_path / "m" / "manifest.json", {"tomato7": str(fmu)}, servo,
                              Tolerances(0.01, 0.005, 0.01, 0.002), 0.01)
    tr = check["trajectories"][0]
    assert tr["status"] == "ok" and tr["passed"], tr["reason"]


def test_same_seed_same_case(tmp_path):
    c = _case(tmp_path)
    case = case_settings(c, 0)
    runs = []
    for _ in range(2):
        st, _ = task_study(case, 11)
        runs.append(optimise_study(case, 11, st)[0])
    pd.testing.assert_frame_equal(runs[0].evaluated, runs[1].evaluated)
    other = task_study(case, 12)[0]
    assert not np.array_equal(other.T, task_study(case, 11)[0].T)


def test_tomato_case_equals_the_tomato_harvest_study():
    """The same loop: the codesign case of config.yaml on a small size gives the study's front."""
    sec = tomato_defaults(copy.deepcopy(FULL["tomato_harvest"]))
    sec["task_space"]["n_models"] = 2
    sec["nsga2"].update(pop_size=6, n_gen=2)
    table, _ = task_space_study(sec, 7)
    study, s_opt = tomato_optimise(sec, 7, table)
    c = copy.deepcopy(next(c for c in FULL["codesign"]["cases"] if c["name"] == "tomato_harvest"))
    c["task_sizes"] = {"peduncles": {"n_models": 2}}
    c["optimiser"].update(pop_size=6, n_gen=2, beta=None, seed_designs=False)  # the study's random first population
    c["reach"]["warm_start"] = False  # the study's cold evaluation
    c["reach"]["escalation"] = {"max_starts": 0}  # and its first pass only
    case = case_settings(section_with_defaults({"cases": [c]})["cases"][0], 0)
    st, _ = task_study(case, 7)
    assert np.array_equal(st.T, poses(table))  # the same targets from the same stream
    res, opt = optimise_study(case, 7, st)
    a = res.front.rename(columns={"sigma": "sigma_deg", "total_length": "L_mm"})
    pd.testing.assert_frame_equal(a, study.front)
    for k in ("d1", "d3", "d5", "d7"):
        assert opt["chosen"][f"{k}_mm"] == s_opt["chosen"][k]
    assert opt["chosen"]["sigma"] == s_opt["chosen"]["sigma_deg"]
    ref = s_opt["reference_designs"]["paper_optimum"]
    assert opt["reference_designs"]["paper_optimum"]["sigma"] == ref["sigma_deg"]
    assert opt["reference_designs"]["paper_optimum"]["reachability"] == ref["reachability"]
    assert math.isclose(opt["initial"]["reachability"], s_opt["reference_designs"]["initial"]["reachability"])


def test_exact_wrist_filter_is_a_necessary_condition_and_tighter():
    from pipeline.toolkit.reach import spherical_wrist_filter
    rng = np.random.default_rng(4)
    T = np.tile(np.eye(4), (300, 1, 1))
    q, _ = np.linalg.qr(rng.standard_normal((300, 3, 3)))
    T[:, :3, :3] = q * np.sign(np.linalg.det(q))[:, None, None]
    T[:, :3, 3] = rng.uniform([-0.8, -0.8, -0.4], [0.8, 0.8, 1.4], (300, 3))
    d1, d3, d5, d7, el = 0.3, 0.4, 0.35, 0.29, math.radians(120)
    rmax, rmin = d3 + d5, math.sqrt(d3 * d3 + d5 * d5 + 2 * d3 * d5 * math.cos(el))
    for b in np.radians([0, 10, 30, 90]):
        exact = spherical_wrist_filter(d1, d3, d5, d7, el, exact=True)(T, b)
        sampled = spherical_wrist_filter(d1, d3, d5, d7, el)(T, b)
        eps = np.linspace(-b, b, 721)
        a = np.sin(eps)[None, :, None] * T[:, None, :3, 0] + np.cos(eps)[None, :, None] * T[:, None, :3, 2]
        r = np.linalg.norm(T[:, None, :3, 3] - [0, 0, d1] - d7 * a, axis=2)
        dense = np.any((r >= rmin) & (r <= rmax), axis=1)
        assert not np.any(dense & ~exact) and not np.any(exact & ~sampled) and 0 < exact.sum() < 300


@pytest.mark.parametrize("patch, field", [
    (lambda c: c["reach"].update(prefilter={"kind": "spherical_wrist", "shoulder": "d9", "upper": "d3", "fore": "d5",
                                            "tool": "d7", "elbow_joint": 4}), "cases[0].reach.prefilter.shoulder"),
    (lambda c: c.update(choice={"weights": [1.0]}), "cases[0].choice.weights"),
    (lambda c: c.update(reference_designs_mm={"x": {"l2": 100}}), "cases[0].reference_designs_mm.x"),
])
def test_case_errors_name_the_field(tmp_path, patch, field):
    c = _case(tmp_path)
    patch(c)
    with pytest.raises(ValueError, match=rf"config codesign\.{re.escape(field)}: got .*allowed"):
        case_settings(c, 0)


def test_beta_rule_stops_nsga2_when_the_best_stops_changing():
    from pipeline.toolkit.optimisation import NSGA2Settings, run_nsga2
    f = lambda d: ([float(np.sum(d)), 1.0], [])  # noqa: E731  the best weighted sum settles fast
    capped = run_nsga2(f, ["a", "b"], [100, 100], [200, 200], ["s", "c"], ["min", "min"], NSGA2Settings(8, 40), 3)
    stopped = run_nsga2(f, ["a", "b"], [100, 100], [200, 200], ["s", "c"], ["min", "min"],
                        NSGA2Settings(8, 40, beta=1e-3, patience=2), 3)
    assert capped.converged_at is None and capped.history.generation.max() == 40
    g = stopped.converged_at
    assert g is not None and stopped.history.generation.max() == g < 40
    assert (stopped.history.change.iloc[-2:] < 1e-3).all()
    pd.testing.assert_frame_equal(stopped.history.drop(columns="elapsed_s"),
                                  capped.history.drop(columns="elapsed_s").iloc[:g].reset_index(drop=True))


def test_collision_objectives_both_shares_and_refusal(tmp_path):
    """The collision objectives run in the loop; every design row carries both shares (the
    collision-free one never above the kinematic one); without the check they are refused."""
    case = case_settings(_case(tmp_path, objectives=["collision_free_unreachability", "min_clearance"]), 0)
    st, _ = task_study(case, 7)
    res, opt = optimise_study(case, 7, st)
    for name in ("initial", "chosen"):
        row = opt[name]
        assert 0 <= row["collision_free_reachability"] <= row["reachability"] <= 1
        assert row["collision_free_unreachability"] == pytest.approx(1 - row["collision_free_reachability"])
        col = opt["reach"]["designs"][name]["collision"]
        assert col["collision_free"] <= col["reached"] and col["min_clearance_m"] == pytest.approx(row["min_clearance"])
    with pytest.raises(ValueError, match="reach.collision.check"):
        case_settings(_case(tmp_path, objectives=["min_clearance", "unreachability"],
                            reach={"collision": {"check": False}}), 0)
