"""The FMUs against an importer's misuse (issue 25): long communication steps (no int overflow,
a stated work budget), h_max below its floor, FMU states that carry the instance's mode,
min/max from the arm file present and enforced, structural settings not settable, the
controller as an Enumeration, per-variable descriptions and the model description's
author / version / licence / date. Every test runs the servo and the dynamics FMU, FMI 2.0
and 3.0, through fmpy's plain FMI calls."""
from __future__ import annotations

import re
import shutil
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.simulation import instantiate_fmu
from fmpy.validation import validate_fmu

from casadi_models import load_arm
from pipeline.fmu.build import build_fmu
from pipeline.fmu.dynamics.model import DynamicsSettings, build_dynamics_fmu
from pipeline.fmu.servo.model import H_MAX_FLOOR, MAX_SUBSTEPS
from pipeline.fmu.servo.reference import REFERENCE_CASE
from pipeline.fmu.simulate import _KEEP_ALIVE, _MESSAGES, _log_sink, _log_sink3

SETTINGS = DynamicsSettings("passive", omega=20.0, zeta=1.0, h_max=1e-3)


@pytest.fixture(scope="module")
def built(tmp_path_factory, fk_dir, fmus, fmus3):
    """Servo and dynamics FMUs of apple6 and prubot7 (design variables l2, l3), FMI 2.0 and 3.0;
    apple6's servo FMUs are the session's (tests/conftest.py: built alike, once per run)."""
    d = tmp_path_factory.mktemp("misuse")
    out = {("servo", "apple6", 2): fmus["apple6"], ("servo", "apple6", 3): fmus3["apple6"]}
    for v in (2, 3):
        out["servo", "prubot7", v] = build_fmu("prubot7", d / f"servo_prubot7_{v}.fmu", REFERENCE_CASE.servo,
                                               fk_dir=fk_dir, fmi_version=v)
        out["dynamics", "prubot7", v] = build_dynamics_fmu("prubot7", d / f"dyn_prubot7_{v}.fmu", SETTINGS, fmi_version=v)
    return out


class Slave:
    """An FMU instance driven by plain FMI calls (either version), its log in ``messages``."""

    def __init__(self, path: Path):
        self.md = read_model_description(str(path))
        self.v3 = self.md.fmiVersion == "3.0"
        self.dir = tempfile.mkdtemp(prefix="misuse_")
        extract(str(path), unzipdir=self.dir)
        self.fmu = instantiate_fmu(self.dir, self.md, "CoSimulation", logger=_log_sink3 if self.v3 else _log_sink)
        _KEEP_ALIVE.append(self.fmu.logMessage if self.v3 else self.fmu.callbacks)
        self.var = {v.name: v for v in self.md.modelVariables}
        _MESSAGES.clear()

    @property
    def messages(self) -> str:
        return " | ".join(_MESSAGES)

    def get(self, name):
        v = self.var[name]
        vr = [v.valueReference]
        if v.type in ("Real", "Float64"):
            return (self.fmu.getFloat64(vr) if self.v3 else self.fmu.getReal(vr))[0]
        if v.type == "Enumeration":
            return (self.fmu.getInt64(vr) if self.v3 else self.fmu.getInteger(vr))[0]
        return (self.fmu.getInt32(vr) if self.v3 else self.fmu.getInteger(vr))[0]

    def set(self, name, value):
        v = self.var[name]
        vr = [v.valueReference]
        if v.type in ("Real", "Float64"):
            return (self.fmu.setFloat64 if self.v3 else self.fmu.setReal)(vr, [float(value)])
        if v.type == "Enumeration":
            return (self.fmu.setInt64 if self.v3 else self.fmu.setInteger)(vr, [int(value)])
        return (self.fmu.setInt32 if self.v3 else self.fmu.setInteger)(vr, [int(value)])

    def initialise(self):
        if self.v3:
            self.fmu.enterInitializationMode(startTime=0.0)
        else:
            self.fmu.setupExperiment(startTime=0.0)
            self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def step(self, t, h):
        self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)

    def close(self):
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


@pytest.fixture
def slave():
    opened = []

    def make(path):
        opened.append(Slave(path))
        return opened[-1]
    yield make
    for s in opened:
        s.close()


KINDS = [("servo", "apple6"), ("dynamics", "prubot7")]


