"""Task files: what an arm must reach, as data (schema ``pipeline/toolkit/task.schema.yaml``).

A task file states its units, the frame of its coordinates (``base`` or ``world``), the
arm's mount (base pose in the world, height above ground), target sets (a generator and a
kind of target each, with a pre-approach offset along the approach) and keep-out volumes.
:func:`load_task` validates a file (errors name the file, the field and the allowed range)
and converts it to SI units; :func:`sample_task` draws its targets from a seeded generator
as tool frames in the arm's base frame; :func:`evaluate_task` reaches them with one design.

Generators: ``explicit`` points, a ``table`` (CSV/Parquet with x, y, z [, ax, ay, az]),
uniform in a ``box`` or a ``cylinder`` (radial approach), a ``plant_row`` (stems at a
spacing, points about each stem, approach towards the stem), ``stem_sectors`` (plant
models about a stem, :mod:`pipeline.toolkit.stems`) and points on a ``canopy_face``.
Target kinds: ``position``, full ``pose``, ``cone`` (tool z within an angle band of the
approach, roll free) and ``axis_free`` (free rotation about a tool-frame axis within bounds,
searched in widening ``search_bands``, :func:`pipeline.toolkit.reach.posture_free`).
"""
from __future__ import annotations

import os

import copy
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import jsonschema
import numpy as np
import pandas as pd

from casadi_models.ik import AxisFreeTarget, ConeTarget, IKOptions, PoseTarget, PositionTarget
from casadi_models.kinematics import Kinematics
from pipeline.core.yamlio import YamlFileError, load_yaml

from .geometry import frame_from_approach
from .obstacles import keep_out_obstacles, parse_obstacles, target_stems, task_scene
from .reach import (DesignRun, Escalation, PostureFree, Prefilter, Reach, beyond_reach, budgets, drive, escalation_steps,
                    executor, posture_free_many, solve_parts)
from .stems import StemSectors, poses, sample_task_space

SCHEMA = Path(__file__).with_name("task.schema.yaml")
LENGTH = {"m": 1.0, "mm": 1e-3, "cm": 1e-2}
# The counts of each generator kind (what a codesign case's task_sizes may override).
COUNT_FIELDS = {"box": ("n",), "cylinder": ("n",), "canopy_face": ("n",), "stem_sectors": ("n_models",),
                "plant_row": ("n_plants", "per_plant"), "explicit": (), "table": ()}
TABLE_COLUMNS, APPROACH_COLUMNS = ("x", "y", "z"), ("ax", "ay", "az")
ROOT = Path(__file__).resolve().parents[2]


class TaskFileError(ValueError):
    """A malformed task file; the message names the file, the field and what is allowed."""

    def __init__(self, path, fieldname: str, problem: str):
        self.path, self.field = str(path), fieldname
        super().__init__(f"{path}: field '{fieldname}': {problem}")


@dataclass(frozen=True)
class TargetSet:
    name: str
    generator: dict          # SI
    approach: np.ndarray     # default approach (tool z), unit, task frame
    kind: str
    spec: dict               # SI (angles rad)
    pre_approach: float      # [m]


@dataclass(frozen=True)
class Task:
    name: str
    path: str
    source: str
    description: str
    frame: str
    mount: np.ndarray        # base pose in the world (4, 4) [m]
    height_above_ground: float | None
    sets: tuple[TargetSet, ...]
    keep_out: tuple[dict, ...]  # SI, task frame
    notes: tuple[str, ...] = ()
    length_unit: str = "m"   # units.length of the file (for messages)
    obstacles: tuple[dict, ...] = ()    # SI, task frame (pipeline.toolkit.obstacles): fixed primitives
    model_stems: tuple[dict, ...] = ()  # per-model stems of stem_sectors sets (obstacles.target_stems)

    def scene(self):
        """The fixed obstacles as a collision :class:`~pipeline.toolkit.collision.Scene` (task frame)."""
        return task_scene(self.obstacles)

    @property
    def base_pose(self) -> np.ndarray:
        """Pose (4, 4) of the arm's base in the task frame (the mount for frame world)."""
        return self.mount if self.frame == "world" else np.eye(4)


