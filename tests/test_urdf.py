"""URDF out and in: exported arms read back by yourdfpy and pinocchio; a shipped URDF arm."""
import re

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy

from casadi_models import ArmFileError, available_arms, build_kinematics, load_arm
from casadi_models.dynamics import build_dynamics
from casadi_models.urdf import load_urdf_arm, matrix_rpy, rpy_matrix, write_urdf
from pipeline.arms.urdf_check import check_urdf, chosen_design


def _states(arm, n, seed):
    rng = np.random.default_rng(seed)
    lo, hi = arm.joint_limits()
    return lo + (hi - lo) * rng.random((n, arm.n)), rng.uniform(-2, 2, (n, arm.n)), rng.uniform(-4, 4, (n, arm.n))


@pytest.mark.parametrize("name", available_arms())
def test_exported_urdf_fk_matches_yourdfpy(name, tmp_path):
    arm = load_arm(name)
    lo, hi = arm.design_bounds
    p = (lo + hi) / 2 if arm.design_variables else arm.p0
    path = write_urdf(arm, tmp_path / f"{name}.urdf", p)
    robot = yourdfpy.URDF.load(str(path), load_meshes=False, build_collision_scene_graph=False)
    q = _states(arm, 8, 1)[0]
    T = build_kinematics(arm).fk(q, p)
    for k in range(len(q)):
        robot.update_cfg(dict(zip(robot.actuated_joint_names, q[k])))
        assert np.abs(robot.get_transform("tool", "base_link") - T[k]).max() < 1e-12
    # limits and inertials are in the file
    assert [j.limit.upper for j in robot.robot.joints if j.type != "fixed"] == pytest.approx(arm.joint_limits(p)[1])
    assert sum(l.inertial.mass for l in robot.robot.links if l.inertial) > 0


def test_shipped_panda_urdf_is_an_arm_for_kinematics_and_dynamics():
    """casadi_models/arms/panda.urdf (Franka's joint frames, general transforms) = panda.yaml (DH)."""
    urdf, dh = load_arm("panda.urdf"), load_arm("panda")
    assert urdf.convention == "general" and urdf.n == 7
    assert np.allclose(urdf.joint_limits()[0], dh.joint_limits()[0], atol=1e-4)
    q, qd, qdd = _states(dh, 10, 2)
    assert np.abs(build_kinematics(urdf).fk(q) - build_kinematics(dh).fk(q)).max() < 1e-12
    assert np.abs(build_kinematics(urdf).jacobian(q) - build_kinematics(dh).jacobian(q)).max() < 1e-12
    tau_urdf = build_dynamics(urdf, coriolis=False).rnea(q, qd, qdd)
    tau_dh = build_dynamics(dh, coriolis=False).rnea(q, qd, qdd)
    assert np.abs(tau_urdf - tau_dh).max() < 1e-9
    # and pinocchio reading the same URDF file directly
    model = pin.buildModelFromUrdf(urdf.path)
    data = model.createData()
    for k in range(len(q)):
        assert np.abs(pin.rnea(model, data, q[k], qd[k], qdd[k]) - tau_urdf[k]).max() < 1e-9
    assert [m.peak_torque for m in urdf.dynamics.motors] == [87] * 4 + [12] * 3


def test_urdf_round_trip_keeps_dynamics(tmp_path):
    """Export a design of a construction-model arm, import it as a general arm: same FK and torques."""
    arm = load_arm("prrpr")
    p = arm.design_vector({"d1max": 0.95, "d4max": 0.63})
    back = load_urdf_arm(write_urdf(arm, tmp_path / "prrpr.urdf", p), tip_link="tool")
    assert back.joint_types == "PRRPR"
    q, qd, qdd = _states(back, 6, 3)
    assert np.abs(build_kinematics(back).fk(q) - build_kinematics(arm).fk(q, p)).max() < 1e-12
    tau = build_dynamics(arm, coriolis=False).rnea(q, qd, qdd, p)
    assert np.abs(build_dynamics(back, coriolis=False).rnea(q, qd, qdd) - tau).max() < 1e-9 * np.abs(tau).max()


