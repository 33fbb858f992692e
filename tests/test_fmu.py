"""The arm_servo FMU: validation, FK, reference result, limit flags, errors, reuse, rebuilds."""
from __future__ import annotations

import json
import shutil
import zipfile
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from fmpy.validation import validate_fmu

from casadi_models import available_arms, kinematics, load_arm
from pipeline.core.config import ConfigError
from pipeline.workflow.precheck import load_config
from pipeline.fmu.build import SOURCE_DIR, build_fmu, fmu_sha256, model_identifier
from pipeline.fmu.servo.check import ManifestError, Tolerances, check_manifest
from pipeline.fmu.servo.codegen import generic_pose
from pipeline.fmu.servo.model import fmu_parameters, pose_rows
from pipeline.fmu.servo.reference import REFERENCE_CASE, TOLERANCE, compare, compute_reference, read_reference
from pipeline.fmu.simulate import ServoFMU
from pipeline.fmu.summarise import summarise
from pipeline.fmu.servo.verify import simulate_reference, verify_fk
from pipeline.toolkit.trajectory import joint_arrays, quintic, via_point_trajectory, write_trajectory

SERVO = REFERENCE_CASE.servo
TOL = Tolerances(joint_rad=0.01, joint_m=0.005, tool_position_m=0.01, pick_position_m=0.002)
STEP = 0.01


@pytest.fixture(scope="session")
def apple_fmu(fmus):
    with ServoFMU(fmus["apple6"]) as f:
        yield f


def test_validate_fmu_is_clean(fmus):
    for arm, path in fmus.items():
        assert validate_fmu(str(path)) == []
        with zipfile.ZipFile(path) as zf:
            assert f"binaries/linux64/{model_identifier(arm)}.so" in zf.namelist()


@pytest.mark.parametrize("name", available_arms())
def test_generic_fk_equals_pipeline_fk(name):
    arm, kin = load_arm(name), kinematics(name)
    Q = np.random.default_rng(3).uniform(-2, 2, (40, arm.n))
    lo, hi = arm.design_bounds
    for p in [arm.p0] + ([lo, hi] if lo.size else []):
        ref = pose_rows(kin.fk(Q, p))
        assert np.abs(generic_pose(arm, Q, p) - ref).max() < 1e-12


def test_fmu_fk_equals_pipeline_fk(fmus):
    for arm, path in fmus.items():
        with ServoFMU(path) as f:
            assert verify_fk(f, arm, SERVO, n=8, seed=7) < 1e-12


def test_reference_result_reproduced(apple_fmu):
    _, ref = read_reference()
    diff = compare(simulate_reference(apple_fmu), ref)
    assert all(diff[k] <= TOLERANCE[k] for k in TOLERANCE), diff
    # The stored reference is what scipy computes today (not stale), and saturates joint 1.
    # 1e-7: DOP853 at rtol 1e-10 differs between scipy releases by up to 8e-9 rad/s here
    # (1.17.1 against the release that wrote the file); a change of the equations moves the
    # result by 1e-3 or more, and the FMU's own tolerances are 1e-6 and 1e-5.
    assert all(v < 1e-7 for v in compare(compute_reference()[1], ref).values())
    assert ref["qd1"].abs().max() == pytest.approx(SERVO.v_max_revolute, rel=1e-6)


def _single(arm_name: str, q1, T: float):
    arm = load_arm(arm_name)
    t = np.arange(0.0, T + 1e-9, STEP)
    q, qd, qdd = quintic(np.zeros(arm.n), np.asarray(q1, float), T, t)
    return arm, t, q, qd, qdd


def _first_flag(f: ServoFMU, arm, t, q, qd, qdd, flag: str, joint: int) -> float:
    sim = f.simulate(t, q, qd, qdd, fmu_parameters(arm, SERVO, q0=q[0], qd0=qd[0]), STEP)
    assert sim.ok, sim.message
    F = sim.flags[flag][:, joint]
    others = np.delete(sim.flags[flag], joint, axis=1)
    assert F.any() and not others.any()
    return float(sim.t[np.argmax(F)])


def test_velocity_limit_flagged_at_right_time(apple_fmu):
    # Joint 2 moves 1.4 rad in 1.2 s: peak 2.19 rad/s > 2 rad/s.
    arm, t, q, qd, qdd = _single("apple6", [0, 1.4, 0, 0, 0, 0], 1.2)
    fine = np.linspace(0, 1.2, 120001)
    t_star = fine[np.argmax(np.abs(quintic(q[0], q[-1], 1.2, fine)[1][:, 1]) > SERVO.v_max_revolute)]
    t_flag = _first_flag(apple_fmu, arm, t, q, qd, qdd, "vel_limit", 1)
    assert t_star - 1e-3 <= t_flag <= t_star + STEP + 1e-9