@dataclass
class SampledTask:
    """Targets of a task as tool frames in the base frame, with the set each belongs to."""

    T: np.ndarray              # (N, 4, 4) [m]
    set_index: np.ndarray      # (N,)
    task: Task
    extra: pd.DataFrame = field(default_factory=pd.DataFrame)  # generator columns (e.g. region)

    def of_set(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        """Indices and frames of set ``i`` (the same arrays on every call)."""
        cache = self.__dict__.setdefault("_sets", {})
        if i not in cache:
            idx = np.flatnonzero(self.set_index == i)
            cache[i] = (idx, self.T[idx])
        return cache[i]

    def table(self) -> pd.DataFrame:
        """One row per target: set, position [m] and tool z axis (approach), base frame."""
        df = pd.DataFrame({"set": [self.task.sets[i].name for i in self.set_index]})
        for k, a in enumerate("xyz"):
            df[a + "_m"] = self.T[:, k, 3]
        for k, a in enumerate("xyz"):
            df["approach_" + a] = self.T[:, k, 2]
        return pd.concat([df, self.extra.reset_index(drop=True)], axis=1)


# ----------------------------------------------------------------------------- loading

def _field(e: jsonschema.ValidationError) -> str:
    path = ""
    for p in e.absolute_path:
        path += f"[{p}]" if isinstance(p, int) else (f".{p}" if path else str(p))
    if e.validator == "required" and "'" in e.message:
        path = f"{path}.{e.message.split(chr(39))[1]}" if path else e.message.split("'")[1]
    if e.validator == "additionalProperties" and "'" in e.message:
        path = f"{path}.{e.message.split(chr(39))[1]}" if path else e.message.split("'")[1]
    return path or "<top level>"


def _allowed(e: jsonschema.ValidationError) -> str:
    s = e.schema if isinstance(e.schema, dict) else {}
    parts = [f"{w} {s[k]}" for k, w in (("minimum", ">="), ("exclusiveMinimum", ">"), ("maximum", "<="),
                                          ("exclusiveMaximum", "<")) if k in s]
    if "enum" in s:
        parts.append(f"one of {s['enum']}")
    if "type" in s:
        parts.append(f"type {s['type']}")
    if "minItems" in s and "maxItems" in s:
        parts.append(f"{s['minItems']}..{s['maxItems']} items")
    if e.validator == "additionalProperties" and "properties" in s:
        parts.append(f"known fields {sorted(s['properties'])}")
    return f" (allowed: {', '.join(parts)})" if parts else ""


def _defaults(validator_cls):
    props = validator_cls.VALIDATORS["properties"]

    def fill(validator, properties, instance, schema):
        if isinstance(instance, dict):
            for name, sub in properties.items():
                if isinstance(sub, dict) and "default" in sub and name not in instance:
                    instance[name] = copy.deepcopy(sub["default"])
        yield from props(validator, properties, instance, schema)

    return jsonschema.validators.extend(validator_cls, {"properties": fill})


def validate_task(data: Any, path) -> dict:
    """Schema check (defaults filled) of a parsed task mapping; raises :class:`TaskFileError`."""
    schema = load_yaml(SCHEMA)
    data = copy.deepcopy(data)
    cls = _defaults(jsonschema.Draft202012Validator)
    errors = sorted(cls(schema).iter_errors(data), key=lambda e: (len(list(e.absolute_path)), list(map(str, e.absolute_path))))
    if errors:
        # the deepest error names the most precise field
        e = max(errors, key=lambda e: len(list(e.absolute_path)))
        raise TaskFileError(path, _field(e), f"{e.message}{_allowed(e)}")
    return data


def _ordered(node: Any, where: str, path) -> None:
    """Every [lower, upper] range must have lower <= upper."""
    if isinstance(node, dict):
        for k, v in node.items():
            w = f"{where}.{k}" if where else k
            if k in ("x", "y", "z", "radius", "angle", "bounds", "stem_angle", "stem_azimuth", "sector", "depth") \
                    and isinstance(v, list) and len(v) == 2 and all(isinstance(a, (int, float)) for a in v):
                if not (math.isfinite(v[0]) and math.isfinite(v[1]) and v[0] <= v[1]):
                    raise TaskFileError(path, w, f"got {v}: upper - lower = {v[1] - v[0]:g} < 0; allowed: finite "
                                        "[lower, upper] with lower <= upper")
                if k == "radius" and v[0] < 0:
                    raise TaskFileError(path, w, f"got {v}; allowed: radii 0 <= lower <= upper")
            else:
                _ordered(v, w, path)
    elif isinstance(node, list):
        for i, v in enumerate(node):
            _ordered(v, f"{where}[{i}]", path)


def read_table(f: str | Path) -> pd.DataFrame:
    """A target table (CSV or Parquet) as a DataFrame."""
    f = str(f)
    df = pd.read_parquet(f) if f.endswith(".parquet") else pd.read_csv(f)
    df.columns = [str(c).strip() for c in df.columns]
    return df


def check_table(f: Path, path, where: str) -> None:
    """The contents of a ``table`` generator's file, before any job: columns x, y, z (and ax,
    ay, az together or not at all), at least one row, finite numbers, non-zero approaches."""
    def fail(problem: str):
        raise TaskFileError(path, where, f"table {f}: {problem}")

    try:
        df = read_table(f)
    except Exception as exc:  # noqa: BLE001 - pandas/pyarrow parse errors have many types
        fail(f"cannot be read ({type(exc).__name__}: {' '.join(str(exc).split())[:200]})")
    cols = list(df.columns)
    missing = [c for c in TABLE_COLUMNS if c not in cols]
    if missing:
        fail(f"no column(s) {missing} (columns {cols}); allowed: columns x, y, z [, ax, ay, az] in "
             "the file's units.length")
    some = [c for c in APPROACH_COLUMNS if c in cols]
    if some and len(some) != 3:
        fail(f"approach columns {some} without {[c for c in APPROACH_COLUMNS if c not in some]}; allowed: "
             "all of ax, ay, az or none")
    if len(df) == 0:
        fail("no rows (a header only); allowed: at least one target row")
    first = 2 if not str(f).endswith(".parquet") else 1  # CSV line of row 0 (after the header)
    for c in list(TABLE_COLUMNS) + some:
        v = pd.to_numeric(df[c], errors="coerce").to_numpy(float)
        bad = np.flatnonzero(~np.isfinite(v))
        if bad.size:
            r = int(bad[0])
            what = "line" if first == 2 else "row"
            cell = df[c].iloc[r]
            shown = repr(cell) if isinstance(cell, str) else "empty or NaN" if pd.isna(cell) else f"{float(cell):g}"
            fail(f"column {c!r} {what} {r + first}: {shown} is not a finite number "
                 f"({bad.size} such value(s)); allowed: finite numbers")
    if some:
        A = df[list(APPROACH_COLUMNS)].to_numpy(float)
        zero = np.flatnonzero(np.linalg.norm(A, axis=1) < 1e-12)
        if zero.size:
            fail(f"row {int(zero[0]) + first}: approach (ax, ay, az) is the zero vector; allowed: non-zero vectors")


def target_extent(task: Task) -> list[tuple[str, float]]:
    """(set name, largest distance [m] of its target region from the arm base) per set,
    from the generator's bounds (no sampling): the corners of its bounding box."""
    Minv = np.linalg.inv(task.mount)
    out = []
    for s in task.sets:
        P = _region_corners(s.generator, s.approach)
        if task.frame == "world":
            P = P @ Minv[:3, :3].T + Minv[:3, 3]
        out.append((s.name, float(np.linalg.norm(P, axis=1).max())))
    return out


def _region_corners(g: dict, approach: np.ndarray) -> np.ndarray:
    """(k, 3) points whose bounding box holds every target of generator ``g`` (SI, task frame)."""
    k = g["kind"]
    if k == "explicit":
        return np.atleast_2d(g["points"])
    if k == "table":
        df = read_table(g["file"])
        return df[list(TABLE_COLUMNS)].to_numpy(float) * g["scale"]
    if k in ("box", "stem_sectors"):
        lo = np.array([g["x"][0], g["y"][0], g["z"][0]])
        hi = np.array([g["x"][1], g["y"][1], g["z"][1]])
    elif k == "cylinder":
        c, r = np.atleast_2d(g["centre"])[0], float(np.max(g["radius"]))
        lo, hi = np.array([c[0] - r, c[1] - r, g["z"][0]]), np.array([c[0] + r, c[1] + r, g["z"][1]])
    elif k == "plant_row":
        r = float(np.max(g["radius"]))
        x0, x1 = g["start"][0], g["start"][0] + (int(g["n_plants"]) - 1) * float(g["spacing"])
        lo, hi = np.array([x0 - r, g["start"][1] - r, g["z"][0]]), np.array([x1 + r, g["start"][1] + r, g["z"][1]])
    elif k == "canopy_face":
        depth = g.get("depth", np.zeros(2))
        a = approach / np.linalg.norm(approach)
        base = np.array([[x, float(g["y"]), z] for x in g["x"] for z in g["z"]])
        return np.concatenate([base + a * depth[0], base + a * depth[1]])
    else:
        raise ValueError(f"{g['where']}: unknown generator {k!r}")
    return np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])


