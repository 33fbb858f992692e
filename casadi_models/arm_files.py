"""Arm files: read and validate the YAML files in ``casadi_models/arms``, URDFs and views.

An arm file is a DH table with explicit units. Every length is converted to metres and
every angle to radians once, here; the rest of the pipeline works in SI units. This is the
one module that imports the readers (:mod:`~casadi_models.urdf`, :mod:`~casadi_models.views`,
the ``dynamics`` block of :mod:`~casadi_models.inertia`); they build an
:class:`~casadi_models.arm.Arm` and never import this module back.
"""
from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Any, Mapping

from . import inertia
from .arm import (ANGLE_UNITS, CONVENTIONS, JOINT_TYPES, LENGTH_UNITS, Arm, ArmFileError, Collision, DesignVariable,
                  Joint, implied_reach)
from .urdf import load_urdf_arm
from .views import parse_view
from .yamlio import YamlFileError, load_yaml

ARMS_DIR = Path(__file__).resolve().parent / "arms"


def derived_arms_dir() -> Path:
    """Arm files derived from a shipped or user arm file by a design sweep (codesign.sweeps, an
    axis into the arm file): written by the pre-check under a content-keyed name (pipeline/
    workflow/sweeps.py) into ``results/_build/arms`` of this workflow, so they are found by name
    like the files of ARMS_DIR. Always this workflow's folder, never ``$AGRI_ARM_BUILD_CACHE``
    (the compiled-kinematics cache, which a second workflow copy may share): a derived file is an
    input of this run, and its path is written into the run's summaries, so two copies of the
    workflow (a local and a Slurm run) must name it alike."""
    return Path(__file__).resolve().parents[1] / "results" / "_build" / "arms"


COLUMNS = ("type", "a", "alpha", "d", "theta", "lower", "upper")
TOP_LEVEL = {
    "name", "description", "source", "convention", "units", "columns", "joints",
    "design_variables", "mount", "tool", "end_effector_length", "notes", "dynamics", "collision",
}
COLLISION_FIELDS = {"link_radius", "link_radii", "end_effector", "self_collision", "ignore_pairs", "always_colliding",
                    "source"}
ALWAYS_COLLIDING_FIELDS = ("samples", "fraction", "seed")
# plausible capsule radii [m]: a 2 mm wire gripper to a 0.5 m boom
RADIUS_BOUNDS_M = (0.002, 0.5)
REQUIRED = ("name", "convention", "units", "columns", "joints")

# Plausibility of the units (a table in mm declared as m, degrees declared as rad). The
# reach implied by the table, the largest base-to-tool distance the DH rows allow (sum of
# sqrt(a^2 + d^2) over the rows at the extremes of every prismatic range and design
# bound, plus tool d), must lie in this range [m]: from a 5 cm gripper stage to a 10 m
# boom. The largest plausible angle (offset or joint limit) is one turn either way.
REACH_BOUNDS_M = (0.05, 10.0)
MAX_ANGLE_RAD = 2.0 * math.pi


def arm_path(name_or_path: str | Path) -> Path:
    """Path of an arm file given its name (``tomato7``) or a path."""
    p = Path(name_or_path)
    if p.suffix == ".urdf" and not p.exists():
        return ARMS_DIR / p.name  # a shipped URDF arm, e.g. "panda.urdf"
    if p.suffix in (".yaml", ".yml", ".urdf") or p.exists():
        return p
    shipped = ARMS_DIR / f"{name_or_path}.yaml"
    derived = derived_arms_dir() / f"{name_or_path}.yaml"
    return derived if not shipped.exists() and derived.exists() else shipped


def available_arms() -> list[str]:
    """Names of the arm files shipped in ``casadi_models/arms``."""
    return sorted(p.stem for p in ARMS_DIR.glob("*.yaml"))