def test_range_limit_flagged_at_right_time(apple_fmu):
    # Joint 4 (range +-30 deg) goes to 0.7 rad slowly; crosses 0.5236 rad at t*.
    arm, t, q, qd, qdd = _single("apple6", [0, 0, 0, 0.7, 0, 0], 2.0)
    fine = np.linspace(0, 2.0, 200001)
    t_star = fine[np.argmax(quintic(q[0], q[-1], 2.0, fine)[0][:, 3] > arm.joint_limits()[1][3])]
    t_flag = _first_flag(apple_fmu, arm, t, q, qd, qdd, "pos_limit", 3)
    assert t_star - 1e-3 <= t_flag <= t_star + STEP + 1e-9


def _manifest(tmp_path: Path, trajectories: dict, arm: str = "apple6", events=None) -> Path:
    entries = []
    for name, df in trajectories.items():
        write_trajectory(df, tmp_path / f"{name}.csv")
        entries.append({"name": name, "file": f"{name}.csv", "description": name,
                        "events": (events or {}).get(name, [])})
    path = tmp_path / "manifest.json"
    path.write_text(json.dumps({"study": "test", "arm": arm, "design": {}, "trajectories": entries}))
    return path


def _via(scale: float, T: float):
    Q = scale * np.array([[0, 0, 0, 0, 0, 0], [0.5, 0.3, -0.4, 0.2, 0.1, 0.3], [1.0, -0.2, 0.5, -0.1, 0.3, 0]])
    return via_point_trajectory(Q, [T, T], STEP)


def test_nan_input_is_reported_without_crash(tmp_path, fmus):
    bad = _via(1.0, 0.5)
    bad.loc[20, "q2"] = np.nan
    path = _manifest(tmp_path, {"nan": bad, "good": _via(1.0, 1.0)},
                     events={"good": [{"t": 1.0, "label": "P1"}, {"t": 2.0, "label": "P2"}]})
    res, _ = check_manifest(path, {a: str(p) for a, p in fmus.items()}, SERVO, TOL, STEP)
    nan, good = res["trajectories"]
    assert nan["status"] == "fmu_error" and not nan["passed"]
    assert "q2_ref" in nan["reason"] and "not finite" in nan["reason"]
    assert nan["t_fail_s"] == pytest.approx(0.2)
    # The same instance, reset, runs the next trajectory normally.
    assert good["status"] == "ok" and good["passed"], good["reason"]
    assert good["max_pick_position_error_m"] < 1e-3 and len(good["picks"]) == 2


def test_check_fails_too_fast_trajectory_and_is_deterministic(tmp_path, fmus):
    path = _manifest(tmp_path, {"fast": _via(2.0, 0.8)})
    paths = {a: str(p) for a, p in fmus.items()}
    r1, _ = check_manifest(path, paths, SERVO, TOL, STEP)
    r2, _ = check_manifest(path, paths, SERVO, TOL, STEP)
    assert r1 == r2
    fast = r1["trajectories"][0]
    assert not fast["passed"] and "velocity limit flag" in fast["reason"]
    assert fast["peak_velocity_ratio"] == pytest.approx(1.0, abs=1e-3)


def test_summary_from_checks(tmp_path, fmus):
    path = _manifest(tmp_path, {"slow": _via(1.0, 1.0), "fast": _via(2.0, 0.8)})
    check, _ = check_manifest(path, {a: str(p) for a, p in fmus.items()}, SERVO, TOL, STEP)
    files = {}
    for name, data in (("checks", check), ("verify", {"arm": "apple6", "fmu": "x.fmu", "fk_max_error": 0.0,
                                                       "validate_fmu_problems": [], "passed": True}),
                       ("reference", {"fmu_vs_reference": {"q": 1e-8}, "tolerance": TOLERANCE})):
        files[name] = tmp_path / f"{name}.json"
        files[name].write_text(json.dumps(data))
    s = summarise([files["checks"]], [files["verify"]], files["reference"], [], tmp_path / "summary.json",
                  tmp_path / "pass_fail.csv", config_name="test", seed=7)
    head = {h["quantity"]: h for h in s["headline"]}
    assert head["trajectories passed"]["ours"] == 1.0 and "test/fast" in head["trajectories passed"]["note"]
    assert all(h["paper"] is None and np.isfinite(h["ours"]) for h in s["headline"])
    table = pd.read_csv(tmp_path / "pass_fail.csv")
    assert list(table["passed"]) == [True, False]


def test_bad_manifest_names_field(tmp_path, fmus):
    path = _manifest(tmp_path, {"a": _via(1.0, 1.0)})
    data = json.loads(path.read_text())
    del data["arm"]
    path.write_text(json.dumps(data))
    with pytest.raises(ManifestError, match="field 'arm'"):
        check_manifest(path, {a: str(p) for a, p in fmus.items()}, SERVO, TOL, STEP)
    path = _manifest(tmp_path, {"a": _via(1.0, 1.0)}, arm="prrpr")  # 6 joint columns, 5 joints
    with pytest.raises(ManifestError, match="5 joints|has 5"):
        check_manifest(path, {a: str(p) for a, p in fmus.items()}, SERVO, TOL, STEP)