def _rpy(r: float, p: float, y: float) -> np.ndarray:
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def load_task(path: str | Path) -> Task:
    """Load, validate and convert a task file to SI units."""
    path = Path(path)
    if not path.exists():
        raise TaskFileError(path, "<file>", "no such task file")
    try:
        raw = load_yaml(path)  # the strict loader: duplicate keys, empty files, non-mappings refused
    except YamlFileError as exc:
        raise TaskFileError(path, "<file>", (f"line {exc.line}: " if exc.line else "") + exc.problem) from None
    return task_from_data(raw, path)


def task_from_data(raw: Any, path: str | Path) -> Task:
    """Validate and convert a parsed task mapping as if read from ``path`` (relative table
    files resolve against its folder); the file need not exist (design sweeps check their
    derived task files before writing them)."""
    path = Path(path)
    d = validate_task(raw, path)
    _ordered(d, "", path)
    L = LENGTH[d["units"]["length"]]
    ang = (lambda v: math.radians(v)) if d["units"]["angle"] == "deg" else (lambda v: float(v))
    m = d["mount"]
    M = np.eye(4)
    M[:3, :3] = _rpy(*(ang(v) for v in m["base_rpy"]))
    M[:3, 3] = np.array(m["base_xyz"], float) * L
    sets = []
    for i, s in enumerate(d["target_sets"]):
        where = f"target_sets[{i}]"
        a = np.array(s["approach"], float)
        if np.linalg.norm(a) < 1e-12:
            raise TaskFileError(path, f"{where}.approach", "must be a non-zero vector")
        spec = _target_spec(s["target"], ang, path, f"{where}.target")
        sets.append(TargetSet(s["name"], _generator(s["generator"], L, ang, path, f"{where}.generator"),
                              a / np.linalg.norm(a), s["target"]["kind"], spec, float(s["pre_approach"]) * L))
    names = [s.name for s in sets]
    if len(set(names)) != len(names):
        raise TaskFileError(path, "target_sets", f"duplicate set names {names}")
    keep = tuple(_keep_out(k, L) for k in d["keep_out"])
    fixed, per_model = parse_obstacles(d["obstacles"], d["target_sets"], L, ang,
                                       lambda f, problem: TaskFileError(path, f, problem))
    fixed = keep_out_obstacles(d["keep_out"], L) + fixed
    names = [o["name"] for o in fixed] + [o["name"] for o in per_model]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise TaskFileError(path, "keep_out", f"obstacle names {dup} are used twice (keep_out volumes are "
                            "obstacles too); allowed: unique names")
    hag = m.get("height_above_ground")
    return Task(d["name"], str(path), d["source"], d.get("description", ""), d["frame"], M,
                None if hag is None else float(hag) * L, tuple(sets), keep, tuple(d.get("notes", [])),
                d["units"]["length"], tuple(fixed), tuple(per_model))


