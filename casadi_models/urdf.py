"""URDF out and in: any arm as URDF with inertials and limits; a URDF serial chain as an arm.

Export (:func:`arm_to_urdf`): one link per body, named ``link1..linkn`` between
``base_link`` and ``tool``.

Gravity (the convention of these URDFs): URDF has no gravity element and every URDF
tool (pinocchio, MuJoCo, Gazebo, Drake) takes gravity as -9.81 m/s^2 along the root
link's z. The root is therefore a link ``world`` and a fixed joint ``world_to_base``
rotates ``base_link`` (the arm file's base frame) so that the world's -z is the
direction of the arm file's gravity: a tool that assumes -z gravity gets the model's
torques (prubot7: gravity -y0 in the base frame, so base_link is turned +90 deg about x).
The magnitude is the URDF tools' 9.81 m/s^2; :func:`arm_to_urdf` refuses another one.

Motors: a ``<transmission>`` per actuated joint (``transmission_interface/SimpleTransmission``,
the ros_control layout) whose actuator gives ``mechanicalReduction`` (the gear ratio,
motor turns per joint turn), ``rotorInertia`` (kg m^2, motor side; reflected as
ratio^2 * inertia) and ``motorLimits`` (``ratedTorque``, ``peakTorque`` [N m or N] and
``maxSpeed`` [rad/s or m/s], joint side like the arm file's motor block). The joint's
``<limit effort velocity>`` are the peak torque and maximum speed, its ``<dynamics
damping friction>`` the viscous and Coulomb friction. For the modified (Craig) convention and URDF arms each link
frame is the joint's frame; the standard convention moves the frame before the joint's
rotation ``Rz(q)`` (``B_i = Tz(d) Tx(a) Rx(alpha)`` goes into the next joint's origin),
because a URDF joint rotates about an axis through its own frame origin.

Import (:func:`load_urdf_arm`): the chain from the root link to a tip link; fixed joints
are merged into the next joint's origin (or into the tool transform after the last
joint) and their links' inertials into the moving body. When the chain passes through a
link named ``base_link`` (the ``base_link`` argument) by fixed joints only, that link is
the arm's base frame (the frame of the kinematics); gravity is always the URDF
convention, -9.81 m/s^2 along the root's z, expressed in the base frame. Transmissions
give the motors (gear ratio, rotor inertia, rated and peak torque, speed, friction). The arm has ``convention
"general"``: each joint has an origin (4x4, parent link to joint frame) and an axis;
the kinematics and dynamics cores evaluate these general transforms directly.
"""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import numpy as np

from .arm import Arm, ArmFileError, Joint
from .inertia import Dynamics, LinkInertial, Motor, check_inertia, numeric_bodies

GRAVITY = (0.0, 0.0, -9.81)   # the URDF tools' gravity, in the root (world) frame
G0 = 9.81
WORLD_LINK = "world"
BASE_JOINT = "world_to_base"
TRANSMISSION_TYPE = "transmission_interface/SimpleTransmission"
HARDWARE_INTERFACE = "hardware_interface/EffortJointInterface"


@dataclass(frozen=True)
class JointOrigin:
    """A general joint: ``T`` parent link -> joint frame (4x4 row-major tuple) and the unit ``axis``."""

    T: tuple
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)

    @property
    def matrix(self) -> np.ndarray:
        return np.array(self.T, dtype=float).reshape(4, 4)

    @property
    def xyz(self) -> np.ndarray:
        return self.matrix[:3, 3]


