"""The arm FMUs as a stranger uses them: start values built in, the source FMU compiles as
shipped, one identifier per arm, documentation, output dependencies, FMI 3.0 beside FMI 2.0,
and two importers nobody on the project wrote (ECOS, the FMU Manipulation Toolbox)."""
from __future__ import annotations

import json
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from casadi_models import kinematics, load_arm
from pipeline.fmu.build import model_identifier
from pipeline.fmu.servo.check import check_manifest, load_reference, read_manifest
from pipeline.fmu.servo.model import POSE_NAMES, fmu_parameters, pose_rows
from pipeline.fmu.servo.reference import REFERENCE_CASE, read_reference
from pipeline.fmu.simulate import ServoFMU, input_signals
from pipeline.toolkit.trajectory import joint_arrays, via_point_trajectory, write_trajectory

SERVO = REFERENCE_CASE.servo
STEP = 0.01


def _slave(unzipdir: Path, md):
    cls = FMU3Slave if md.fmiVersion == "3.0" else FMU2Slave
    return cls(guid=md.guid, unzipDirectory=str(unzipdir), modelIdentifier=md.coSimulation.modelIdentifier,
               instanceName="stranger")


def _read(fmu, v):
    """The current value of model variable ``v`` through the plain FMI getters."""
    vr = [v.valueReference]
    if v.type in ("Real", "Float64"):
        return (fmu.getFloat64(vr) if hasattr(fmu, "getFloat64") else fmu.getReal(vr))[0]
    if v.type in ("Integer", "Int32"):
        return (fmu.getInt32(vr) if hasattr(fmu, "getInt32") else fmu.getInteger(vr))[0]
    return fmu.getBoolean(vr)[0]


def _start(v):
    return {"Real": float, "Float64": float, "Integer": int, "Int32": int}.get(v.type, lambda s: s == "true")(v.start)


def _assert_all_at_start(fmu, md, when: str):
    with_start = [v for v in md.modelVariables if v.start is not None]
    assert len(with_start) > 50
    wrong = {v.name: (_read(fmu, v), v.start) for v in with_start if _read(fmu, v) != _start(v)}
    assert not wrong, f"{when}: {len(wrong)} variables differ from their start: {wrong}"


@pytest.mark.parametrize("version", [2, 3])
def test_every_start_value_is_built_in_also_after_reset(tmp_path, fmus, fmus3, version):
    for arm, path in (fmus if version == 2 else fmus3).items():
        md = read_model_description(str(path))
        d = extract(str(path), unzipdir=str(tmp_path / arm))
        fmu = _slave(Path(d), md)
        fmu.instantiate()
        _assert_all_at_start(fmu, md, f"{arm} after instantiation")
        # Change parameters, run a step, then reset: every start value is back.
        kp = next(v for v in md.modelVariables if v.name == "kp1").valueReference
        d1 = next(v for v in md.modelVariables if v.name == "d1").valueReference
        if version == 2:
            fmu.setReal([kp, d1], [3.0, 0.7])
            fmu.setupExperiment(startTime=0.0)
            fmu.enterInitializationMode()
            fmu.exitInitializationMode()
        else:
            fmu.setFloat64([kp, d1], [3.0, 0.7])
            fmu.enterInitializationMode(startTime=0.0)
            fmu.exitInitializationMode()
        fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=STEP)
        fmu.reset()
        _assert_all_at_start(fmu, md, f"{arm} after reset")
        fmu.terminate()
        fmu.freeInstance()


def test_simulate_without_start_values_moves_the_described_arm(fmus):
    arm = load_arm("apple6")
    Q = np.array([[0, 0, 0, 0, 0, 0], [0.6, 0.4, -0.5, 0.3, -0.2, 0.4]])
    df = via_point_trajectory(Q, [1.0], STEP)
    t, q, qd, qdd = joint_arrays(df)
    out = [f"q{k}" for k in range(1, 7)] + list(POSE_NAMES)
    res = simulate_fmu(str(fmus["apple6"]), stop_time=float(t[-1]), output_interval=STEP,
                       input=input_signals(t, q, qd, qdd), output=out)
    Qs = np.column_stack([res[f"q{k}"] for k in range(1, 7)])
    # Every joint follows its reference (not a one-joint arm with zero DH table) ...
    assert np.abs(Qs[-1] - Q[1]).max() < 1e-3 and (np.abs(Qs[-1]) > 0.1).all()
    # ... and the tool pose is the described arm's forward kinematics.
    pose = np.column_stack([res[p] for p in POSE_NAMES])
    assert np.abs(pose - pose_rows(kinematics("apple6").fk(Qs))).max() < 1e-12
    # The same run with every start value passed explicitly gives the same numbers.
    with ServoFMU(fmus["apple6"]) as f:
        sim = f.simulate(t, q, qd, qdd, fmu_parameters(arm, SERVO), STEP)
    assert np.array_equal(sim.q, Qs)