def _target_spec(t: dict, ang, path, where: str) -> dict:
    if t["kind"] == "axis_free":
        lo, hi = (ang(v) for v in t["bounds"])
        if not math.isclose(lo, -hi, abs_tol=1e-12):
            raise TaskFileError(path, f"{where}.bounds", f"got {t['bounds']}; allowed: symmetric [-b, b]")
        bands = tuple(ang(v) for v in t.get("search_bands", [t["bounds"][1]]))
        if any(b2 <= b1 for b1, b2 in zip(bands, bands[1:])) or not any(math.isclose(b, hi) for b in bands):
            raise TaskFileError(path, f"{where}.search_bands", f"got {t.get('search_bands')}; allowed: strictly "
                                f"increasing values containing the bound {t['bounds'][1]}")
        axis = np.array(t["axis"], float)
        if np.linalg.norm(axis) < 1e-12:
            raise TaskFileError(path, f"{where}.axis", "must be a non-zero vector")
        return {"axis": tuple(axis / np.linalg.norm(axis)), "acceptable": hi, "bands": bands,
                "unsolved_deviation": ang(t.get("unsolved_deviation", 90 if ang(90) != 90 else math.pi / 2))}
    if t["kind"] == "cone":
        lo, hi = (ang(v) for v in t["angle"])
        if not (0 <= lo <= hi <= math.pi + 1e-12):
            raise TaskFileError(path, f"{where}.angle", f"got {t['angle']}; allowed: 0 <= lower <= upper <= 180 deg")
        return {"lower": lo, "upper": hi}
    return {}