# ------------------------------------------------------------------ small geometry
def rpy_matrix(rpy: Sequence[float]) -> np.ndarray:
    """URDF rotation Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = (float(v) for v in rpy)
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def matrix_rpy(R: np.ndarray) -> tuple[float, float, float]:
    """Roll, pitch, yaw of a rotation matrix (inverse of :func:`rpy_matrix`)."""
    sp = -R[2, 0]
    if abs(sp) < 1 - 1e-12:
        return math.atan2(R[2, 1], R[2, 2]), math.asin(sp), math.atan2(R[1, 0], R[0, 0])
    # gimbal lock: put the whole rotation about z into yaw with roll 0
    return 0.0, math.copysign(math.pi / 2, sp), math.atan2(-R[0, 1], R[1, 1])


def homogeneous(R: np.ndarray | None = None, p: Sequence[float] | None = None) -> np.ndarray:
    T = np.eye(4)
    if R is not None:
        T[:3, :3] = R
    if p is not None:
        T[:3, 3] = p
    return T


def _rx(a): return homogeneous(rpy_matrix((a, 0, 0)))
def _rz(a): return homogeneous(rpy_matrix((0, 0, a)))
def _tx(a): return homogeneous(p=(a, 0, 0))
def _tz(d): return homogeneous(p=(0, 0, d))


# ------------------------------------------------------------------------- export
def _dh_layout(arm: Arm, p: np.ndarray) -> tuple[list[np.ndarray], list[np.ndarray], np.ndarray]:
    """Joint origins (parent link -> joint frame), body frames' offsets from the link frames
    (link frame -> DH frame i, where the inertials are given) and the tool transform."""
    r = lambda e: arm.resolve(e, p)  # noqa: E731
    origins, offsets = [], []
    if arm.convention == "general":
        origins = [o.matrix for o in arm.origins[:-1]]
        return origins, [np.eye(4)] * arm.n, arm.origins[-1].matrix
    if arm.convention == "modified":
        for j in arm.joints:
            origins.append(_rx(r(j.alpha)) @ _tx(r(j.a)) @ _rz(r(j.theta)) @ _tz(r(j.d)))
            offsets.append(np.eye(4))
        return origins, offsets, _tz(arm.tool_d)
    prev = np.eye(4)
    for j in arm.joints:
        if j.type == "R":
            origins.append(prev @ _rz(r(j.theta)))
            B = _tz(r(j.d)) @ _tx(r(j.a)) @ _rx(r(j.alpha))
        else:
            origins.append(prev @ _rz(r(j.theta)) @ _tz(r(j.d)))
            B = _tx(r(j.a)) @ _rx(r(j.alpha))
        offsets.append(B)
        prev = B
    return origins, offsets, prev @ _tz(arm.tool_d)


def gravity_rotation(gravity: Sequence[float]) -> np.ndarray:
    """The rotation R (world <- base) with R g_hat = -z: the smallest one (identity for gravity -z)."""
    g = np.asarray(gravity, float)
    n = np.linalg.norm(g)
    if not n > 0:
        raise ValueError(f"gravity {tuple(g)} has no direction")
    a, b = g / n, np.array([0.0, 0.0, -1.0])
    v, c = np.cross(a, b), float(np.dot(a, b))
    if c < -1 + 1e-12:   # gravity +z: half a turn about x
        return np.diag([1.0, -1.0, -1.0])
    K = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    R = np.eye(3) + K + K @ K / (1 + c)
    R[np.abs(R) < 1e-15] = 0.0
    return R


def _axis(arm: Arm, i: int) -> np.ndarray:
    return np.asarray(arm.origins[i].axis, float) if arm.convention == "general" else np.array([0.0, 0.0, 1.0])


def _origin_xml(parent: ET.Element, T: np.ndarray) -> None:
    rpy = matrix_rpy(T[:3, :3])
    ET.SubElement(parent, "origin", xyz=_fmt(T[:3, 3]), rpy=_fmt(rpy, 15))


def _num(x: float) -> str:
    """A number written to read back exactly (motor data round trip)."""
    return repr(float(x) + 0.0)


def _fmt(values, digits: int = 12) -> str:
    return " ".join(f"{float(v) + 0.0:.{digits}g}" for v in values)  # + 0.0: no "-0"


def arm_to_urdf(arm: Arm, p: Sequence[float] | None = None) -> str:
    """URDF text of ``arm`` at design vector ``p`` (default p0), with inertials when known."""
    p = arm.p0 if p is None else arm.design_vector(p)
    origins, offsets, tool = _dh_layout(arm, p)
    bodies = numeric_bodies(arm, p) if arm.dynamics is not None else None
    motors = arm.dynamics.motors if arm.dynamics is not None else None
    lo, hi = arm.joint_limits(p)
    robot = ET.Element("robot", name=arm.name)
    robot.append(ET.Comment(f" generated from {Path(arm.path).name or arm.name}; design "
                            f"{dict(zip(arm.design_names, (round(float(v), 9) for v in p)))} (SI) "))
    gravity = arm.dynamics.gravity if arm.dynamics is not None else GRAVITY
    if abs(float(np.linalg.norm(gravity)) - G0) > 1e-9:
        raise ValueError(f"arm {arm.name}: |gravity| = {np.linalg.norm(gravity):g} m/s^2; a URDF carries only "
                         f"the direction (the tools use {G0})")
    robot.append(ET.Comment(
        f" gravity: -z of link {WORLD_LINK} (the URDF tools' convention); joint {BASE_JOINT} rotates base_link "
        f"(the arm file's base frame) so that this is the arm file's gravity {tuple(float(g) for g in gravity)} "
        "m/s^2 in base_link. Motors: <transmission> (mechanicalReduction = gear ratio, rotorInertia kg m^2 "
        "motor side, motorLimits joint side) "))
    ET.SubElement(robot, "link", name=WORLD_LINK)
    ET.SubElement(robot, "link", name="base_link")
    joint = ET.SubElement(robot, "joint", name=BASE_JOINT, type="fixed")
    ET.SubElement(joint, "parent", link=WORLD_LINK)
    ET.SubElement(joint, "child", link="base_link")
    _origin_xml(joint, homogeneous(gravity_rotation(gravity)))
    parent = "base_link"
    for i in range(arm.n):
        link = ET.SubElement(robot, "link", name=f"link{i + 1}")
        if bodies is not None:
            m, c, I = bodies[i]
            B = offsets[i]
            c_l, I_l = B[:3, :3] @ c + B[:3, 3], B[:3, :3] @ I @ B[:3, :3].T
            inertial = ET.SubElement(link, "inertial")
            ET.SubElement(inertial, "origin", xyz=_fmt(c_l), rpy="0 0 0")
            ET.SubElement(inertial, "mass", value=f"{m:.12g}")
            ET.SubElement(inertial, "inertia", **{k: _fmt([0.0 if abs(I_l[a, b]) < 1e-15 else I_l[a, b]]) for k, (a, b) in zip(
                ("ixx", "iyy", "izz", "ixy", "ixz", "iyz"), ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)))})
        joint = ET.SubElement(robot, "joint", name=f"joint{i + 1}",
                              type="revolute" if arm.joints[i].type == "R" else "prismatic")
        ET.SubElement(joint, "parent", link=parent)
        ET.SubElement(joint, "child", link=f"link{i + 1}")
        _origin_xml(joint, origins[i])
        ET.SubElement(joint, "axis", xyz=_fmt(_axis(arm, i)))
        mot = motors[i] if motors else None
        ET.SubElement(joint, "limit", lower=f"{lo[i]:.12g}", upper=f"{hi[i]:.12g}",
                      effort=f"{mot.peak_torque if mot else 0:.12g}",
                      velocity=f"{mot.max_speed if mot else 0:.12g}")
        if mot and (mot.viscous or mot.coulomb):
            ET.SubElement(joint, "dynamics", damping=_num(mot.viscous), friction=_num(mot.coulomb))
        parent = f"link{i + 1}"
    ET.SubElement(robot, "link", name="tool")
    joint = ET.SubElement(robot, "joint", name="tool_joint", type="fixed")
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link="tool")
    _origin_xml(joint, tool)
    for i, mot in enumerate(motors or ()):
        tr = ET.SubElement(robot, "transmission", name=f"transmission{i + 1}")
        ET.SubElement(tr, "type").text = TRANSMISSION_TYPE
        jt = ET.SubElement(tr, "joint", name=f"joint{i + 1}")
        ET.SubElement(jt, "hardwareInterface").text = HARDWARE_INTERFACE
        act = ET.SubElement(tr, "actuator", name=f"motor{i + 1}")
        ET.SubElement(act, "hardwareInterface").text = HARDWARE_INTERFACE
        ET.SubElement(act, "mechanicalReduction").text = _num(mot.gear_ratio)
        ET.SubElement(act, "rotorInertia").text = _num(mot.rotor_inertia)
        ET.SubElement(act, "motorLimits", ratedTorque=_num(mot.rated_torque), peakTorque=_num(mot.peak_torque),
                      maxSpeed=_num(mot.max_speed))
    ET.indent(robot)
    return '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding="unicode") + "\n"


def write_urdf(arm: Arm, path: str | Path, p: Sequence[float] | None = None) -> Path:
    """Write :func:`arm_to_urdf` to ``path`` (folders created)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(arm_to_urdf(arm, p))
    return path


