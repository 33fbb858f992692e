"""Four importers the project did not write, each running one servo FMU (apple6) and one
dynamics FMU (prubot7, passive: it falls under its gravity -y0) on the same scenario as fmpy:

- fmpy (the pipeline's importer): the reference run, through the plain FMI calls;
- ECOS (``ecospy``), a co-simulation engine;
- the FMU Manipulation Toolbox (``fmutool``'s package): ``fmucontainer`` wraps both FMUs in a
  container FMU whose own C runtime instantiates and steps them (fmpy only drives the container);
- libcosim (``libcosimpy``, FMI 2.0 only).

Each importer that is not installed is skipped (all four are in pyproject's test extra).
The scenario: 50 communication steps of 0.01 s from q1_start = 0.3 rad (servo, reference
q1_ref = 0.8 rad held) and q2_start = 0.4 rad (dynamics, no torque).
"""
from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from pipeline.fmu.dynamics.model import DynamicsSettings, build_dynamics_fmu

STEP, N_STEPS = 0.01, 50
SERVO_START, SERVO_REF, DYN_START = {"q1_start": 0.3}, {"q1_ref": 0.8}, {"q2_start": 0.4}
OBSERVED = {"servo": ["q1", "qd1", "q2", "tool_x", "tool_z"], "dynamics": ["q1", "q2", "qd2", "tau2", "tool_y"]}


@pytest.fixture(scope="module")
def pair(fmus, tmp_path_factory):
    """(servo FMU of apple6, passive dynamics FMU of prubot7), FMI 2.0."""
    d = tmp_path_factory.mktemp("importers")
    dyn = build_dynamics_fmu("prubot7", d / "arm_dynamics_prubot7.fmu",
                             DynamicsSettings("passive", omega=1.0, zeta=1.0, h_max=1e-3))
    return {"servo": fmus["apple6"], "dynamics": dyn}


def _fmpy(path, start, inputs, names):
    sig = None
    if inputs:
        sig = np.array([(0.0, *inputs.values()), (1.0, *inputs.values())],
                       dtype=[("time", float)] + [(k, float) for k in inputs])
    res = simulate_fmu(str(path), stop_time=N_STEPS * STEP, output_interval=STEP, start_values=start, input=sig,
                       output=names)
    return np.column_stack([res[n] for n in names])


@pytest.fixture(scope="module")
def reference(pair):
    """fmpy's run of the scenario: rows at t = 0, 0.01, ..., 0.5 s."""
    return {"servo": _fmpy(pair["servo"], SERVO_START, SERVO_REF, OBSERVED["servo"]),
            "dynamics": _fmpy(pair["dynamics"], DYN_START, {}, OBSERVED["dynamics"])}


def test_fmpy_reference_moves(reference):
    assert reference["servo"][-1, 0] > 0.7               # q1 follows its reference
    assert abs(reference["dynamics"][-1, 1] - 0.4) > 0.1  # joint 2 falls


def test_ecos_runs_a_servo_and_a_dynamics_fmu(pair, reference):
    ecospy = pytest.importorskip("ecospy")
    for kind, start, inputs in (("servo", SERVO_START, SERVO_REF), ("dynamics", DYN_START, {})):
        with ecospy.EcosSimulationStructure() as ss:
            ss.add_model("arm", str(pair[kind]))
            ss.add_parameter_set("initial", {f"arm::{k}": v for k, v in start.items()})
            with ecospy.EcosSimulation(structure=ss, step_size=STEP) as sim:
                sim.init(parameter_set="initial")
                for k, v in inputs.items():
                    sim.set_real(f"arm::{k}", v)
                rows = [[sim.get_real(f"arm::{n}") for n in OBSERVED[kind]]]
                for _ in range(N_STEPS):
                    sim.step()
                    rows.append([sim.get_real(f"arm::{n}") for n in OBSERVED[kind]])
        assert np.abs(np.array(rows) - reference[kind]).max() < 1e-12, kind


def test_fmu_manipulation_toolbox_container_runs_both(pair, reference, tmp_path):
    """fmucontainer (FMU Manipulation Toolbox 2.0) embeds both FMUs; its runtime steps them."""
    pytest.importorskip("fmu_manipulation_toolbox")
    exe = Path(sys.executable).parent / "fmucontainer"
    exe = str(exe) if exe.exists() else shutil.which("fmucontainer")
    if exe is None:
        pytest.skip("fmucontainer not installed")
    shutil.copy(pair["servo"], tmp_path / "servo.fmu")
    shutil.copy(pair["dynamics"], tmp_path / "dyn.fmu")
    rows = ["rule;from_fmu;from_port;to_fmu;to_port", "FMU;servo.fmu;;;", "FMU;dyn.fmu;;;",
            "INPUT;;servo_q1_ref;servo.fmu;q1_ref"]
    rows += [f"OUTPUT;servo.fmu;{n};;servo_{n}" for n in OBSERVED["servo"]]
    rows += [f"OUTPUT;dyn.fmu;{n};;dyn_{n}" for n in OBSERVED["dynamics"]]
    rows += [f"START;servo.fmu;{k};{v};" for k, v in SERVO_START.items()]
    rows += [f"START;dyn.fmu;{k};{v};" for k, v in DYN_START.items()]
    (tmp_path / "pair.csv").write_text("\n".join(rows) + "\n")
    res = subprocess.run([exe, "-container", f"pair.csv:{STEP}", "-fmu-directory", str(tmp_path), "-no-auto-input",
                          "-no-auto-output"], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0 and (tmp_path / "pair.fmu").exists(), res.stdout + res.stderr
    names = [f"servo_{n}" for n in OBSERVED["servo"]] + [f"dyn_{n}" for n in OBSERVED["dynamics"]]
    got = _fmpy(tmp_path / "pair.fmu", {}, {"servo_q1_ref": SERVO_REF["q1_ref"]}, names)
    k = len(OBSERVED["servo"])
    assert np.abs(got[:, :k] - reference["servo"]).max() < 1e-12
    assert np.abs(got[:, k:] - reference["dynamics"]).max() < 1e-12


def test_libcosim_runs_a_servo_and_a_dynamics_fmu(pair, reference):
    pytest.importorskip("libcosimpy")
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave
    log_output_level(CosimLogLevel.ERROR)
    for kind, start, inputs in (("servo", SERVO_START, SERVO_REF), ("dynamics", DYN_START, {})):
        vr = {v.name: v.valueReference for v in read_model_description(str(pair[kind])).modelVariables}
        ex = CosimExecution.from_step_size(step_size=int(round(STEP * 1e9)))   # nanoseconds
        idx = ex.add_local_slave(CosimLocalSlave(fmu_path=str(pair[kind]), instance_name="arm"))
        obs = CosimObserver.create_last_value()
        ex.add_observer(obs)
        for k, v in {**start, **inputs}.items():
            ex.real_initial_value(idx, vr[k], v)
        observed = [vr[n] for n in OBSERVED[kind]]
        rows = []
        for _ in range(N_STEPS):
            ex.step()
            rows.append(obs.last_real_values(idx, observed))
        # the observer shows the values after each step: t = 0.01 ... 0.5 s
        assert np.abs(np.array(rows) - reference[kind][1:]).max() < 1e-12, kind