def test_two_arms_side_by_side_in_one_process(fmus):
    mds = {a: read_model_description(str(p)) for a, p in fmus.items()}
    assert {md.modelName for md in mds.values()} == {model_identifier(a) for a in fmus} == \
        {md.coSimulation.modelIdentifier for md in mds.values()} == {"arm_servo_apple6", "arm_servo_prrpr"}
    runs = {}
    for a in fmus:
        arm = load_arm(a)
        Q = np.zeros((2, arm.n))
        Q[1] = 0.2
        df = via_point_trajectory(Q, [0.5], STEP)
        runs[a] = (arm, *joint_arrays(df))
    alone = {}
    for a, (arm, t, q, qd, qdd) in runs.items():
        with ServoFMU(fmus[a]) as f:
            alone[a] = f.simulate(t, q, qd, qdd, fmu_parameters(arm, SERVO), STEP)
    # Both instances open at once, simulations interleaved on them.
    opened = {a: ServoFMU(fmus[a]) for a in fmus}
    try:
        for _ in range(2):
            for a, (arm, t, q, qd, qdd) in runs.items():
                sim = opened[a].simulate(t, q, qd, qdd, fmu_parameters(arm, SERVO), STEP)
                assert sim.ok and sim.q.shape[1] == arm.n
                assert np.array_equal(sim.q, alone[a].q) and np.array_equal(sim.pose, alone[a].pose)
    finally:
        for f in opened.values():
            f.close()


def _run_binary(unzipdir: Path, md, t, q, qd, qdd):
    res = simulate_fmu(str(unzipdir), model_description=md, stop_time=float(t[-1]), output_interval=STEP,
                       input=input_signals(t, q, qd, qdd), output=["q1", "q6", "tool_x"])
    return np.column_stack([res["q1"], res["q6"], res["tool_x"]])


@pytest.mark.parametrize("version", [2, 3])
def test_source_fmu_compiles_as_shipped(tmp_path, fmus, fmus3, version):
    path = (fmus if version == 2 else fmus3)["apple6"]
    md = read_model_description(str(path))
    t, q, qd, qdd = joint_arrays(read_reference()[0])
    shipped = _run_binary(Path(extract(str(path), unzipdir=str(tmp_path / "shipped"))), md, t, q, qd, qdd)
    plat = "linux64" if version == 2 else "x86_64-linux"
    so_name = f"{model_identifier('apple6')}.so"
    # 1. plain gcc in the sources folder: no -D, no -I
    plain = Path(extract(str(path), unzipdir=str(tmp_path / "plain")))
    (plain / "binaries" / plat / so_name).unlink()
    src = sorted(p.name for p in (plain / "sources").glob("*.c"))
    subprocess.run(["gcc", "-shared", "-fPIC", "-o", str(plain / "binaries" / plat / so_name), *src, "-lm"],
                   cwd=plain / "sources", check=True, capture_output=True)
    assert np.array_equal(_run_binary(plain, md, t, q, qd, qdd), shipped)
    # 2. fmpy's build_platform_binary (CMake, from the model description / buildDescription.xml)
    if shutil.which("cmake") is None:
        pytest.skip("cmake not installed")
    from fmpy.build import build_platform_binary
    built = Path(extract(str(path), unzipdir=str(tmp_path / "fmpy")))
    shutil.rmtree(built / "binaries")
    (tmp_path / "cmake_build").mkdir()
    build_platform_binary(built, build_dir=tmp_path / "cmake_build")
    assert (built / "binaries" / plat / so_name).exists()
    assert np.abs(_run_binary(built, md, t, q, qd, qdd) - shipped).max() < 1e-9  # -O flags may differ


