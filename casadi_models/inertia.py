"""Inertial data of an arm file: link masses, centres of mass, inertias, motors and gears.

The optional ``dynamics`` block of an arm file gives the rigid bodies either

- explicitly (``links``: one row per joint, as published for commercial arms), or
- by a stated construction model (``construction``: aluminium tubes along the DH
  geometry, a motor + gear module on every joint axis, a payload at the tool frame),
  evaluated symbolically so that a link whose length is a design variable gets its
  mass, centre of mass and inertia from that variable.

Body i is the rigid body moved by joint i; its inertial data are expressed in the
frame that moves with joint i (DH frame i in both DH conventions, the child link frame
of a URDF joint). Units in the file are stated (``units``); everything here is SI:
kg, m, kg m^2, N m (N for a prismatic joint), rad/s (m/s). Arm files without a
``dynamics`` block stay valid (kinematics-only arms).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any, Sequence

import casadi as ca
import numpy as np

from .arm import ArmFileError

MASS_UNITS = {"kg": 1.0, "g": 1e-3}
INERTIA_UNITS = {"kg m^2": 1.0, "kg cm^2": 1e-4, "kg mm^2": 1e-6}
MOTOR_COLUMNS = ("gear_ratio", "rated_torque", "peak_torque", "max_speed", "rotor_inertia", "viscous", "coulomb")
FIELDS = {"source", "units", "gravity", "links", "construction", "motor_columns", "motors", "payload", "assumptions"}
MAX_SIZE_M = 0.5  # largest tube or module diameter / module length accepted [m]
# Relative slack of the positive-definiteness and triangle-inequality checks: published
# inertias are rounded to 3-4 digits, so a thin rod's I1 + I2 = I3 may print as 0.9999 I3.
TRIANGLE_SLACK = 1e-3


def _error(path, fieldname: str, problem: str) -> ArmFileError:
    return ArmFileError(path, fieldname, problem)


@dataclass(frozen=True)
class LinkInertial:
    """Mass [kg], centre of mass [m] and inertia about it [kg m^2] (ixx, iyy, izz, ixy, ixz, iyz)."""

    mass: float
    com: tuple[float, float, float]
    inertia: tuple[float, float, float, float, float, float]

    @property
    def I(self) -> np.ndarray:
        return inertia_matrix(self.inertia)


@dataclass(frozen=True)
class Motor:
    """Motor and gear of one joint; torques and speeds on the joint side.

    ``gear_ratio`` motor turns per joint turn (rad per m for a prismatic joint),
    ``rated_torque``/``peak_torque`` [N m or N], ``max_speed`` [rad/s or m/s],
    ``rotor_inertia`` [kg m^2, motor side; reflected as gear_ratio^2 * rotor_inertia],
    ``viscous`` [N m s/rad], ``coulomb`` [N m] joint-side friction (0 when not stated).
    """

    gear_ratio: float
    rated_torque: float
    peak_torque: float
    max_speed: float
    rotor_inertia: float
    viscous: float = 0.0
    coulomb: float = 0.0

    @property
    def reflected_inertia(self) -> float:
        return self.gear_ratio ** 2 * self.rotor_inertia


@dataclass(frozen=True)
class Payload:
    """A mass at the tool frame: end effector plus fruit or cut branch, a solid sphere of ``radius``."""

    mass: float
    com: tuple[float, float, float] = (0.0, 0.0, 0.0)  # in the tool frame [m]
    radius: float = 0.0


@dataclass(frozen=True)
class Module:
    """Motor + gear of a joint as a solid cylinder on the joint axis, carried by the body before it."""

    mass: float
    diameter: float
    length: float


@dataclass(frozen=True)
class Construction:
    """Stated construction model: tubes of ``density`` along the DH geometry plus joint modules."""

    density: float  # kg/m^3
    outer_diameter: float  # m
    wall: float  # m
    modules: tuple[Module, ...]
    stroke_tubes: tuple[bool, ...]  # a prismatic joint's body carries a tube as long as its stroke


@dataclass(frozen=True)
class Dynamics:
    """The validated ``dynamics`` block of an arm file (SI units)."""

    gravity: tuple[float, float, float]
    links: tuple[LinkInertial, ...] | None = None
    construction: Construction | None = None
    motors: tuple[Motor, ...] | None = None
    payload: Payload | None = None
    source: str = ""
    assumptions: tuple[str, ...] = field(default_factory=tuple)

    def section(self, n: int) -> Dynamics:
        """The inertial data of the first ``n`` joints (:func:`section`)."""
        return section(self, n)


def section(dyn: Dynamics, n: int) -> Dynamics:
    """The inertial data of the first ``n`` joints' bodies and motors (unchanged if it has n or fewer).

    A section ends at joint n, so the payload (at the full arm's tool) is left out; a
    construction model keeps its first n joint modules and is evaluated on the section's own
    DH rows (its last link reaching the section's tool point).
    """
    entries = len(dyn.links) if dyn.links is not None else len(dyn.construction.modules)
    if entries <= n:
        return dyn
    c = dyn.construction
    return replace(
        dyn,
        links=dyn.links[:n] if dyn.links is not None else None,
        construction=replace(c, modules=c.modules[:n], stroke_tubes=c.stroke_tubes[:n]) if c is not None else None,
        motors=dyn.motors[:n] if dyn.motors is not None else None,
        payload=None,
        assumptions=dyn.assumptions + (f"Section of the first {n} joints: the bodies beyond and the payload are "
                                       "left out.",),
    )


def inertia_matrix(v: Sequence) -> np.ndarray:
    """3x3 inertia from (ixx, iyy, izz, ixy, ixz, iyz)."""
    ixx, iyy, izz, ixy, ixz, iyz = (float(x) for x in v)
    return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])


def check_inertia(I: np.ndarray, mass: float) -> str | None:
    """Why (m, I) is not a physical rigid body, or None: m > 0, I symmetric positive definite,
    principal moments satisfying the triangle inequality I1 + I2 >= I3."""
    if not mass > 0:
        return f"mass {mass!r} kg must be > 0"
    ev = np.linalg.eigvalsh(0.5 * (I + I.T))
    scale = max(float(np.abs(ev).max()), 1e-300)
    if ev[0] <= 0:
        return f"inertia not positive definite (principal moments {ev.tolist()} kg m^2)"
    if ev[0] + ev[1] < ev[2] * (1 - TRIANGLE_SLACK) - 1e-12 * scale:
        return (f"principal moments {ev.tolist()} kg m^2 break the triangle inequality "
                f"I1 + I2 >= I3 (allowed slack {TRIANGLE_SLACK:g} for rounding)")
    return None


# ---------------------------------------------------------------------------- parsing
def _num(value, path, where, lo=None, lo_open=False, hi=None) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise _error(path, where, f"got {value!r}; must be a finite number")
    v = float(value)
    if lo is not None and (v <= lo if lo_open else v < lo):
        raise _error(path, where, f"got {value!r}; allowed range {'>' if lo_open else '>='} {lo}"
                     + (f" and <= {hi}" if hi is not None else ""))
    if hi is not None and v > hi:
        raise _error(path, where, f"got {value!r}; allowed range <= {hi}")
    return v


def _vec3(value, path, where, scale) -> tuple[float, float, float]:
    if not isinstance(value, list) or len(value) != 3:
        raise _error(path, where, f"got {value!r}; must be a list of 3 numbers")
    return tuple(_num(x, path, f"{where}[{k}]") * scale for k, x in enumerate(value))


def _mapping(value, path, where, allowed: set, required: Sequence = ()) -> dict:
    if not isinstance(value, dict):
        raise _error(path, where, f"must be a mapping with fields {sorted(allowed)}")
    extra = sorted(set(value) - allowed)
    if extra:
        raise _error(path, f"{where}.{extra[0]}", f"unknown field; allowed: {sorted(allowed)}")
    for key in required:
        if key not in value:
            raise _error(path, f"{where}.{key}", f"missing; required: {list(required)}")
    return value


def parse_dynamics(block: Any, joint_types: str, length_scale: float, angle_scale: float, path) -> Dynamics:
    """Validate the ``dynamics`` block of an arm file of joints ``joint_types`` (e.g. "RRP")."""
    block = _mapping(block, path, "dynamics", FIELDS, ("units", "gravity"))
    if ("links" in block) == ("construction" in block):
        raise _error(path, "dynamics", "give exactly one of 'links' (published data) or 'construction' (model)")
    units = _mapping(block["units"], path, "dynamics.units", {"mass", "inertia"}, ("mass",))
    if units["mass"] not in MASS_UNITS:
        raise _error(path, "dynamics.units.mass", f"got {units['mass']!r}; allowed: {list(MASS_UNITS)}")
    ms = MASS_UNITS[units["mass"]]
    inertia_unit = units.get("inertia", "kg m^2")
    if inertia_unit not in INERTIA_UNITS:
        raise _error(path, "dynamics.units.inertia", f"got {inertia_unit!r}; allowed: {list(INERTIA_UNITS)}")
    n = len(joint_types)
    gravity = _vec3(block["gravity"], path, "dynamics.gravity", 1.0)
    if not 0.0 < float(np.linalg.norm(gravity)) < 30.0:
        raise _error(path, "dynamics.gravity", f"|g| = {np.linalg.norm(gravity):.4g} m/s^2; allowed 0 < |g| < 30")
    links = construction = motors = payload = None
    if "links" in block:
        links = _links(block["links"], n, ms, INERTIA_UNITS[inertia_unit], length_scale, path)
    else:
        construction = _construction(block["construction"], joint_types, ms, length_scale, path)
    if "motors" in block:
        motors = _motors(block, joint_types, length_scale, angle_scale, path)
    if "payload" in block:
        p = _mapping(block["payload"], path, "dynamics.payload", {"mass", "com", "radius"}, ("mass",))
        payload = Payload(_num(p["mass"], path, "dynamics.payload.mass", lo=0.0) * ms,
                          _vec3(p.get("com", [0, 0, 0]), path, "dynamics.payload.com", length_scale),
                          _num(p.get("radius", 0), path, "dynamics.payload.radius", lo=0.0) * length_scale)
    assumptions = block.get("assumptions", []) or []
    if not isinstance(assumptions, list) or not all(isinstance(s, str) for s in assumptions):
        raise _error(path, "dynamics.assumptions", "must be a list of sentences")
    return Dynamics(gravity, links, construction, motors, payload, str(block.get("source", "")), tuple(assumptions))


def _links(rows, n, ms, is_, ls, path) -> tuple[LinkInertial, ...]:
    if not isinstance(rows, list) or len(rows) != n:
        raise _error(path, "dynamics.links", f"must list one body per joint ({n}), got "
                     f"{len(rows) if isinstance(rows, list) else type(rows).__name__}")
    out = []
    for i, row in enumerate(rows):
        where = f"dynamics.links[{i}]"
        row = _mapping(row, path, where, {"mass", "com", "inertia"}, ("mass", "com", "inertia"))
        mass = _num(row["mass"], path, f"{where}.mass", lo=0.0, lo_open=True) * ms
        com = _vec3(row["com"], path, f"{where}.com", ls)
        iv = row["inertia"]
        if not isinstance(iv, list) or len(iv) != 6:
            raise _error(path, f"{where}.inertia", f"got {iv!r}; must be [ixx, iyy, izz, ixy, ixz, iyz]")
        inertia = tuple(_num(x, path, f"{where}.inertia[{k}]") * is_ for k, x in enumerate(iv))
        problem = check_inertia(inertia_matrix(inertia), mass)
        if problem:
            raise _error(path, f"{where}.inertia", problem)
        out.append(LinkInertial(mass, com, inertia))
    return tuple(out)


def _construction(c, joint_types, ms, ls, path) -> Construction:
    where = "dynamics.construction"
    c = _mapping(c, path, where, {"density", "tube", "modules", "stroke_tubes"}, ("density", "tube", "modules"))
    density = _num(c["density"], path, f"{where}.density", lo=0.0, lo_open=True)
    if not 100.0 <= density <= 20000.0:
        raise _error(path, f"{where}.density", f"got {density} kg/m^3; allowed 100..20000 (aluminium 2700)")
    tube = _mapping(c["tube"], path, f"{where}.tube", {"outer_diameter", "wall"}, ("outer_diameter", "wall"))
    od = _num(tube["outer_diameter"], path, f"{where}.tube.outer_diameter", lo=0.0, lo_open=True) * ls
    wall = _num(tube["wall"], path, f"{where}.tube.wall", lo=0.0, lo_open=True) * ls
    # a unit slip (mm numbers in a metre file) would give kilometre tubes: keep sizes plausible
    for key, val in (("outer_diameter", od), ("wall", wall)):
        if val > MAX_SIZE_M:
            raise _error(path, f"{where}.tube.{key}", f"{tube[key]} file units = {val:g} m; allowed <= "
                         f"{MAX_SIZE_M} m (check units.length)")
    if wall > od / 2:
        raise _error(path, f"{where}.tube.wall", f"wall {tube['wall']} exceeds half the outer diameter "
                     f"{tube['outer_diameter']} (file units); allowed 0 < wall <= outer_diameter / 2")
    n = len(joint_types)
    rows = c["modules"]
    if not isinstance(rows, list) or len(rows) != n:
        raise _error(path, f"{where}.modules", f"must list one motor + gear module per joint ({n})")
    modules = []
    for i, row in enumerate(rows):
        w = f"{where}.modules[{i}]"
        row = _mapping(row, path, w, {"mass", "diameter", "length"}, ("mass", "diameter", "length"))
        mod = Module(_num(row["mass"], path, f"{w}.mass", lo=0.0, lo_open=True) * ms,
                     _num(row["diameter"], path, f"{w}.diameter", lo=0.0, lo_open=True) * ls,
                     _num(row["length"], path, f"{w}.length", lo=0.0, lo_open=True) * ls)
        for key in ("diameter", "length"):
            if getattr(mod, key) > MAX_SIZE_M:
                raise _error(path, f"{w}.{key}", f"{row[key]} file units = {getattr(mod, key):g} m; "
                             f"allowed <= {MAX_SIZE_M} m (check units.length)")
        modules.append(mod)
    strokes = c.get("stroke_tubes", [False] * n)
    if not isinstance(strokes, list) or len(strokes) != n or not all(isinstance(s, bool) for s in strokes):
        raise _error(path, f"{where}.stroke_tubes", f"must be a list of {n} true/false")
    for i, (s, t) in enumerate(zip(strokes, joint_types)):
        if s and t != "P":
            raise _error(path, f"{where}.stroke_tubes[{i}]", "only a prismatic joint (P) can carry a stroke tube")
    return Construction(density, od, wall, tuple(modules), tuple(strokes))


def _motors(block, joint_types, ls, as_, path) -> tuple[Motor, ...]:
    if list(block.get("motor_columns") or []) != list(MOTOR_COLUMNS):
        raise _error(path, "dynamics.motor_columns", f"got {block.get('motor_columns')!r}; must be {list(MOTOR_COLUMNS)}")
    rows = block["motors"]
    n = len(joint_types)
    if not isinstance(rows, list) or len(rows) != n:
        raise _error(path, "dynamics.motors", f"must list one motor row per joint ({n})")
    out = []
    for i, row in enumerate(rows):
        w = f"dynamics.motors[{i}]"
        if not isinstance(row, list) or len(row) != len(MOTOR_COLUMNS):
            raise _error(path, w, f"row must have {len(MOTOR_COLUMNS)} entries: {list(MOTOR_COLUMNS)}")
        v = dict(zip(MOTOR_COLUMNS, row))
        speed_scale = ls if joint_types[i] == "P" else as_
        m = Motor(
            gear_ratio=_num(v["gear_ratio"], path, f"{w}.gear_ratio", lo=0.0, lo_open=True),
            rated_torque=_num(v["rated_torque"], path, f"{w}.rated_torque", lo=0.0, lo_open=True),
            peak_torque=_num(v["peak_torque"], path, f"{w}.peak_torque", lo=0.0, lo_open=True),
            max_speed=_num(v["max_speed"], path, f"{w}.max_speed", lo=0.0, lo_open=True) * speed_scale,
            rotor_inertia=_num(v["rotor_inertia"], path, f"{w}.rotor_inertia", lo=0.0),
            viscous=_num(v["viscous"], path, f"{w}.viscous", lo=0.0),
            coulomb=_num(v["coulomb"], path, f"{w}.coulomb", lo=0.0),
        )
        if m.peak_torque < m.rated_torque:
            raise _error(path, f"{w}.peak_torque", f"peak {v['peak_torque']} must be >= rated {v['rated_torque']}")
        out.append(m)
    return tuple(out)


# ---------------------------------------------------------- bodies (symbolic in p)
Body = tuple  # (mass, com (3x1), inertia about the com (3x3)); casadi SX/DM or floats


def _tube_part(c: Construction, centre, u, length):
    """Tube of signed ``length`` along unit ``u`` centred at ``centre``: (m, c, I)."""
    L = ca.fabs(length)
    R, r = c.outer_diameter / 2, c.outer_diameter / 2 - c.wall
    m = c.density * math.pi * (R ** 2 - r ** 2) * L
    ia, it = m * (R ** 2 + r ** 2) / 2, m * (3 * (R ** 2 + r ** 2) + L ** 2) / 12
    u = ca.DM(u)
    return m, ca.vertcat(*centre), it * ca.DM.eye(3) + (ia - it) * ca.mtimes(u, u.T)


def _cylinder_part(mod: Module, centre, u):
    R = mod.diameter / 2
    ia, it = mod.mass * R ** 2 / 2, mod.mass * (3 * R ** 2 + mod.length ** 2) / 12
    u = ca.DM(u)
    return mod.mass, ca.vertcat(*centre), it * ca.DM.eye(3) + (ia - it) * ca.mtimes(u, u.T)


def combine(parts: Sequence[Body]) -> Body:
    """One rigid body from parts (m_k, c_k, I_k about c_k): parallel-axis theorem."""
    m = sum(p[0] for p in parts)
    c = sum((p[0] * p[1] for p in parts), ca.DM.zeros(3)) / m
    I = ca.DM.zeros(3, 3)
    for mk, ck, Ik in parts:
        r = ck - c
        I = I + Ik + mk * (ca.dot(r, r) * ca.DM.eye(3) - ca.mtimes(r, r.T))
    return m, c, I


def bodies(arm, p=None) -> list[Body]:
    """The n rigid bodies (m, c, I about c) in the frames moved by each joint.

    ``p`` is the design vector: a CasADi SX for symbolic bodies, or numbers (default p0).
    Includes the payload on the last body.
    """
    dyn = arm.dynamics
    if dyn is None:
        raise ValueError(f"arm {arm.name}: no dynamics block in {arm.path or 'its arm file'}")
    p = ca.DM(arm.p0) if p is None else (p if isinstance(p, (ca.SX, ca.MX)) else ca.DM(np.asarray(p, float)))
    if dyn.links is not None:
        if len(dyn.links) != arm.n:
            raise ValueError(f"arm {arm.name}: {len(dyn.links)} inertial bodies for {arm.n} joints")
        out = [[(L.mass, ca.DM(L.com), ca.DM(L.I))] for L in dyn.links]
    else:
        out = _construction_parts(arm, p)
    if dyn.payload is not None and dyn.payload.mass > 0:
        pl = dyn.payload
        tool = _tool_offset(arm)
        out[-1].append((pl.mass, ca.DM(tool) + ca.DM(pl.com), 0.4 * pl.mass * pl.radius ** 2 * ca.DM.eye(3)))
    return [combine(parts) for parts in out]


def _tool_offset(arm) -> list[float]:
    """Tool frame origin in the last body frame (m)."""
    if arm.convention == "general":
        return [float(x) for x in arm.origins[-1].xyz]
    return [0.0, 0.0, arm.tool_d]


def _construction_parts(arm, p) -> list[list[Body]]:
    """Tubes along the DH geometry, modules on the next joint axis, stroke tubes (module docstring)."""
    if arm.convention not in ("standard", "modified"):
        raise ValueError(f"arm {arm.name}: the construction model needs a DH table")
    c = arm.dynamics.construction
    if len(c.modules) != arm.n:
        raise ValueError(f"arm {arm.name}: {len(c.modules)} joint modules for {arm.n} joints")

    def e(entry):
        return p[arm.design_names.index(entry)] if isinstance(entry, str) else entry

    out: list[list[Body]] = []
    J, n = arm.joints, arm.n
    for i, j in enumerate(J):
        parts: list[Body] = []
        if arm.convention == "standard":
            a, al = e(j.a), float(j.alpha)
            d = e(j.d)  # for a prismatic joint its constant offset; the stroke is a stroke tube
            sa, cal = math.sin(al), math.cos(al)
            parts.append(_tube_part(c, [-a, -d * sa / 2, -d * cal / 2], [0, sa, cal], d))
            parts.append(_tube_part(c, [-a / 2, 0, 0], [1, 0, 0], a))
            axis = [0, sa, cal]  # joint i's axis z_{i-1} in frame i
            if i + 1 < n:
                parts.append(_cylinder_part(c.modules[i + 1], [0, 0, 0], [0, 0, 1]))
        else:
            axis = [0, 0, 1]
            if i + 1 < n:
                nxt = J[i + 1]
                a, al, d = e(nxt.a), float(nxt.alpha), e(nxt.d)
                sa, cal = math.sin(al), math.cos(al)
                parts.append(_tube_part(c, [a / 2, 0, 0], [1, 0, 0], a))
                parts.append(_tube_part(c, [a, -sa * d / 2, cal * d / 2], [0, -sa, cal], d))
                parts.append(_cylinder_part(c.modules[i + 1], [a, -sa * d, cal * d], [0, -sa, cal]))
        if i + 1 == n and arm.tool_d:
            parts.append(_tube_part(c, [0, 0, arm.tool_d / 2], [0, 0, 1], arm.tool_d))
        if c.stroke_tubes[i]:
            stroke = e(j.upper) - e(j.lower)
            parts.append(_tube_part(c, [-axis[0] * stroke / 2, -axis[1] * stroke / 2, -axis[2] * stroke / 2],
                                    axis, stroke))
        out.append(parts)
    return out


def numeric_bodies(arm, p=None) -> list[tuple[float, np.ndarray, np.ndarray]]:
    """:func:`bodies` evaluated for design vector ``p`` (default p0) as floats and numpy arrays."""
    out = []
    for m, c, I in bodies(arm, p):
        out.append((float(ca.DM(m)), np.asarray(ca.DM(c), float).reshape(3), np.asarray(ca.DM(I), float)))
    return out


def check_bodies(arm, path) -> None:
    """Every body physical at the nominal design and at both corners of the design box."""
    lo, hi = arm.design_bounds
    for p in [arm.p0] + ([lo, hi] if arm.design_variables else []):
        for i, (m, _, I) in enumerate(numeric_bodies(arm, p)):
            problem = check_inertia(I, m)
            if problem:
                raise _error(path, "dynamics.construction" if arm.dynamics.construction else f"dynamics.links[{i}]",
                             f"body {i + 1} at design {dict(zip(arm.design_names, np.round(p, 6)))}: {problem}")


# ------------------------------------------------------- plausibility of published bodies
# Body i's bounding capsule: the DH link joining its frame to the neighbouring joint frame
# (:func:`link_segments`) with a radius of MIN_LINK_M (a wrist body between intersecting axes has
# a DH length of 0 but a housing of some centimetres). Its length: the translations of the DH
# rows on both sides of the body (and the tool offset for the last one).
MIN_LINK_M = 0.1
# Identified inertias are not those of a solid inside the capsule (Gaz et al.'s Panda link 1:
# 13 x the solid bound); a unit slip (kg cm^2 or g mm^2 read as kg m^2) is 1e4 x or more.
INERTIA_SLACK = 100.0


def link_segments(arm, i: int, p=None) -> list[np.ndarray]:
    """End points [m], in the frame moved by joint i (0-based), of the DH link of body i:
    towards the previous joint frame (standard DH) or the next one (modified DH), and the tool
    offset for the last body. A prismatic joint's link spans its stroke."""
    p = arm.p0 if p is None else p
    r = lambda e: arm.resolve(e, p)  # noqa: E731
    out = []
    if arm.convention == "standard":
        j = arm.joints[i]
        sa, ca_ = math.sin(r(j.alpha)), math.cos(r(j.alpha))
        ds = [r(j.d)] if j.type == "R" else [r(j.d) + r(j.lower), r(j.d) + r(j.upper)]
        out += [-np.array([r(j.a), d * sa, d * ca_]) for d in ds]
    elif i + 1 < arm.n:
        j = arm.joints[i + 1]
        sa, ca_ = math.sin(r(j.alpha)), math.cos(r(j.alpha))
        ds = [r(j.d)] if j.type == "R" else [r(j.d) + r(j.lower), r(j.d) + r(j.upper)]
        out += [np.array([r(j.a), -sa * d, ca_ * d]) for d in ds]
    if i + 1 == arm.n:
        out.append(np.array([0.0, 0.0, arm.tool_d]))
    return out or [np.zeros(3)]


def link_length(arm, i: int, p=None) -> float:
    """Length [m] of body i: the DH translations of rows i and i + 1 (both sides of the body),
    at their longest (prismatic strokes), plus the tool offset for the last body."""
    p = arm.p0 if p is None else p
    r = lambda e: arm.resolve(e, p)  # noqa: E731
    total = 0.0
    for k in (i, i + 1):
        if k < arm.n:
            j = arm.joints[k]
            ds = [r(j.d)] if j.type == "R" else [r(j.d) + r(j.lower), r(j.d) + r(j.upper)]
            total += max(math.hypot(r(j.a), d) for d in ds)
    return total + (abs(arm.tool_d) if i + 1 == arm.n else 0.0)


def _to_segments(x: np.ndarray, ends: list[np.ndarray]) -> float:
    """Distance from x to the nearest of the segments origin -> e."""
    best = math.inf
    for e in ends:
        L2 = float(e @ e)
        t = 0.0 if L2 == 0 else min(1.0, max(0.0, float(x @ e) / L2))
        best = min(best, float(np.linalg.norm(x - t * e)))
    return best


def check_link_extents(arm, path, unit: str = "m") -> None:
    """Published centres of mass and inertias against each body's own link (length and mass).

    Body i's centre of mass may lie outside its bounding capsule (the DH link, radius
    MIN_LINK_M) by at most the link's length: a centre 212 m from its joint is a unit slip, not
    a link. Its largest principal moment may be at most INERTIA_SLACK x m (r + rho)^2, where
    r is the centre's largest distance from the link's end points and rho = MIN_LINK_M + the
    link's length: no mass of a solid body in the capsule lies farther from its centre.
    """
    dyn = arm.dynamics
    if dyn is None or dyn.links is None or arm.convention not in ("standard", "modified"):
        return
    lo, hi = arm.design_bounds
    corners = [arm.p0] + ([lo, hi] if arm.design_variables else [])
    scale = {"m": 1.0, "cm": 1e-2, "mm": 1e-3}.get(unit, 1.0)
    for i, L in enumerate(dyn.links):
        com = np.array(L.com, float)
        fits = []
        for p in corners:
            ends = link_segments(arm, i, p)
            length = link_length(arm, i, p)
            far = max(float(np.linalg.norm(com - e)) for e in ends + [np.zeros(3)])
            fits.append((_to_segments(com, ends) - MIN_LINK_M - length, length, far))
        excess, length, far = min(fits, key=lambda f: f[0])
        if excess > 0:
            raise _error(path, f"dynamics.links[{i}].com",
                         f"{[round(c / scale, 6) for c in L.com]} {unit} lies {excess + MIN_LINK_M + length:.4g} m "
                         f"from body {i + 1}'s DH link (length {length:.4g} m); allowed: at most the link's length "
                         f"outside its capsule of radius {MIN_LINK_M} m, i.e. within {MIN_LINK_M + length:.4g} m "
                         "(check units.length of the centres of mass)")
        I_max = float(np.linalg.eigvalsh(L.I).max())
        bound = INERTIA_SLACK * L.mass * (far + MIN_LINK_M + length) ** 2
        if I_max > bound:
            raise _error(path, f"dynamics.links[{i}].inertia",
                         f"largest principal moment {I_max:.4g} kg m^2 for a {L.mass:g} kg body within "
                         f"{far + MIN_LINK_M + length:.3g} m of its centre of mass; allowed: <= {INERTIA_SLACK:g} x "
                         f"m r^2 = {bound:.4g} kg m^2 (check dynamics.units.inertia and the mass unit)")


def check_payload(arm, path, unit: str = "m") -> None:
    """The payload's centre (from the tool frame) and radius within the arm's own reach: a
    payload larger than the arm that carries it is a unit slip."""
    from .arm import implied_reach

    pl = arm.dynamics.payload if arm.dynamics is not None else None
    if pl is None:
        return
    reach = implied_reach(arm)
    scale = {"m": 1.0, "cm": 1e-2, "mm": 1e-3}.get(unit, 1.0)
    for key, value in (("com", float(np.linalg.norm(pl.com))), ("radius", pl.radius)):
        if value > reach:
            raise _error(path, f"dynamics.payload.{key}", f"{value / scale:.4g} {unit} = {value:.4g} m from the tool "
                         f"frame, beyond the arm's largest reach {reach:.3g} m; allowed: <= the reach (check "
                         "units.length)")