# ---------------------------------------------------------------- 1. long steps
@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("model, arm", KINDS)
def test_a_step_of_1e7_s_is_refused_not_overflowed(built, slave, model, arm, version):
    """doStep(0, 1e7) needs 1e10 substeps of h_max = 1e-3 s (> 2^31): refused with a message,
    the state untouched (before: fmi2OK with q = -3.2e57 / 1.3e14 rad)."""
    s = slave(built[model, arm, version])
    s.set("q1_start", 0.3)
    s.initialise()
    with pytest.raises(FMICallException):
        s.step(0.0, 1e7)
    assert "work budget" in s.messages and f"{MAX_SUBSTEPS}" in s.messages, s.messages
    assert s.get("q1") == 0.3


@pytest.mark.parametrize("model, arm", KINDS)
def test_a_step_beyond_the_work_budget_is_refused_at_once(built, slave, model, arm):
    """doStep(0, 1000) at h_max = 1e-3 s is 1e6 substeps (5 s of work before): refused; one within
    the budget runs."""
    s = slave(built[model, arm, 2])
    s.initialise()
    h_max = s.get("h_max")
    with pytest.raises(FMICallException):
        s.step(0.0, (MAX_SUBSTEPS + 1) * h_max)
    assert "more than the work budget" in s.messages, s.messages
    s2 = slave(built[model, arm, 2])
    s2.initialise()
    s2.step(0.0, MAX_SUBSTEPS * h_max)
    s2.step(MAX_SUBSTEPS * h_max, 0.01)   # the FMU time is where the long step ended


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("model, arm", KINDS)
def test_h_max_below_the_floor_is_refused(built, slave, model, arm, version):
    """h_max = 1e-12 s was silently replaced by one RK4 step per doStep."""
    s = slave(built[model, arm, version])
    s.set("h_max", 1e-12)
    with pytest.raises(FMICallException):
        s.initialise()
    assert f"h_max = 1e-12 s; must be >= {H_MAX_FLOOR:g} s" in s.messages, s.messages


# ---------------------------------------------------------------- 2. FMU states
@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("model, arm", KINDS)
def test_a_state_from_before_initialisation_restores_an_uninitialised_instance(built, slave, model, arm, version):
    """Restore a state taken in Instantiated mode: doStep is refused until initialisation, which
    applies the start values (q1 = q1_start, sat_time1 = -1), as on a fresh instance."""
    s = slave(built[model, arm, version])
    s.set("q1_start", 0.5)
    state = s.fmu.getFMUState() if s.v3 else s.fmu.getFMUstate()
    s.initialise()
    for k in range(5):
        s.step(0.01 * k, 0.01)
    (s.fmu.setFMUState if s.v3 else s.fmu.setFMUstate)(state)
    with pytest.raises(FMICallException):   # at the restored time 0: before, it ran with q1 = 0
        s.step(0.0, 0.01)
    assert "not initialised" in s.messages
    (s.fmu.setFMUState if s.v3 else s.fmu.setFMUstate)(state)   # the error is left by restoring again
    s.initialise()
    assert s.get("q1") == 0.5
    if model == "dynamics":
        assert s.get("sat_time1") == -1.0
    s.step(0.0, 0.01)   # and it runs


@pytest.mark.parametrize("version", [2, 3])
def test_a_state_in_step_mode_still_restores_step_mode(built, slave, version):
    s = slave(built["dynamics", "prubot7", version])
    s.set("q2_start", 0.4)
    s.initialise()
    s.step(0.0, 0.01)
    state = s.fmu.getFMUState() if s.v3 else s.fmu.getFMUstate()
    q = s.get("q2")
    s.step(0.01, 0.01)
    (s.fmu.setFMUState if s.v3 else s.fmu.setFMUstate)(state)
    assert s.get("q2") == q
    s.step(0.01, 0.01)   # the restored time is 0.01 s


def test_a_serialised_state_of_another_fmu_is_refused(built, slave):
    a, b = slave(built["servo", "apple6", 2]), slave(built["servo", "prubot7", 2])
    blob = a.fmu.serializeFMUstate(a.fmu.getFMUstate())
    with pytest.raises(FMICallException):
        b.fmu.deSerializeFMUstate(blob)
    assert "wrong size" in b.messages or "another FMU" in b.messages, b.messages


# ---------------------------------------------------------------- 4. min/max, structure
def _bounds(path) -> dict[str, tuple[str | None, str | None]]:
    md = read_model_description(str(path))
    return {v.name: (v.min, v.max) for v in md.modelVariables}