def _generator(g: dict, L: float, ang, path, where: str) -> dict:
    out = {"kind": g["kind"], "where": f"{path}: {where}"}
    for k, v in g.items():
        if k in ("kind",):
            continue
        if k in ("x", "y", "z", "radius", "centre", "start", "spacing", "depth", "stem_length", "pick_offset",
                 "shoot_length", "points"):
            out[k] = np.array(v, float) * L
        elif k in ("stem_angle", "stem_azimuth", "sector"):
            out[k] = tuple(ang(a) for a in v)
        elif k == "min_angle_to_stem":
            out[k] = ang(v)
        elif k == "approaches":
            A = np.atleast_2d(np.array(v, float))
            n = len(g.get("points", []))
            if len(A) not in (1, n):
                raise TaskFileError(path, f"{where}.approaches", f"{len(A)} directions for {n} points; "
                                    f"allowed: one for all points or one per point ({n})")
            zero = np.flatnonzero(np.linalg.norm(A, axis=1) < 1e-12)
            if zero.size:
                raise TaskFileError(path, f"{where}.approaches[{int(zero[0])}]", "the zero vector; allowed: a "
                                    "non-zero direction")
            out[k] = A
        elif k == "file":
            f = Path(v)
            # relative to the task file's folder, '..' taken lexically: a derived file is checked
            # before its folder exists (pipeline/workflow/sweeps.py), and the OS resolves
            # 'missing/../x' as missing
            f = f if f.is_absolute() else Path(os.path.normpath(Path(path).parent / f))
            if not f.exists():
                raise TaskFileError(path, f"{where}.file", f"no such table {f}")
            check_table(f, path, f"{where}.file")
            out[k] = str(f)
            out["scale"] = L
        else:
            out[k] = v
    return out


def _keep_out(k: dict, L: float) -> dict:
    out = {"name": k["name"], "kind": k["kind"]}
    for f in ("x", "y", "z", "centre"):
        if f in k:
            out[f] = np.array(k[f], float) * L
    if "radius" in k:
        out["radius"] = float(k["radius"]) * L
    return out


# ----------------------------------------------------------------------------- sampling

def _frames(P: np.ndarray, A: np.ndarray) -> np.ndarray:
    T = np.tile(np.eye(4), (len(P), 1, 1))
    T[:, :3, :3], T[:, :3, 3] = frame_from_approach(A), P
    return T