def load_arm(name_or_path: str | Path) -> Arm:
    """Load and validate an arm file; raise :class:`ArmFileError` naming the bad field."""
    path = arm_path(name_or_path)
    if not path.exists():
        raise ArmFileError(path, "<file>", f"no such arm file; shipped arms: {available_arms()}")
    if path.suffix == ".urdf":  # general joint transforms (casadi_models/urdf.py)
        return load_urdf_arm(path)
    try:
        key = (str(path.resolve()), path.read_bytes())
    except OSError:
        key = None
    if key in _LOADED:  # Arm is immutable: the pre-check loads each arm file many times
        return _LOADED[key]
    try:
        data = load_yaml(path)
    except YamlFileError as exc:
        where = f"line {exc.line}: " if exc.line else ""
        raise ArmFileError(path, "<file>", where + exc.problem) from None
    if "view_of" in data:  # a view of another arm file (casadi_models/views.py)
        arm = parse_view(data, path, load_arm)
    else:
        arm = parse_arm(data, path)
    check_name(arm, path)
    if key is not None and "view_of" not in data:  # a view also depends on its parent file
        if len(_LOADED) >= 64:
            _LOADED.pop(next(iter(_LOADED)))
        _LOADED[key] = arm
    return arm


def arm_from_data(data: Any, path: str | Path) -> Arm:
    """Validate a parsed arm mapping as if read from ``path`` (its name must be the file's); the
    file need not exist (design sweeps check their derived arm files before writing them)."""
    path = Path(path)
    if isinstance(data, dict) and "view_of" in data:
        arm = parse_view(data, path, load_arm)
    else:
        arm = parse_arm(data, path)
    check_name(arm, path)
    return arm


_LOADED: dict[tuple[str, bytes], Arm] = {}  # (path, file contents) -> its validated Arm


def check_name(arm: Arm, path: Path) -> None:
    """An arm file's ``name:`` is its file name: outputs are labelled with the name, the config
    names the file; two different words for one arm would label one arm's results with another's."""
    if arm.name != path.stem:
        raise ArmFileError(path, "name", f"got {arm.name!r}; allowed: the file name {path.stem!r} "
                           f"(rename the file or set name: {path.stem})")


def parse_arm(data: Any, path: Path | str = "<arm>") -> Arm:
    """Validate a parsed arm mapping and convert it to SI units."""
    if not isinstance(data, dict):
        raise ArmFileError(path, "<file>", "must be a mapping of fields")
    for key in REQUIRED:
        if key not in data:
            raise ArmFileError(path, key, f"missing; required fields: {list(REQUIRED)}")
    unknown = sorted(set(data) - TOP_LEVEL)
    if unknown:
        raise ArmFileError(path, unknown[0], f"unknown field; allowed: {sorted(TOP_LEVEL)}")
    if data["convention"] not in CONVENTIONS:
        raise ArmFileError(path, "convention", f"got {data['convention']!r}; allowed: {list(CONVENTIONS)}")
    length_scale, angle_scale = _units(data["units"], path)
    if list(data["columns"] or []) != list(COLUMNS):
        raise ArmFileError(path, "columns", f"got {data['columns']!r}; must be {list(COLUMNS)}")
    dvars = _design_variables(data.get("design_variables") or {}, length_scale, path)
    kinds = {v.name: v.kind for v in dvars}
    rows = data["joints"]
    if not isinstance(rows, list) or not rows:
        raise ArmFileError(path, "joints", "must be a non-empty list of rows")
    joints = tuple(_joint(i, row, kinds, length_scale, angle_scale, path) for i, row in enumerate(rows))
    arm = Arm(
        name=str(data["name"]), convention=data["convention"], joints=joints,
        design_variables=dvars, source=str(data.get("source", "")),
        description=str(data.get("description", "")), path=str(path),
        mount_height=_opt_length(data.get("mount", {}), "height_above_ground", length_scale, path, "mount"),
        tool_d=_opt_length(data.get("tool", {}), "d", length_scale, path, "tool") or 0.0,
        end_effector_length=_scaled(data, "end_effector_length", length_scale, path),
        notes=tuple(str(s) for s in data.get("notes", []) or []),
    )
    _check_limits(arm, path)
    _check_angles(data, angle_scale, path)
    _check_reach(arm, data["units"]["length"], path)
    if data.get("collision") is not None:
        arm = replace(arm, collision=parse_collision(data["collision"], arm, length_scale, data["units"]["length"], path))
    if data.get("dynamics") is not None:
        dyn = inertia.parse_dynamics(data["dynamics"], arm.joint_types, length_scale, angle_scale, path)
        arm = replace(arm, dynamics=dyn)
        inertia.check_bodies(arm, path)
        inertia.check_link_extents(arm, path, data["units"]["length"])
        inertia.check_payload(arm, path, data["units"]["length"])
    return arm