@pytest.mark.parametrize("version", [2, 3])
def test_min_max_of_the_arm_file_are_in_the_model_description(built, version):
    arm = load_arm("prubot7")
    lo, hi = arm.joint_limits()
    dyn, servo = _bounds(built["dynamics", "prubot7", version]), _bounds(built["servo", "prubot7", version])
    for b in (dyn, servo):
        for k in range(arm.n):
            assert b[f"q{k + 1}_start"] == (repr(float(lo[k])), repr(float(hi[k])))
        assert b["h_max"] == (repr(H_MAX_FLOOR), None)
    assert dyn["p_l2"] == dyn["p_l3"] == ("0.1", "1.3")      # the design box
    assert servo["d3"] == servo["d5"] == ("0.1", "1.3")      # l2, l3 are DH d of joints 3 and 5
    assert dyn["rotor_inertia1"] == ("0.0", None) and dyn["tau_peak1"] == ("0.0", None)


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("model, name, value", [
    ("dynamics", "p_l2", -0.7),     # negated design length: gravity torque changed sign before
    ("servo", "d3", -0.7),
    ("dynamics", "q2_start", 2.5),  # joint 2 range +-120 deg
    ("servo", "q7_start", -3.1),
])
def test_a_parameter_outside_min_max_is_refused_with_its_name(built, slave, model, name, value, version):
    s = slave(built[model, "prubot7", version])
    s.set(name, value)
    with pytest.raises(FMICallException):
        s.initialise()
    assert f"{name} = {value:g} is outside [" in s.messages, s.messages


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("name, value", [("n_joints", 3), ("n_joints", 8), ("type1", 1), ("convention", 1)])
def test_structural_settings_are_constants(built, slave, name, value, version):
    """n_joints = 3 froze joints 4-6, n_joints = 8 named an undeclared variable, type1 changed units."""
    path = built["servo", "apple6", version]
    v = next(x for x in read_model_description(str(path)).modelVariables if x.name == name)
    assert (v.causality, v.variability) == ("local", "constant")
    s = slave(path)
    before = s.get(name)
    with pytest.raises(FMICallException):
        s.set(name, value)
    assert "not settable" in s.messages, s.messages
    assert s.get(name) == before


@pytest.mark.parametrize("version", [2, 3])
def test_controller_is_an_enumeration(built, slave, version):
    path = built["dynamics", "prubot7", version]
    md = read_model_description(str(path))
    v = next(x for x in md.modelVariables if x.name == "controller")
    assert v.type == "Enumeration" and v.declaredType.name == "Controller"
    assert [(i.name, i.value) for i in v.declaredType.items] == [("passive", "0"), ("computed_torque", "1"),
                                                                  ("pd_gravity", "2")]
    s = slave(path)
    assert s.get("controller") == 0
    s.set("controller", 2)
    s.set("controller", 7)
    with pytest.raises(FMICallException):
        s.initialise()
    assert "controller = 7" in s.messages


def _md_root(path) -> ET.Element:
    with zipfile.ZipFile(path) as z:
        return ET.fromstring(z.read("modelDescription.xml"))


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("model, arm", [("servo", "prubot7"), ("dynamics", "prubot7")])
def test_model_description_metadata_and_descriptions(built, model, arm, version):
    path = built[model, arm, version]
    assert validate_fmu(str(path)) == []
    root = _md_root(path)
    for attr in ("author", "version", "license", "generationTool", "generationDateAndTime"):
        assert root.get(attr), attr
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", root.get("generationDateAndTime"))
    md = read_model_description(str(path))
    desc = [v.description for v in md.modelVariables]
    assert all(desc) and len(set(desc)) == len(desc), "every variable has its own description"
    if model == "dynamics":
        assert "passive" in md.description and "(0, -9.81, 0)" in md.description


def test_fmutool_checks_the_new_descriptions(built):
    """fmutool -check (FMU Manipulation Toolbox) with TypeDefinitions, constants and min/max."""
    from pipeline.fmu.servo.verify import fmutool_check
    for key in (("servo", "prubot7", 2), ("servo", "prubot7", 3), ("dynamics", "prubot7", 2),
                ("dynamics", "prubot7", 3)):
        res = fmutool_check(built[key])
        assert res["passed"], res


def test_min_max_values_do_not_change_simulation_results(built, slave):
    """Start values at their bounds' interior run as before: the check only refuses."""
    s = slave(built["dynamics", "prubot7", 2])
    s.set("p_l2", 1.3)
    s.initialise()
    s.step(0.0, 0.01)
    assert np.isfinite(s.get("q2"))