def test_fixed_joints_merge_into_the_moving_body(tmp_path):
    """A link on a fixed joint adds its mass to the body before it (parallel-axis theorem)."""
    text = """<robot name="r"><link name="a"/>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 1 0"/>
        <limit lower="-1" upper="1" effort="5" velocity="2"/></joint>
      <link name="b"><inertial><mass value="2"/><inertia ixx="1e-3" iyy="1e-3" izz="1e-3"/></inertial></link>
      <joint name="f" type="fixed"><parent link="b"/><child link="c"/><origin xyz="0.5 0 0"/></joint>
      <link name="c"><inertial><mass value="1"/><inertia ixx="1e-3" iyy="1e-3" izz="1e-3"/></inertial></link>
    </robot>"""
    path = tmp_path / "r.urdf"
    path.write_text(text)
    arm = load_arm(path)
    body = arm.dynamics.links[0]
    assert body.mass == 3 and body.com == pytest.approx((0.5 / 3, 0, 0))
    assert arm.origins[-1].xyz == pytest.approx([0.5, 0, 0])  # the tool is link c
    # holding torque about +y of 3 kg at x = 1/6 m under gravity -z: tau = -m g x
    tau = build_dynamics(arm, coriolis=False).gravity([0.0])
    assert tau == pytest.approx([-3 * 9.81 * 0.5 / 3])


@pytest.mark.parametrize("snippet, where", [
    ('<mass value="-1"/><inertia ixx="1" iyy="1" izz="1"/>', "link[b].inertial"),
    ('<mass value="1"/><inertia ixx="1" iyy="1" izz="3"/>', "link[b].inertial"),
])
def test_bad_urdf_inertial_names_link(tmp_path, snippet, where):
    text = f"""<robot name="r"><link name="a"/>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/><limit lower="-1" upper="1"/></joint>
      <link name="b"><inertial>{snippet}</inertial></link></robot>"""
    path = tmp_path / "bad.urdf"
    path.write_text(text)
    with pytest.raises(ArmFileError, match=rf"field '{where.replace('[', '.').replace(']', '.')}"):
        load_arm(path)


def test_rpy_round_trip():
    rng = np.random.default_rng(0)
    for rpy in rng.uniform(-3, 3, (20, 3)):
        R = rpy_matrix(rpy)
        assert np.allclose(rpy_matrix(matrix_rpy(R)), R, atol=1e-12)


def test_codesign_chosen_design_reader():
    arm = load_arm("tomato7")
    row = {"d1_mm": 120.0, "d3_mm": 400.0, "d5_mm": 380.0, "d7_mm": 290.0, "reachability": 0.9}
    assert chosen_design("codesign", {"chosen": row}, arm) == pytest.approx(
        {"d1": 0.12, "d3": 0.4, "d5": 0.38, "d7": 0.29})
    with pytest.raises(ValueError, match="known"):
        chosen_design("apple_pick", {})


def test_check_urdf_of_a_chosen_design(tmp_path):
    design = chosen_design("tomato_harvest", {"chosen": {"d1": 123.6, "d3": 411.4, "d5": 400.7, "d7": 277.4}})
    out = check_urdf("tomato7", tmp_path / "t.urdf", n_random=5, tolerance_m=1e-9, torque_tolerance_rel=1e-9,
                     seed=1, design=design, label="tomato_harvest")
    assert out["passed"] and out["design"]["d3"] == pytest.approx(0.4114)
    assert max(out["fk_max_error"].values()) < 1e-12


def test_ik_engine_solves_the_urdf_arm():
    """The batched IK engine runs unchanged on general (URDF) joint transforms."""
    from casadi_models.ik import pose_errors, solve_ik
    from casadi_models.kinematics import kinematics
    from pipeline.ik.baselines import reachable_targets
    kin = kinematics("panda.urdf")
    T, _ = reachable_targets(kin, 100, seed=3)
    res = solve_ik(kin, T, seed=1)
    pos, rot = pose_errors(kin, res.q, T)
    assert res.success.mean() >= 0.99
    assert (pos[res.success] <= 1e-6).all()


INERTIAL_ARMS = [a for a in available_arms() if load_arm(a).dynamics is not None]
DYNAMIC_ARMS = [a for a in INERTIAL_ARMS if load_arm(a).dynamics.motors]   # with motors