def _generate(g: dict, approach: np.ndarray, rng: np.random.Generator) -> tuple[np.ndarray, pd.DataFrame]:
    k = g["kind"]
    if k == "stem_sectors":
        ts = StemSectors(lo=np.array([g["x"][0], g["y"][0], g["z"][0]]), hi=np.array([g["x"][1], g["y"][1], g["z"][1]]),
                         n_models=int(g["n_models"]), n_endpoints=int(g["n_endpoints"]), stem_angle=g["stem_angle"],
                         stem_azimuth=g["stem_azimuth"], stem_len=float(g["stem_length"]),
                         pick_offset=float(g["pick_offset"]), peduncle_len=float(g["shoot_length"]),
                         min_angle_to_stem=g["min_angle_to_stem"], region_counts=tuple(g["sector_counts"]),
                         max_redraws=int(g.get("max_redraws", 1000)), where=g["where"])
        table = sample_task_space(ts, rng)
        extra = table[["model", "region"]].rename(columns={"region": "sector"})
        for c in ("x", "y", "z"):  # each model's main stem (crossing point, unit direction): plant_stems obstacles
            extra[f"stem_a{c}"] = table[f"A_{c}"].to_numpy()
        for c in ("x", "y", "z"):
            extra[f"stem_s{c}"] = table[f"s_{c}"].to_numpy()
        return poses(table), extra
    if k == "explicit":
        P = np.atleast_2d(g["points"])
        A = np.array(g["approaches"], float) if "approaches" in g else np.tile(approach, (len(P), 1))
        return _frames(P, np.broadcast_to(A, P.shape)), pd.DataFrame()
    if k == "table":
        df = read_table(g["file"])
        missing = {"x", "y", "z"} - set(df.columns)
        if missing:
            raise ValueError(f"{g['where']}.file: {g['file']} lacks column(s) {sorted(missing)}")
        P = df[["x", "y", "z"]].to_numpy(float) * g["scale"]
        # load_task has checked the columns: all of ax, ay, az or none
        A = df[["ax", "ay", "az"]].to_numpy(float) if "ax" in df.columns else np.tile(approach, (len(P), 1))
        return _frames(P, A), pd.DataFrame()
    n = int(g.get("n", 0))
    if k == "box":
        lo, hi = np.array([g["x"][0], g["y"][0], g["z"][0]]), np.array([g["x"][1], g["y"][1], g["z"][1]])
        return _frames(lo + (hi - lo) * rng.random((n, 3)), np.tile(approach, (n, 1))), pd.DataFrame()
    if k == "cylinder":
        P, A = _about_stems(np.atleast_2d(g["centre"]), n, g["radius"], g["z"], (-math.pi, math.pi), rng)
        return _frames(P, A if g.get("approach_radial", True) else np.tile(approach, (n, 1))), pd.DataFrame()
    if k == "plant_row":
        stems = np.array([[g["start"][0] + i * float(g["spacing"]), g["start"][1]] for i in range(int(g["n_plants"]))])
        P, A = _about_stems(np.repeat(stems, int(g["per_plant"]), axis=0), None, g["radius"], g["z"],
                            g.get("sector", (-math.pi, math.pi)), rng)
        plant = np.repeat(np.arange(len(stems)), int(g["per_plant"]))
        return _frames(P, A), pd.DataFrame({"plant": plant})
    if k == "canopy_face":
        depth = g.get("depth", np.zeros(2))
        x = rng.uniform(g["x"][0], g["x"][1], n)
        z = rng.uniform(g["z"][0], g["z"][1], n)
        a = approach / np.linalg.norm(approach)
        P = np.stack([x, np.full(n, float(g["y"])), z], axis=1) + a[None] * rng.uniform(depth[0], depth[1], n)[:, None]
        return _frames(P, np.tile(a, (n, 1))), pd.DataFrame()
    raise ValueError(f"{g['where']}: unknown generator {k!r}")


def _about_stems(stems: np.ndarray, n: int | None, radius, z, sector, rng) -> tuple[np.ndarray, np.ndarray]:
    """Points about vertical stems (x, y) at radius in ``radius`` and height in ``z``, the
    azimuth in ``sector`` [rad, from +x]; approach horizontal towards the stem."""
    if n is not None:
        stems = np.repeat(stems[:1], n, axis=0)
    m = len(stems)
    r = np.sqrt(rng.uniform(radius[0] ** 2, radius[1] ** 2, m))
    phi = rng.uniform(sector[0], sector[1], m)
    h = rng.uniform(z[0], z[1], m)
    radial = np.stack([np.cos(phi), np.sin(phi), np.zeros(m)], axis=1)
    P = np.column_stack([stems + r[:, None] * radial[:, :2], h])
    return P, -radial