@pytest.mark.parametrize("version", [2, 3])
def test_archive_documents_equations_variables_and_dependencies(fmus, fmus3, version):
    for arm, path in (fmus if version == 2 else fmus3).items():
        md = read_model_description(str(path))
        with zipfile.ZipFile(path) as zf:
            doc = zf.read("documentation/index.html").decode()
        assert "<h2>Equations</h2>" in doc and "v_cmd = clamp(v_u, ±v_max)" in doc
        assert all(f"<code>{v.name}</code>" in doc for v in md.modelVariables if v.causality != "independent")
        # Every output declares its direct dependencies: none (outputs change only in doStep).
        assert md.outputs and all(u.dependencies == [] for u in md.outputs)
        assert len(md.outputs) == sum(1 for v in md.modelVariables if v.causality == "output")


def test_fmi3_validates_and_matches_fmi2(fmus, fmus3):
    df, _ = read_reference()
    t, q, qd, qdd = joint_arrays(df)
    arm = load_arm("apple6")
    start = fmu_parameters(arm, SERVO, q0=q[0], qd0=qd[0])
    assert validate_fmu(str(fmus3["apple6"])) == [] and validate_fmu(str(fmus3["prrpr"])) == []
    assert read_model_description(str(fmus3["apple6"])).fmiVersion == "3.0"
    with ServoFMU(fmus["apple6"]) as f2, ServoFMU(fmus3["apple6"]) as f3:
        a, b = f2.simulate(t, q, qd, qdd, start, STEP), f3.simulate(t, q, qd, qdd, start, STEP)
        assert a.ok and b.ok
        for k in ("t", "q", "qd", "qdd", "pose"):
            assert np.array_equal(getattr(a, k), getattr(b, k)), k
        assert all(np.array_equal(a.flags[k], b.flags[k]) for k in a.flags)
        assert any(a.flags[k].any() for k in a.flags)  # the reference case raises flags
        # A bad parameter is an FMU error with the same message through both interfaces.
        bad = start | {"kv2": -1.0}
        e2, e3 = f2.simulate(t, q, qd, qdd, bad, STEP), f3.simulate(t, q, qd, qdd, bad, STEP)
        assert not e2.ok and not e3.ok and "kv2" in e2.message and e2.message == e3.message


@pytest.mark.parametrize("version", [2, 3])
def test_state_get_set_serialize(fmus, fmus3, version):
    path = (fmus if version == 2 else fmus3)["apple6"]
    md = read_model_description(str(path))
    d = extract(str(path))
    fmu = _slave(Path(d), md)
    fmu.instantiate()
    vr = {v.name: v.valueReference for v in md.modelVariables}
    get = fmu.getReal if version == 2 else fmu.getFloat64
    set_ = fmu.setReal if version == 2 else fmu.setFloat64
    if version == 2:
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
    else:
        fmu.enterInitializationMode(startTime=0.0)
    fmu.exitInitializationMode()
    set_([vr["q1_ref"], vr["qd1_ref"]], [0.2, 0.5])
    fmu.doStep(0.0, STEP)
    state = fmu.getFMUstate() if version == 2 else fmu.getFMUState()
    blob = fmu.serializeFMUstate(state) if version == 2 else fmu.serializeFMUState(state)
    fmu.doStep(STEP, STEP)
    after = get([vr["q1"], vr["qd1"], vr["tool_x"]])
    assert after[0] != 0.0
    restored = fmu.deSerializeFMUstate(blob) if version == 2 else fmu.deserializeFMUState(blob)
    if version == 2:
        fmu.setFMUstate(restored)
    else:
        fmu.setFMUState(restored)
    fmu.doStep(STEP, STEP)
    assert get([vr["q1"], vr["qd1"], vr["tool_x"]]) == after
    fmu.terminate()
    fmu.freeInstance()
    shutil.rmtree(d, ignore_errors=True)


