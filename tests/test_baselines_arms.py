"""Commercial arm files (UR5e, iiwa14, Panda): published numbers, known postures, tool mounting."""
import numpy as np
import pytest

from casadi_models import load_arm
from casadi_models.kinematics import build_kinematics, kinematics
from pipeline.baselines.mounting import arm_section, mount_tool
from pipeline.arms.dh_reference import dh_product
from pipeline.toolkit.sampling import rng_from, sample_joints


@pytest.mark.parametrize("name, position_mm, z_axis", [
    # UR's DH article: flange at (a2 + a3, -(d4 + d6), d1 - d5) at q = 0, z along -y0
    ("ur5e", (-817.2, -232.9, 62.8), (0, -1, 0)),
    # KUKA's candle posture: straight up, 360 + 420 + 400 + 126 mm
    ("iiwa14", (0.0, 0.0, 1306.0), (0, 0, 1)),
    # Franka: a7 = 88 mm forward, 333 + 316 + 384 - 107 mm up, flange facing down
    ("panda", (88.0, 0.0, 926.0), (0, 0, -1)),
])
def test_zero_posture_matches_published_geometry(name, position_mm, z_axis):
    kin = kinematics(name)
    T = kin.fk(np.zeros((1, kin.n)), kin.arm.p0)[0]
    assert T[:3, 3] * 1e3 == pytest.approx(position_mm, abs=1e-9)
    assert T[:3, 2] == pytest.approx(z_axis, abs=1e-12)


def test_published_joint_ranges():
    lo, hi = load_arm("iiwa14").joint_limits()
    assert np.degrees(hi) == pytest.approx([170, 120, 170, 120, 170, 120, 175])
    assert np.all(np.degrees(load_arm("ur5e").joint_limits()[1]) == pytest.approx(360))
    lo, hi = load_arm("panda").joint_limits()
    # Franka publishes radians; the file holds them in degrees to 4 decimals (< 1e-6 rad off)
    assert hi == pytest.approx([2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973], abs=1e-6)
    assert lo == pytest.approx([-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973], abs=1e-6)


@pytest.mark.parametrize("name", ["ur5e", "iiwa14", "panda"])
def test_fk_matches_independent_dh_product(name):
    kin = kinematics(name)
    Q = sample_joints(kin.arm, 20, rng_from(1, "test", name))
    ref = np.array([dh_product(kin.arm, q) for q in Q])
    assert np.max(np.abs(kin.fk(Q, kin.arm.p0) - ref)) < 1e-12


def test_mounted_tool_extends_flange_along_z(tmp_path):
    path = mount_tool("panda", 0.175, tmp_path / "panda.yaml")
    bare, tooled = kinematics("panda"), kinematics(str(path))
    Q = sample_joints(bare.arm, 10, rng_from(2, "test"))
    Tb, Tt = bare.fk(Q, bare.arm.p0), tooled.fk(Q, tooled.arm.p0)
    assert Tt[:, :3, 3] == pytest.approx(Tb[:, :3, 3] + 0.175 * Tb[:, :3, 2], abs=1e-12)
    assert load_arm(path).tool_d == pytest.approx(0.107 + 0.175)
    with pytest.raises(ValueError, match="end-effector length of ur5e"):
        mount_tool("ur5e", -0.1, tmp_path / "bad.yaml")


def test_iiwa_arm_section_reaches_the_wrist_centre():
    arm = load_arm("iiwa14")
    sec = build_kinematics(arm_section(arm, 5, 0.0))
    full = kinematics("iiwa14")
    Q = sample_joints(arm, 10, rng_from(3, "test"))
    P = sec.fk(Q[:, :5], sec.arm.p0)[:, :3, 3]
    T = full.fk(Q, full.arm.p0)
    # wrist centre = flange - d7 z_flange, within d3 + d5 of the shoulder
    assert P == pytest.approx(T[:, :3, 3] - 0.126 * T[:, :3, 2], abs=1e-12)
    assert np.all(np.linalg.norm(P - [0, 0, 0.36], axis=1) <= 0.82 + 1e-12)
    with pytest.raises(ValueError, match="allowed \\[1, 7\\]"):
        arm_section(arm, 8, 0.0)