def sample_task(task: Task, rng: np.random.Generator) -> SampledTask:
    """Targets of every set, drawn in order from ``rng``, as tool frames in the base frame."""
    Ts, idx, extra = [], [], []
    Minv = np.linalg.inv(task.mount)
    for i, s in enumerate(task.sets):
        T, ex = _generate(s.generator, s.approach, rng)
        if task.frame == "world":
            T = Minv[None] @ T
        Ts.append(T), idx.append(np.full(len(T), i)), extra.append(ex)
    return SampledTask(np.concatenate(Ts), np.concatenate(idx), task, pd.concat(extra, ignore_index=True))


def sampled_stems(st: SampledTask) -> np.ndarray | None:
    """(N, 9) per-target stem capsules of the task's stem_sectors plant_stems (task frame), or None."""
    return target_stems(st.task.model_stems, [s.name for s in st.task.sets], st.set_index, st.extra)


def pre_approach_frames(st: SampledTask) -> np.ndarray:
    """Pre-approach frames: each target backed off along its tool z by its set's offset [m]."""
    off = np.array([st.task.sets[i].pre_approach for i in st.set_index])
    T = st.T.copy()
    T[:, :3, 3] -= off[:, None] * st.T[:, :3, 2]
    return T


def in_keep_out(task: Task, X_base: np.ndarray) -> np.ndarray:
    """(N,) index of the first keep-out volume containing each base-frame point, -1 if none."""
    X = X_base @ task.mount[:3, :3].T + task.mount[:3, 3] if task.frame == "world" else X_base
    out = np.full(len(X), -1)
    for k, v in reversed(list(enumerate(task.keep_out))):
        if v["kind"] == "box":
            inside = np.all((X >= [v["x"][0], v["y"][0], v["z"][0]]) & (X <= [v["x"][1], v["y"][1], v["z"][1]]), axis=1)
        else:
            inside = (np.linalg.norm(X[:, :2] - v["centre"], axis=1) <= v["radius"]) & (X[:, 2] >= v["z"][0]) & (X[:, 2] <= v["z"][1])
        out[inside] = k
    return out


# ----------------------------------------------------------------------------- reaching

def evaluate_task(kin: Kinematics, st: SampledTask, p, seed: int, options: IKOptions,
                  prefilter: Prefilter | None = None, q0: np.ndarray | None = None,
                  hint: np.ndarray | None = None, escalation: Escalation | None = None,
                  q_prev: np.ndarray | None = None, gave_up: np.ndarray | None = None) -> Reach:
    """Reach of every target for design ``p``: posture-free for ``axis_free`` and ``pose`` sets
    (:func:`pipeline.toolkit.reach.posture_free`), one engine call for ``position`` and ``cone``
    sets (their deviation counts as 0 when solved). ``escalation``: the targets not reached
    then get more starts up to its budget (:func:`pipeline.toolkit.reach.escalate`; ``q_prev``
    (N, n) the previous design's postures, NaN rows where it has none; ``gave_up`` (N,) the
    targets a nearby design spent its budget on in vain: neighbour and previous-design starts
    only, :func:`pipeline.toolkit.reach.budgets`); the result then
    carries the starts used per target and the targets proven unreachable."""
    pv = kin.arm.p0 if p is None else kin.arm.design_vector(p)
    return evaluate_task_many(kin, st, [DesignRun(pv, prefilter, q0, hint, q_prev, gave_up)], seed, options,
                              escalation)[0]