@pytest.mark.parametrize("name", INERTIAL_ARMS)
def test_exported_urdf_carries_the_gravity_direction(name, tmp_path):
    """A URDF user with the usual gravity (-9.81 along the root's z: pinocchio's default) gets the
    arm file's gravity torques; before, prubot7 (gravity -y0) was off by 164 N m."""
    arm = load_arm(name)
    path = write_urdf(arm, tmp_path / f"{name}.urdf")
    model = pin.buildModelFromUrdf(str(path))
    assert np.allclose(model.gravity.linear, [0, 0, -9.81])   # not set: the URDF convention
    data = model.createData()
    q = _states(arm, 6, 4)[0]
    g = build_dynamics(arm, coriolis=False).gravity(q)
    ref = np.array([pin.computeGeneralizedGravity(model, data, qk) for qk in q])
    assert np.abs(ref - g).max() <= 1e-9 * max(1.0, np.abs(g).max())
    back = load_urdf_arm(path, tip_link="tool")
    assert back.dynamics.gravity == pytest.approx(arm.dynamics.gravity, abs=1e-12)
    assert np.abs(build_dynamics(back, coriolis=False).gravity(q) - g).max() <= 1e-9 * max(1.0, np.abs(g).max())


def test_prubot7_base_is_turned_so_that_world_minus_z_is_its_gravity(tmp_path):
    import xml.etree.ElementTree as ET
    root = ET.parse(write_urdf(load_arm("prubot7"), tmp_path / "p.urdf")).getroot()
    j = root.find("joint[@name='world_to_base']")
    assert j.find("parent").get("link") == "world" and j.find("child").get("link") == "base_link"
    R = rpy_matrix([float(x) for x in j.find("origin").get("rpy").split()])
    assert R @ np.array([0, -9.81, 0]) == pytest.approx([0, 0, -9.81])


@pytest.mark.parametrize("name", DYNAMIC_ARMS)
def test_transmissions_round_trip(name, tmp_path):
    """Gear ratio, rotor inertia, rated and peak torque, speed and friction: arm file -> URDF -> arm."""
    arm = load_arm(name)
    path = write_urdf(arm, tmp_path / f"{name}.urdf")
    back = load_urdf_arm(path, tip_link="tool")
    assert back.dynamics.motors == arm.dynamics.motors
    # the ros_control layout: one SimpleTransmission per joint, the reduction in its actuator
    import xml.etree.ElementTree as ET
    tr = ET.parse(path).getroot().findall("transmission")
    assert [t.find("joint").get("name") for t in tr] == [f"joint{i + 1}" for i in range(arm.n)]
    assert all(t.findtext("type") == "transmission_interface/SimpleTransmission" for t in tr)
    assert [float(t.find("actuator").findtext("mechanicalReduction")) for t in tr] == [
        m.gear_ratio for m in arm.dynamics.motors]


@pytest.mark.parametrize("snippet, where", [
    ("<mechanicalReduction>fast</mechanicalReduction>", "transmission[t1].actuator.mechanicalReduction"),
    ("<mechanicalReduction>-3</mechanicalReduction>", "transmission[t1].actuator.mechanicalReduction"),
    ("<rotorInertia>-1e-6</rotorInertia>", "transmission[t1].actuator.rotorInertia"),
    ('<motorLimits peakTorque="0"/>', "transmission[t1].actuator.motorLimits.peakTorque"),
])
def test_bad_transmission_names_its_field(tmp_path, snippet, where):
    text = f"""<robot name="r"><link name="a"/>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/><limit lower="-1" upper="1" effort="5" velocity="2"/></joint>
      <link name="b"><inertial><mass value="1"/><inertia ixx="1e-3" iyy="1e-3" izz="1e-3"/></inertial></link>
      <transmission name="t1"><type>transmission_interface/SimpleTransmission</type><joint name="j"/>
        <actuator name="m1">{snippet}</actuator></transmission></robot>"""
    path = tmp_path / "bad.urdf"
    path.write_text(text)
    with pytest.raises(ArmFileError, match=rf"field '{re.escape(where)}"):
        load_arm(path)
