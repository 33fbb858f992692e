"""Arm files: every shipped file loads; every kind of broken file gives a named error."""
import math

import numpy as np
import pytest

from casadi_models import ArmFileError, available_arms, load_arm


def test_shipped_arms_load():
    assert set(available_arms()) >= {"tomato7", "prrpr", "apple6", "prubot7", "prubot_arm4"}
    for name in available_arms():
        arm = load_arm(name)
        lo, hi = arm.joint_limits()
        assert np.all(lo < hi)


def test_units_converted_once():
    tomato = load_arm("tomato7")
    assert tomato.p0 == pytest.approx([0.3415, 0.394, 0.366, 0.4003])
    assert tomato.joint_limits()[1][0] == pytest.approx(math.radians(170))
    assert tomato.mount_height == pytest.approx(0.653)
    prrpr = load_arm("prrpr")
    assert prrpr.joint_types == "PRRPR"
    # Prismatic limits are lengths and may be design variables (d1max, d4max).
    lo, hi = prrpr.joint_limits(prrpr.design_vector({"d1max": 0.953149, "d4max": 0.63232}))
    assert hi[0] == pytest.approx(0.953149) and hi[3] == pytest.approx(0.63232)
    assert hi[1] == pytest.approx(math.pi / 2)


@pytest.mark.parametrize("mutate, fieldname, allowed", [
    (lambda d: d.pop("joints"), "joints", "missing"),
    (lambda d: d.pop("convention"), "convention", "missing"),
    (lambda d: d.update(convention="craig"), "convention", "standard"),
    (lambda d: d["joints"][2].__setitem__(0, "S"), "joints[2].type", "['R', 'P']"),
    (lambda d: d["joints"][1].__setitem__(5, 200), "joints[1].lower", "must be <"),
    (lambda d: d["joints"][3].pop(), "joints[3]", "expected 7"),
    (lambda d: d["joints"][0].__setitem__(2, "ninety"), "joints[0].alpha", "number or a design variable"),
    (lambda d: d["joints"][0].__setitem__(3, float("nan")), "joints[0].d", "finite number"),
    (lambda d: d["units"].update(length="inch"), "units.length", "['m', 'mm', 'cm']"),
    (lambda d: d["design_variables"]["d1"].update(lower=700), "design_variables.d1.lower", "must be < upper"),
    (lambda d: d.update(colour="red"), "colour", "unknown field"),
    (lambda d: d["joints"][0].__setitem__(4, "d3"), "joints[0].theta", "angle"),
])
def test_broken_arm_file_names_field(arm_yaml, write_yaml, mutate, fieldname, allowed):
    data = arm_yaml("tomato7")
    mutate(data)
    path = write_yaml(data)
    with pytest.raises(ArmFileError) as info:
        load_arm(path)
    msg = str(info.value)
    assert str(path) in msg
    assert f"field '{fieldname}'" in msg
    assert allowed in msg


def test_missing_arm_file_lists_shipped_arms():
    with pytest.raises(ArmFileError, match="shipped arms"):
        load_arm("no_such_arm")


def test_design_limit_must_hold_over_design_box(arm_yaml, write_yaml):
    data = arm_yaml("prrpr")
    data["design_variables"]["d1max"]["lower"] = -10  # upper limit could fall below lower 0
    with pytest.raises(ArmFileError, match=r"joints\[0\].lower"):
        load_arm(write_yaml(data))