def test_invalid_parameter_is_an_fmu_error(apple_fmu):
    arm, t, q, qd, qdd = _single("apple6", [0.1] * 6, 0.1)
    start = fmu_parameters(arm, SERVO) | {"kp3": 0.0}
    sim = apple_fmu.simulate(t, q, qd, qdd, start, STEP)
    assert not sim.ok and "kp3" in sim.message


def _rss_kib() -> int:
    return int(Path("/proc/self/statm").read_text().split()[1]) * 4


def test_1000_simulations_on_one_instance(apple_fmu):
    arm, t, q, qd, qdd = _single("apple6", [0.2, -0.1, 0.1, 0.1, 0.2, -0.2], 0.05)
    start = fmu_parameters(arm, SERVO, q0=q[0])
    for _ in range(50):  # warm-up: allocator pools, fmpy caches
        apple_fmu.simulate(t, q, qd, qdd, start, STEP)
    before = _rss_kib()
    last = None
    for _ in range(1000):
        sim = apple_fmu.simulate(t, q, qd, qdd, start, STEP)
        assert sim.ok
        last = sim.q[-1] if last is None else last
        assert np.array_equal(sim.q[-1], last)  # reset gives identical runs
    growth = _rss_kib() - before
    print(f"RSS growth over 1000 simulations: {growth} KiB")
    assert growth < 8 * 1024


def test_rebuild_after_source_change_changes_fmu(tmp_path, fk_dir):
    src = tmp_path / "src"
    shutil.copytree(SOURCE_DIR, src)
    a = build_fmu("apple6", tmp_path / "a.fmu", SERVO, source_dir=src, fk_dir=fk_dir)
    b = build_fmu("apple6", tmp_path / "b.fmu", SERVO, source_dir=src, fk_dir=fk_dir)
    assert fmu_sha256(a) == fmu_sha256(b)  # reproducible build
    model = src / "model.c"
    model.write_text(model.read_text().replace("#define MAX_SPLIT 12", "#define MAX_SPLIT 11"))
    c = build_fmu("apple6", tmp_path / "c.fmu", SERVO, source_dir=src, fk_dir=fk_dir)
    assert fmu_sha256(c) != fmu_sha256(a)
    with zipfile.ZipFile(a) as za, zipfile.ZipFile(c) as zc:
        so = "binaries/linux64/arm_servo_apple6.so"
        assert za.read(so) != zc.read(so)
        assert za.read("modelDescription.xml") != zc.read("modelDescription.xml")  # new GUID
    assert validate_fmu(str(c)) == []


def test_bad_config_value_names_field(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("fmu_check:\n  communication_step_s: 0\n")
    with pytest.raises(ConfigError, match=r"fmu_check\.communication_step_s.*>= 0.0001"):
        load_config("config/config.yaml", bad)


def test_reference_trajectory_exercises_limits():
    df, _ = read_reference()
    t, q, qd, qdd = joint_arrays(df)
    vmax, amax = SERVO.limits(load_arm(REFERENCE_CASE.arm))
    assert np.abs(qd[:, 0]).max() > vmax[0] and np.abs(qdd[:, 0]).max() > amax[0]
    assert np.abs(q[:, 3]).max() > load_arm(REFERENCE_CASE.arm).joint_limits()[1][3]


def _corrupt_csv(tmp_path: Path, edit) -> Path:
    path = _manifest(tmp_path, {"a": _via(1.0, 1.0)})
    csv_path = tmp_path / "a.csv"
    lines = csv_path.read_text().splitlines()
    csv_path.write_text("\n".join(edit(lines)) + "\n")
    return path


def _drop_column(lines: list[str], name: str) -> list[str]:
    k = lines[0].split(",").index(name)
    return [",".join(f for i, f in enumerate(ln.split(",")) if i != k) for ln in lines]


@pytest.mark.parametrize("edit, pattern", [
    # a missing column: named, with the header line
    (lambda L: _drop_column(L, "qd6"), r"a\.csv: line 1 \(header\): missing column\(s\) \['qd6'\]"),
    # a row with an extra field (line 6 is data row 5)
    (lambda L: L[:5] + [L[5] + ",0.5"] + L[6:], r"a\.csv: line 6: \d+ fields, the header has \d+ \(extra field"),
    # a row with a missing field: the column it lacks is named
    (lambda L: L[:9] + [L[9].rsplit(",", 1)[0]] + L[10:], r"a\.csv: line 10: \d+ fields.*missing field for column 'qdd6'"),
    # a value that is not a number
    (lambda L: L[:3] + [L[3].replace(L[3].split(",")[2], "abc", 1)] + L[4:], r"a\.csv: line 4, column 'q1': 'abc'"),
])
def test_bad_trajectory_csv_names_file_line_and_column(tmp_path, fmus, edit, pattern):
    assert open(_manifest(tmp_path, {"a": _via(1.0, 1.0)}).parent / "a.csv").readline().startswith("t,segment,q1,")
    path = _corrupt_csv(tmp_path, edit)
    with pytest.raises(ManifestError, match=pattern):
        check_manifest(path, {a: str(p) for a, p in fmus.items()}, SERVO, TOL, STEP)
