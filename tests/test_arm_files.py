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
    (lambda d: d["collision"].update(link_radius=900), "collision.link_radius", "2 to 500 mm"),
    (lambda d: d["collision"].update(link_radii=[40, 40]), "collision.link_radii", "one radius per joint (7)"),
    (lambda d: d["collision"]["end_effector"].update(tip=300), "collision.end_effector.tip", "0 to the length"),
    (lambda d: d["collision"].pop("end_effector"), "collision.end_effector", "radius"),
    (lambda d: d["collision"].update(ignore_pairs=[["link1", "elbow"]]), "collision.ignore_pairs[0]", "two of"),
    (lambda d: d["collision"].update(colour="red"), "collision.colour", "unknown field"),
    (lambda d: d["collision"].update(always_colliding={"fraction": 0.3}), "collision.always_colliding.fraction",
     "0.5 to 1"),
    (lambda d: d["collision"].update(always_colliding={"samples": 2.5}), "collision.always_colliding.samples",
     "an integer 0 to 100000"),
    (lambda d: d["collision"].update(always_colliding={"rate": 1}), "collision.always_colliding.rate", "unknown field"),
    (lambda d: d["collision"].update(always_colliding=True), "collision.always_colliding", "a mapping of"),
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


# --- issue 10: units that cannot be right, YAML that is not one mapping --------------

def test_table_in_mm_declared_as_m_is_refused_with_the_implied_reach(arm_yaml, write_yaml):
    data = arm_yaml("tomato7")
    data["units"]["length"] = "m"
    with pytest.raises(ArmFileError) as info:
        load_arm(write_yaml(data))
    msg = str(info.value)
    assert "field 'units.length'" in msg and "reach of up to 2100 m" in msg and "lengths in mm" in msg


def test_table_in_m_declared_as_mm_is_refused(arm_yaml, write_yaml):
    data = arm_yaml("ur5e")
    for row in data["joints"]:
        row[1], row[3] = row[1] / 1000, row[3] / 1000
    data["units"]["length"] = "mm"
    with pytest.raises(ArmFileError, match=r"reach of up to 0.00131.* m \(1.31.* mm as written\).*lengths in m "):
        load_arm(write_yaml(data))


def test_degrees_declared_as_rad_are_refused(arm_yaml, write_yaml):
    data = arm_yaml("apple6")
    data["units"]["angle"] = "rad"
    with pytest.raises(ArmFileError, match=r"field 'joints\[0\]\.\w+': .* rad is more than one turn.*in deg\?"):
        load_arm(write_yaml(data))


def test_implied_reach_bounds_the_tool_distance():
    from casadi_models import kinematics
    from casadi_models.arm import implied_reach
    rng = np.random.default_rng(3)
    for name in ("apple6", "prrpr", "tomato7"):
        arm = load_arm(name)
        lo, hi = arm.joint_limits()
        F = kinematics(name).frames(rng.uniform(lo, hi, size=(500, arm.n)))  # base ... tool
        d = np.linalg.norm(F[:, -1, :3, 3] - F[:, 0, :3, 3], axis=1)
        assert 0.3 * implied_reach(arm) < d.max() <= implied_reach(arm) + 1e-9


@pytest.mark.parametrize("text, problem", [
    ("name: a\nname: b\n", "line 2: duplicate key 'name' (first given on line 1)"),
    ("", "empty file"),
    ("- [R, 0, 0, 0, 0, -1, 1]\n", "line 1: the top level is a list"),
    ("name: a\njoints: [[R, 0\n", "line 3: not valid YAML"),
])
def test_arm_file_yaml_errors_name_file_and_line(tmp_path, text, problem):
    p = tmp_path / "arm.yaml"
    p.write_text(text)
    with pytest.raises(ArmFileError) as info:
        load_arm(p)
    assert str(p) in str(info.value) and problem in str(info.value), str(info.value)


def test_collision_radii_from_block_construction_or_default():
    from casadi_models.arm import DEFAULT_LINK_RADIUS_M
    t = load_arm("tomato7").collision_model()
    assert t.source.startswith("assumption") and t.radii == (0.04,) * 7
    assert (t.end_effector_radius, t.end_effector_length, t.end_effector_tip) == pytest.approx((0.03, 0.175, 0.05))
    a = load_arm("apple6").collision_model()   # no block: the 80 mm construction tubes
    assert a.source == "construction tubes" and a.radii == (0.04,) * 6
    u = load_arm("ur5e").collision_model()     # published inertials, no tubes: the stated default
    assert u.source == "default" and u.radii == (DEFAULT_LINK_RADIUS_M,) * 6