def test_units_and_default_experiment_kept(fmus, fmus3):
    for path in [fmus["prrpr"], fmus3["prrpr"]]:
        md = read_model_description(str(path))
        unit = {v.name: v.declaredType.unit if v.declaredType else v.unit for v in md.modelVariables}
        assert unit["q1"] == "m" and unit["q2"] == "rad" and unit["qd1"] == "m/s" and unit["kp1"] == "1/s"
        assert {u.name for u in md.unitDefinitions} >= {"rad", "m", "s", "rad/s", "m/s2"}
        assert md.defaultExperiment.stepSize == "0.01" and md.defaultExperiment.startTime == "0"


def _manifest(tmp_path: Path) -> Path:
    Q = np.array([[0, 0, 0, 0, 0, 0], [0.5, 0.3, -0.4, 0.2, 0.1, 0.3], [1.0, -0.2, 0.5, -0.1, 0.3, 0]])
    write_trajectory(via_point_trajectory(Q, [1.0, 0.6], STEP), tmp_path / "pick.csv")  # second segment saturates
    path = tmp_path / "manifest.json"
    path.write_text(json.dumps({"study": "test", "arm": "apple6", "design": {},
                                "trajectories": [{"name": "pick", "file": "pick.csv"}]}))
    return path


def test_ecos_cosimulates_a_manifest_like_fmpy(tmp_path, fmus):
    ecospy = pytest.importorskip("ecospy")
    from pipeline.fmu.servo.check import Tolerances
    path = _manifest(tmp_path)
    tol = Tolerances(joint_rad=0.01, joint_m=0.005, tool_position_m=0.01, pick_position_m=0.002)
    check, sims = check_manifest(path, {"apple6": str(fmus["apple6"])}, SERVO, tol, STEP)
    ref = sims["pick"]
    tr = read_manifest(path)["trajectories"][0]
    arm = load_arm("apple6")
    t, q, qd, qdd = load_reference(tr, arm, path)
    start = fmu_parameters(arm, SERVO, q0=q[0], qd0=qd[0])
    # Only what differs from the built-in start values is passed (the initial joint state).
    changed = {f"arm::{k}": v for k, v in start.items() if k.startswith(("q", "qd")) and k.endswith("_start")}
    names = [f"q{k}" for k in range(1, 7)] + [f"qd{k}" for k in range(1, 7)] + list(POSE_NAMES)
    with ecospy.EcosSimulationStructure() as ss:
        ss.add_model("arm", str(fmus["apple6"]))
        ss.add_parameter_set("initial", changed)
        with ecospy.EcosSimulation(structure=ss, step_size=STEP) as sim:
            sim.init(parameter_set="initial")
            rows = [[sim.get_real(f"arm::{n}") for n in names]]
            for k in range(ref.t.size - 1):
                for i in range(arm.n):  # the reference at the communication point, as fmpy applies it
                    for v, A in (("q", q), ("qd", qd), ("qdd", qdd)):
                        sim.set_real(f"arm::{v}{i + 1}_ref", float(np.interp(ref.t[k], t, A[:, i])))
                sim.step()
                rows.append([sim.get_real(f"arm::{n}") for n in names])
            vel_flag = [sim.get_bool(f"arm::vel_limit{i}") for i in range(1, 7)]
    ecos = np.array(rows)
    ours = np.column_stack([ref.q, ref.qd, ref.pose])
    assert ecos.shape == ours.shape
    assert np.abs(ecos - ours).max() < 1e-9
    assert vel_flag == list(ref.flags["vel_limit"][-1])
    assert not check["trajectories"][0]["passed"]  # a saturating trajectory: the comparison is not trivial


def _fmutool() -> str | None:
    exe = Path(sys.executable).parent / "fmutool"
    return str(exe) if exe.exists() else shutil.which("fmutool")


def test_fmutool_check_passes_on_every_fmu(fmus, fmus3):
    exe = _fmutool()
    if exe is None:
        pytest.skip("fmu-manipulation-toolbox not installed")
    for path in [*fmus.values(), *fmus3.values()]:
        res = subprocess.run([exe, "-input", str(path), "-check"], capture_output=True, text=True, timeout=120)
        out = res.stdout + res.stderr
        version = read_model_description(str(path)).fmiVersion
        assert res.returncode == 0, out
        assert f"compliant with FMI-{version}" in out and f"No semantic error against the FMI-{version[0]}" in out, out