def evaluate_task_many(kin: Kinematics, st: SampledTask, runs: Sequence[DesignRun], seed: int, options: IKOptions,
                       escalation: Escalation | None = None) -> list[Reach]:
    """:func:`evaluate_task` of several designs (:class:`pipeline.toolkit.reach.DesignRun`, per
    target arrays over all of the task's targets), their engine calls shared
    (:func:`pipeline.toolkit.reach.posture_free_many`): each design's Reach equals its own call."""
    D, N = len(runs), len(st.T)
    P = [kin.arm.p0 if r.p is None else kin.arm.design_vector(r.p) for r in runs]
    phi, Q, acc = np.full((D, N), np.nan), np.full((D, N, kin.n), np.nan), np.zeros(N)
    band = np.full((D, N), -1)
    starts, excluded = np.zeros((D, N), int), np.zeros((D, N), bool)
    U = math.pi / 2
    for i, s in enumerate(st.task.sets):
        idx, T = st.of_set(i)
        whole = len(idx) == N  # the set holds every target, in order: its rows are the arrays themselves
        cut = lambda a, idx=idx, whole=whole: a if a is None or whole else a[idx]  # noqa: E731
        sub = [DesignRun(P[d], r.prefilter, cut(r.q0), cut(r.hint), cut(r.q_prev), cut(r.gave_up))
               for d, r in enumerate(runs)]
        if s.kind in ("axis_free", "pose"):
            spec = (PostureFree(s.spec["axis"], s.spec["bands"], s.spec["acceptable"], options, s.spec["unsolved_deviation"])
                    if s.kind == "axis_free" else PostureFree((0.0, 0.0, 1.0), (0.0,), 0.0, options))
            U = spec.unsolved_deviation
            for d, r in enumerate(posture_free_many(kin, T, sub, spec, seed, escalation)):
                phi[d, idx], Q[d, idx], band[d, idx] = r.phi, r.q, r.band
                if r.starts is not None:
                    starts[d, idx], excluded[d, idx] = r.starts, r.excluded
            acc[idx] = spec.acceptable
            continue
        q0s = []
        for d, r in enumerate(sub):
            q0i = r.q0
            if q0i is not None:
                lo, hi = kin.arm.joint_limits(P[d])
                q0i = np.clip(np.where(np.isfinite(q0i), q0i, (lo + hi) / 2), lo, hi)
            q0s.append(q0i)
        rows = np.arange(len(T))
        target_of = lambda ids, s=s, T=T: _point_target(s, T[ids])  # noqa: E731
        results = solve_parts(kin, target_of, [(P[d], rows) for d in range(D)], q0s, [seed] * D, options)
        ok = [res.success.copy() for res in results]
        q = [np.where(res.success[:, None], res.q, np.nan) for res in results]
        if escalation is not None:
            steps, cand = {}, {}
            for d, r in enumerate(sub):
                excluded[d, idx] = beyond_reach(kin, T, P[d])
                c = np.flatnonzero(~ok[d] & ~excluded[d, idx])
                if c.size:
                    solved = np.flatnonzero(ok[d])
                    cand[d] = c
                    steps[d] = escalation_steps(kin, P[d], T[c, :3, 3], escalation, seed, T[solved, :3, 3], q[d][solved],
                                                None if r.q_prev is None else r.q_prev[c],
                                                budgets(escalation, r.gave_up, len(T))[c])

            def record(d, ids, res):
                g = ids[res.success]
                ok[d][g], q[d][g] = True, res.q[res.success]

            for d, used in drive(steps, executor(kin, target_of, dict(enumerate(P)), cand, options, record)).items():
                starts[d, idx[cand[d]]] = used
        for d in range(D):
            phi[d, idx] = np.where(ok[d], 0.0, np.nan)
            Q[d, idx] = q[d]
            band[d, idx] = np.where(ok[d], 0, -1)
        acc[idx] = 0.0
    accept = acc if len(st.task.sets) > 1 else float(acc[0]) if N else 0.0
    if escalation is None:
        return [Reach(phi[d], Q[d], accept, U, band[d]) for d in range(D)]
    return [Reach(phi[d], Q[d], accept, U, band[d], starts[d], excluded[d]) for d in range(D)]


def acceptable_target(s: TargetSet, T: np.ndarray):
    """The IK target of set ``s`` for frames ``T`` (N, 4, 4) whose every solution reaches it: the
    free angle of an ``axis_free`` set within its acceptable bound, the full pose of a ``pose``
    set, the point target of a ``position`` or ``cone`` set."""
    if s.kind == "axis_free":
        b = s.spec["acceptable"]
        return AxisFreeTarget(T, s.spec["axis"], -b, b)
    if s.kind == "pose":
        return PoseTarget(T)
    return _point_target(s, T)


def _point_target(s: TargetSet, T: np.ndarray):
    return (PositionTarget(T[:, :3, 3]) if s.kind == "position"
            else ConeTarget(T[:, :3, 3], T[:, :3, 2], s.spec["lower"], s.spec["upper"]))


def resolve_task_path(name: str) -> Path:
    """A task file given as a path (absolute or relative to the workflow root)."""
    p = Path(name)
    return p if p.is_absolute() else ROOT / p