def _units(units: Any, path) -> tuple[float, float]:
    if not isinstance(units, dict):
        raise ArmFileError(path, "units", "must be a mapping {length: ..., angle: ...}")
    length, angle = units.get("length"), units.get("angle")
    if length not in LENGTH_UNITS:
        raise ArmFileError(path, "units.length", f"got {length!r}; allowed: {list(LENGTH_UNITS)}")
    if angle not in ANGLE_UNITS:
        raise ArmFileError(path, "units.angle", f"got {angle!r}; allowed: {list(ANGLE_UNITS)}")
    return LENGTH_UNITS[length], ANGLE_UNITS[angle]


def _number(value: Any, path, fieldname: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ArmFileError(path, fieldname, f"got {value!r}; must be a finite number")
    return float(value)


def _scaled(data: Mapping, key: str, scale: float, path) -> float | None:
    if key not in data or data[key] is None:
        return None
    return _number(data[key], path, key) * scale


def _opt_length(block: Any, key: str, scale: float, path, name: str) -> float | None:
    if not isinstance(block, dict):
        raise ArmFileError(path, name, "must be a mapping")
    extra = sorted(set(block) - {key})
    if extra:
        raise ArmFileError(path, f"{name}.{extra[0]}", f"unknown field; allowed: ['{key}']")
    if key not in block:
        return None
    return _number(block[key], path, f"{name}.{key}") * scale


def _design_variables(block: Any, length_scale: float, path) -> tuple[DesignVariable, ...]:
    if not isinstance(block, dict):
        raise ArmFileError(path, "design_variables", "must be a mapping name -> {value, lower, upper}")
    out = []
    for name, spec in block.items():
        where = f"design_variables.{name}"
        if not isinstance(name, str) or not name.isidentifier():
            raise ArmFileError(path, where, "name must be an identifier")
        if not isinstance(spec, dict):
            raise ArmFileError(path, where, "must be a mapping {value, lower, upper[, kind]}")
        kind = spec.get("kind", "length")
        if kind != "length":
            raise ArmFileError(path, f"{where}.kind", f"got {kind!r}; allowed: ['length']")
        vals = {}
        for key in ("value", "lower", "upper"):
            if key not in spec:
                raise ArmFileError(path, f"{where}.{key}", "missing; required: value, lower, upper")
            vals[key] = _number(spec[key], path, f"{where}.{key}") * length_scale
        extra = sorted(set(spec) - {"value", "lower", "upper", "kind"})
        if extra:
            raise ArmFileError(path, f"{where}.{extra[0]}", "unknown field; allowed: value, lower, upper, kind")
        if vals["lower"] >= vals["upper"]:
            raise ArmFileError(path, f"{where}.lower", f"lower {spec['lower']} must be < upper {spec['upper']}")
        out.append(DesignVariable(name, vals["value"], vals["lower"], vals["upper"], kind))
    return tuple(out)


def _joint(i: int, row: Any, kinds: Mapping[str, str], ls: float, as_: float, path) -> Joint:
    where = f"joints[{i}]"
    if not isinstance(row, list) or len(row) != len(COLUMNS):
        got = len(row) if isinstance(row, list) else type(row).__name__
        raise ArmFileError(path, where, f"row has {got} entries; expected {len(COLUMNS)}: {list(COLUMNS)}")
    jtype = row[0]
    if jtype not in JOINT_TYPES:
        raise ArmFileError(path, f"{where}.type", f"got {jtype!r}; allowed: {list(JOINT_TYPES)}")
    # Scale per column: limits of a prismatic joint are lengths, of a revolute joint angles.
    limit_scale = ls if jtype == "P" else as_
    scales = {"a": ls, "alpha": as_, "d": ls, "theta": as_, "lower": limit_scale, "upper": limit_scale}
    limit_kind = "length" if jtype == "P" else "angle"
    col_kind = {"a": "length", "alpha": "angle", "d": "length", "theta": "angle",
                "lower": limit_kind, "upper": limit_kind}
    vals: dict[str, Entry] = {}
    for col, value in zip(COLUMNS[1:], row[1:]):
        fieldname = f"{where}.{col}"
        if isinstance(value, str):
            if value not in kinds:
                raise ArmFileError(path, fieldname, f"got {value!r}; must be a number or a design "
                                   f"variable {sorted(kinds)}")
            expected = col_kind[col]
            if kinds[value] != expected:
                raise ArmFileError(path, fieldname, f"design variable {value!r} is a {kinds[value]}, "
                                   f"this column needs a {expected}")
            vals[col] = value
        else:
            vals[col] = _number(value, path, fieldname) * scales[col]
    lo, hi = vals["lower"], vals["upper"]
    if not isinstance(lo, str) and not isinstance(hi, str) and lo >= hi:
        raise ArmFileError(path, f"{where}.lower", f"lower limit {row[5]} must be < upper limit {row[6]} "
                           f"(file units)")
    if jtype == "R" and isinstance(vals["theta"], str) or jtype == "P" and isinstance(vals["d"], str):
        raise ArmFileError(path, f"{where}.{'theta' if jtype == 'R' else 'd'}",
                           "the joint variable's own column must be a constant offset, not a design variable")
    return Joint(jtype, **vals)


def _check_limits(arm: Arm, path) -> None:
    # Limits that depend on design variables must hold over the whole design box.
    lo_b, hi_b = arm.design_bounds
    corners = [arm.p0] + ([lo_b, hi_b] if arm.design_variables else [])
    for i, joint in enumerate(arm.joints):
        for p in corners:
            lo, hi = arm.resolve(joint.lower, p), arm.resolve(joint.upper, p)
            if lo >= hi:
                raise ArmFileError(path, f"joints[{i}].lower",
                                   f"lower limit {joint.lower!r} must be < upper limit {joint.upper!r}")


def _check_reach(arm: Arm, length_unit: str, path) -> None:
    reach = implied_reach(arm)
    lo, hi = REACH_BOUNDS_M
    if lo <= reach <= hi:
        return
    in_file = reach / LENGTH_UNITS[length_unit]
    fits = [u for u, s in LENGTH_UNITS.items() if lo <= in_file * s <= hi]
    written = "" if length_unit == "m" else f" ({in_file:.4g} {length_unit} as written)"
    hint = (f": are the lengths in {fits[0]} (reach {in_file * LENGTH_UNITS[fits[0]]:.3g} m)?" if fits
            else ": check units.length and the table")
    raise ArmFileError(path, "units.length",
                       f"the table implies a reach of up to {reach:.4g} m{written}, outside the plausible "
                       f"{lo:g} to {hi:g} m (REACH_BOUNDS_M){hint}")


def _check_angles(data: Mapping, angle_scale: float, path) -> None:
    # Angles in the file's own units: alpha, theta and the limits of revolute joints.
    unit = data["units"]["angle"]
    for i, row in enumerate(data["joints"]):
        cols = ("alpha", "theta") + (("lower", "upper") if row[0] == "R" else ())
        for col in cols:
            value = row[COLUMNS.index(col)]
            if isinstance(value, str) or abs(value) * angle_scale <= MAX_ANGLE_RAD * (1 + 1e-9):
                continue
            hint = (f" ({value:g} deg would be {math.radians(value):.4g} rad: are the angles in deg?)"
                    if unit == "rad" and abs(value) <= 360 else "")
            raise ArmFileError(path, f"joints[{i}].{col}",
                               f"{value:g} {unit} is more than one turn; allowed |angle| <= "
                               f"{MAX_ANGLE_RAD / angle_scale:.6g} {unit}{hint}")


def parse_collision(block: Any, arm: Arm, ls: float, unit: str, path) -> Collision:
    """The ``collision`` block: ``link_radius`` (every body) and/or ``link_radii`` (one per joint),
    ``end_effector: {radius[, length]}``, ``self_collision`` (default true), ``ignore_pairs``
    (body name pairs), ``always_colliding: {samples, fraction, seed}`` (the structural-pair test,
    :func:`pipeline.toolkit.collision.structural_pairs_many`); lengths in the file's ``units.length``."""
    where = "collision"
    if not isinstance(block, dict):
        raise ArmFileError(path, where, "must be a mapping {link_radius | link_radii, end_effector, ...}")
    extra = sorted(set(block) - COLLISION_FIELDS)
    if extra:
        raise ArmFileError(path, f"{where}.{extra[0]}", f"unknown field; allowed: {sorted(COLLISION_FIELDS)}")
    lo, hi = (b / ls for b in RADIUS_BOUNDS_M)

    def radius(v, f: str) -> float:
        x = _number(v, path, f)
        if not lo <= x <= hi:
            raise ArmFileError(path, f, f"got {x:g} {unit}; allowed: {lo:g} to {hi:g} {unit} (RADIUS_BOUNDS_M)")
        return x * ls

    if "link_radius" not in block and "link_radii" not in block:
        raise ArmFileError(path, f"{where}.link_radius", "missing; give link_radius (every body) or link_radii "
                           f"(one per joint, {arm.n} values)")
    radii = [radius(block["link_radius"], f"{where}.link_radius")] * arm.n if "link_radius" in block else None
    if "link_radii" in block:
        rr = block["link_radii"]
        if not isinstance(rr, list) or len(rr) != arm.n:
            got = len(rr) if isinstance(rr, list) else type(rr).__name__
            raise ArmFileError(path, f"{where}.link_radii", f"got {got} entries; allowed: one radius per joint ({arm.n})")
        radii = [radius(v, f"{where}.link_radii[{i}]") for i, v in enumerate(rr)]
    ee = block.get("end_effector")
    if not isinstance(ee, dict) or "radius" not in ee:
        raise ArmFileError(path, f"{where}.end_effector", "missing or not a mapping; allowed: {radius[, length]} "
                           f"in {unit} (the end effector's own capsule)")
    bad = sorted(set(ee) - {"radius", "length", "tip"})
    if bad:
        raise ArmFileError(path, f"{where}.end_effector.{bad[0]}", "unknown field; allowed: radius, length, tip")
    r_ee = radius(ee["radius"], f"{where}.end_effector.radius")
    default_len = (arm.end_effector_length or 0.0) / ls
    length = _number(ee.get("length", default_len), path, f"{where}.end_effector.length")
    if not 0 <= length * ls <= 2.0:
        raise ArmFileError(path, f"{where}.end_effector.length", f"got {length:g} {unit}; allowed: 0 to {2.0 / ls:g} {unit}")
    tip = _number(ee.get("tip", 0), path, f"{where}.end_effector.tip")
    if not 0 <= tip <= length:
        raise ArmFileError(path, f"{where}.end_effector.tip", f"got {tip:g} {unit}; allowed: 0 to the length {length:g} {unit}")
    own = block.get("self_collision", True)
    if not isinstance(own, bool):
        raise ArmFileError(path, f"{where}.self_collision", f"got {own!r}; allowed: true or false")
    names = {f"link{j}" for j in range(1, arm.n + 1)} | {"end_effector"}
    pairs = []
    for k, pr in enumerate(block.get("ignore_pairs", []) or []):
        if not isinstance(pr, list) or len(pr) != 2 or not all(x in names for x in pr):
            raise ArmFileError(path, f"{where}.ignore_pairs[{k}]", f"got {pr!r}; allowed: two of {sorted(names)}")
        pairs.append((str(pr[0]), str(pr[1])))
    acm = _always_colliding(block.get("always_colliding", {}), path, f"{where}.always_colliding")
    return Collision(tuple(radii), r_ee, length * ls, self_collision=own, end_effector_tip=tip * ls,
                     ignore_pairs=tuple(pairs), source=str(block.get("source", "collision block")), **acm)


def _always_colliding(block: Any, path, where: str) -> dict:
    """``always_colliding: {samples, fraction, seed}``: how many seeded postures (0 to 100000; 0: the
    test off, only pairs touching at the home posture are left out), the share of them a pair
    must collide in to count as structural (0.5 to 1), and the seed (an integer >= 0)."""
    if not isinstance(block, dict):
        raise ArmFileError(path, where, f"got {block!r}; allowed: a mapping of {', '.join(ALWAYS_COLLIDING_FIELDS)}")
    bad = sorted(set(block) - set(ALWAYS_COLLIDING_FIELDS))
    if bad:
        raise ArmFileError(path, f"{where}.{bad[0]}", f"unknown field; allowed: {', '.join(ALWAYS_COLLIDING_FIELDS)}")
    out = {}
    for f, lo, hi, integer in (("samples", 0, 100000, True), ("fraction", 0.5, 1.0, False), ("seed", 0, 2**63 - 1, True)):
        if f not in block:
            continue
        v = block[f]
        ok = isinstance(v, int) and not isinstance(v, bool) if integer else \
            isinstance(v, (int, float)) and not isinstance(v, bool)
        if not ok or not lo <= v <= hi:
            raise ArmFileError(path, f"{where}.{f}", f"got {v!r}; allowed: {'an integer ' if integer else ''}{lo:g} to {hi:g}")
        out[f"always_colliding_{f}"] = v
    return out