# ------------------------------------------------------------------------- import
def _floats(text: str | None, n: int, default: Sequence[float], path, where) -> np.ndarray:
    if text is None:
        return np.asarray(default, float)
    try:
        v = np.array([float(x) for x in text.split()])
    except ValueError:
        raise ArmFileError(path, where, f"got {text!r}; must be {n} numbers") from None
    if v.size != n or not np.all(np.isfinite(v)):
        raise ArmFileError(path, where, f"got {text!r}; must be {n} finite numbers")
    return v


def _origin(el: ET.Element | None, path, where) -> np.ndarray:
    if el is None:
        return np.eye(4)
    return homogeneous(rpy_matrix(_floats(el.get("rpy"), 3, (0, 0, 0), path, f"{where}.rpy")),
                       _floats(el.get("xyz"), 3, (0, 0, 0), path, f"{where}.xyz"))


def _inertial(link: ET.Element, path) -> tuple[float, np.ndarray, np.ndarray] | None:
    el = link.find("inertial")
    if el is None or el.find("mass") is None:
        return None
    where = f"link[{link.get('name')}].inertial"
    T = _origin(el.find("origin"), path, f"{where}.origin")
    m = float(el.find("mass").get("value", "nan"))
    ie = el.find("inertia")
    vals = [float(ie.get(k, "0")) if ie is not None else 0.0 for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")]
    I = np.array([[vals[0], vals[3], vals[4]], [vals[3], vals[1], vals[5]], [vals[4], vals[5], vals[2]]])
    return m, T[:3, 3].copy(), T[:3, :3] @ I @ T[:3, :3].T


def _merge(parts: list[tuple[float, np.ndarray, np.ndarray]]) -> tuple[float, np.ndarray, np.ndarray]:
    m = sum(x[0] for x in parts)
    c = sum(x[0] * x[1] for x in parts) / m
    I = sum(Ik + mk * (np.dot(ck - c, ck - c) * np.eye(3) - np.outer(ck - c, ck - c)) for mk, ck, Ik in parts)
    return m, c, I


def _chain(joints: list[ET.Element], root: str, tip: str | None) -> list[ET.Element]:
    children: dict[str, list[ET.Element]] = {}
    for j in joints:
        children.setdefault(j.find("parent").get("link"), []).append(j)

    def paths(link):  # every path of joints from link to a leaf
        if link not in children:
            return [[]]
        return [[j] + rest for j in children[link] for rest in paths(j.find("child").get("link"))]

    all_paths = paths(root)
    if tip is not None:
        hits = [pp[:k + 1] for pp in all_paths for k, j in enumerate(pp) if j.find("child").get("link") == tip]
        return hits[0] if hits else []
    moving = lambda pp: sum(j.get("type") != "fixed" for j in pp)  # noqa: E731
    return max(all_paths, key=lambda pp: (moving(pp), len(pp)))


def _number_el(el: ET.Element | None, path, where: str) -> float | None:
    """The number in ``el``'s text (None when absent)."""
    if el is None or el.text is None or not el.text.strip():
        return None
    try:
        v = float(el.text)
    except ValueError:
        raise ArmFileError(path, where, f"got {el.text.strip()!r}; must be a number") from None
    if not math.isfinite(v):
        raise ArmFileError(path, where, f"got {v}; must be finite")
    return v


def _transmissions(root_el: ET.Element, path) -> dict[str, dict[str, float]]:
    """Motor data by joint name from ``<transmission>`` elements (see the module docstring)."""
    out: dict[str, dict[str, float]] = {}
    for tr in root_el.findall("transmission"):
        joints, acts = tr.findall("joint"), tr.findall("actuator")
        if len(joints) != 1 or len(acts) != 1:
            continue  # only simple (one joint, one actuator) transmissions carry a motor
        where = f"transmission[{tr.get('name')}].actuator"
        act = acts[0]
        gear = _number_el(act.find("mechanicalReduction"), path, f"{where}.mechanicalReduction")
        if gear is None:
            gear = _number_el(tr.find("mechanicalReduction"), path, f"transmission[{tr.get('name')}].mechanicalReduction")
        data = {"gear_ratio": 1.0 if gear is None else gear}
        if not data["gear_ratio"] > 0:
            raise ArmFileError(path, f"{where}.mechanicalReduction", f"got {data['gear_ratio']}; must be > 0")
        rotor = _number_el(act.find("rotorInertia"), path, f"{where}.rotorInertia")
        if rotor is not None:
            if rotor < 0:
                raise ArmFileError(path, f"{where}.rotorInertia", f"got {rotor}; must be >= 0")
            data["rotor_inertia"] = rotor
        lim = act.find("motorLimits")
        if lim is not None:
            for key, attr in (("rated_torque", "ratedTorque"), ("peak_torque", "peakTorque"), ("max_speed", "maxSpeed")):
                if lim.get(attr) is not None:
                    try:
                        v = float(lim.get(attr))
                    except ValueError:
                        raise ArmFileError(path, f"{where}.motorLimits.{attr}", f"got {lim.get(attr)!r}; must be a number") from None
                    if not (math.isfinite(v) and v > 0):
                        raise ArmFileError(path, f"{where}.motorLimits.{attr}", f"got {v}; must be finite and > 0")
                    data[key] = v
        out[joints[0].get("name")] = data
    return out


def load_urdf_arm(path: str | Path, tip_link: str | None = None, name: str | None = None,
                  base_link: str = "base_link") -> Arm:
    """A URDF serial chain (root link to ``tip_link``, default the leaf with most joints) as an arm.

    The arm's base frame is ``base_link`` when the chain reaches it from the root by fixed
    joints only (as :func:`arm_to_urdf` writes), else the root link; its gravity is the
    URDF convention (-9.81 m/s^2 along the root's z) in that frame, its motors the
    ``<transmission>`` data (module docstring).
    """
    path = Path(path)
    try:
        root_el = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as exc:
        raise ArmFileError(path, "<file>", f"not a readable URDF: {exc}") from None
    links = {l.get("name"): l for l in root_el.findall("link")}
    joints = root_el.findall("joint")
    childs = {j.find("child").get("link") for j in joints}
    roots = [n for n in links if n not in childs]
    if len(roots) != 1:
        raise ArmFileError(path, "<robot>", f"needs exactly one root link, found {roots}")
    chain = _chain(joints, roots[0], tip_link)
    if tip_link is not None and not chain:
        raise ArmFileError(path, "tip_link", f"link {tip_link!r} not below the root; links: {sorted(links)}")
    R_base = np.eye(3)  # root -> base frame rotation
    for k, j in enumerate(chain):
        if j.get("type") != "fixed":
            break
        if j.find("child").get("link") == base_link:
            for jj in chain[:k + 1]:
                R_base = R_base @ _origin(jj.find("origin"), path, f"joint[{jj.get('name')}].origin")[:3, :3]
            chain = chain[k + 1:]
            break
    gravity = tuple(float(x) + 0.0 for x in R_base.T @ np.asarray(GRAVITY))
    trans = _transmissions(root_el, path)
    arm_joints, origins, motors, bodies = [], [], [], []
    F = np.eye(4)  # pose of the current link in the last moving body's frame
    for j in chain:
        jname, jtype = j.get("name"), j.get("type")
        where = f"joint[{jname}]"
        T = _origin(j.find("origin"), path, f"{where}.origin")
        child = links[j.find("child").get("link")]
        if jtype == "fixed":
            F = F @ T
            ine = _inertial(child, path)
            if ine is not None and bodies:
                m, c, I = ine
                bodies[-1].append((m, F[:3, :3] @ c + F[:3, 3], F[:3, :3] @ I @ F[:3, :3].T))
            continue
        if jtype not in ("revolute", "prismatic", "continuous"):
            raise ArmFileError(path, f"{where}.type", f"got {jtype!r}; allowed: revolute, prismatic, continuous, fixed")
        axis = _floats(j.find("axis").get("xyz") if j.find("axis") is not None else None, 3, (1, 0, 0),
                       path, f"{where}.axis")
        if not np.linalg.norm(axis) > 0:
            raise ArmFileError(path, f"{where}.axis", "must be a non-zero vector")
        lim = j.find("limit")
        if jtype == "continuous":
            lo, hi = -2 * math.pi, 2 * math.pi  # one turn either way (the pipeline needs finite ranges)
        else:
            if lim is None or lim.get("lower") is None or lim.get("upper") is None:
                raise ArmFileError(path, f"{where}.limit", "a revolute or prismatic joint needs lower and upper")
            lo, hi = float(lim.get("lower")), float(lim.get("upper"))
            if not lo < hi:
                raise ArmFileError(path, f"{where}.limit.lower", f"lower {lo} must be < upper {hi}")
        effort = float(lim.get("effort", 0)) if lim is not None else 0.0
        velocity = float(lim.get("velocity", 0)) if lim is not None else 0.0
        dyn = j.find("dynamics")
        damping = float(dyn.get("damping", 0)) if dyn is not None else 0.0
        friction = float(dyn.get("friction", 0)) if dyn is not None else 0.0
        tr = trans.get(jname)
        if tr is not None:
            peak = tr.get("peak_torque", effort)
            speed = tr.get("max_speed", velocity)
            motors.append(Motor(tr["gear_ratio"], tr.get("rated_torque", peak), peak, speed, tr.get("rotor_inertia", 0.0),
                                damping, friction) if peak > 0 and speed > 0 else None)
        else:
            motors.append(Motor(1.0, effort, effort, velocity, 0.0, damping, friction) if effort > 0 and velocity > 0
                          else None)
        arm_joints.append(Joint("P" if jtype == "prismatic" else "R", 0.0, 0.0, 0.0, 0.0, lo, hi))
        origins.append(JointOrigin(tuple((F @ T).reshape(-1)), tuple(axis / np.linalg.norm(axis))))
        F = np.eye(4)
        ine = _inertial(child, path)
        bodies.append([ine] if ine is not None else [])
    if not arm_joints:
        raise ArmFileError(path, "<robot>", "no revolute or prismatic joint on the chain")
    origins.append(JointOrigin(tuple(F.reshape(-1))))
    dynamics = None
    if any(bodies):
        links_inertial = []
        for i, parts in enumerate(bodies):
            parts = [x for x in parts if x[0] > 0]
            if not parts:
                raise ArmFileError(path, f"link[{chain_child(chain, i)}].inertial",
                                   "a moving body without mass (every body needs an inertial when any has one)")
            m, c, I = _merge(parts)
            problem = check_inertia(I, m)
            if problem:
                raise ArmFileError(path, f"link[{chain_child(chain, i)}].inertial", problem)
            links_inertial.append(LinkInertial(m, tuple(c), (I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2])))
        dynamics = Dynamics(gravity, links=tuple(links_inertial),
                            motors=tuple(motors) if all(m is not None for m in motors) else None,
                            source=f"URDF {path.name}")
    return Arm(name=name or root_el.get("name") or path.stem, convention="general", joints=tuple(arm_joints),
               design_variables=(), source=f"URDF {path.name}", path=str(path), dynamics=dynamics,
               origins=tuple(origins))


def chain_child(chain: list[ET.Element], i: int) -> str:
    """Child link name of the i-th moving joint of ``chain``."""
    moving = [j for j in chain if j.get("type") != "fixed"]
    return moving[i].find("child").get("link")
