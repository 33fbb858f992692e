"""Obstacles of a task file (field ``obstacles``, and the ``keep_out`` volumes) as collision geometry.

Every obstacle is stated in the task file's frame and units and carries a clearance margin;
:func:`parse_obstacles` validates and converts them to SI primitives of
:func:`pipeline.toolkit.collision.scene_from` (boxes, capsules, spheres, half-spaces).
Cylinders are modelled as capsules (conservative: the rounded ends reach one radius beyond).
Generated plant geometry: ``plant_stems`` of a ``plant_row`` set (a vertical stem at every
plant, one obstacle each) or of a ``stem_sectors`` set (each model's main stem through its
crossing point, an obstacle of that model's targets only: the models are independent plants
in one volume, :func:`target_stems`), and a ``canopy`` slab behind a ``canopy_face`` set.
"""
from __future__ import annotations

import math
from typing import Any, Callable

import numpy as np

from .collision import Scene, scene_from


def _rpy(r: float, p: float, y: float) -> np.ndarray:
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def keep_out_obstacles(keep_out: list[dict], L: float) -> list[dict]:
    """The ``keep_out`` volumes (file units) as obstacles (SI): boxes, cylinders as capsules."""
    out = []
    for k in keep_out:
        m = float(k.get("margin", 0.0)) * L
        if k["kind"] == "box":
            lo = np.array([k["x"][0], k["y"][0], k["z"][0]], float) * L
            hi = np.array([k["x"][1], k["y"][1], k["z"][1]], float) * L
            out.append({"name": k["name"], "kind": "box", "centre": (lo + hi) / 2, "half_extents": (hi - lo) / 2,
                        "margin": m, "source": "keep_out"})
        else:
            c = np.array(k["centre"], float) * L
            z = np.array(k["z"], float) * L
            out.append({"name": k["name"], "kind": "capsule", "a": np.array([c[0], c[1], z[0]]),
                        "b": np.array([c[0], c[1], z[1]]), "radius": float(k["radius"]) * L, "margin": m,
                        "source": "keep_out"})
    return out


def parse_obstacles(items: list[dict], sets: list[dict], L: float, ang: Callable[[float], float],
                    error: Callable[[str, str], Exception]) -> tuple[list[dict], list[dict]]:
    """(fixed obstacles, per-model stem specs), SI, from the schema-checked ``obstacles`` list.

    ``sets``: the file's target sets (as written); ``error(field, problem)`` builds the
    exception that names the file and the field."""
    fixed, per_model = [], []
    by_name = {s["name"]: s for s in sets}
    for i, o in enumerate(items):
        where = f"obstacles[{i}]"
        k, m, name = o["kind"], float(o.get("margin", 0.0)) * L, o["name"]
        base = {"name": name, "margin": m, "source": "obstacles"}
        if k == "box":
            fixed.append({**base, "kind": "box", "centre": np.array(o["centre"], float) * L,
                          "half_extents": np.array(o["size"], float) * L / 2,
                          "rotation": _rpy(*(ang(v) for v in o.get("rpy", [0, 0, 0])))})
        elif k == "capsule":
            a, b = np.array(o["a"], float) * L, np.array(o["b"], float) * L
            fixed.append({**base, "kind": "capsule", "a": a, "b": b, "radius": float(o["radius"]) * L})
        elif k == "cylinder":
            vertical, free = ("centre" in o or "z" in o), ("a" in o or "b" in o)
            if vertical == free or (vertical and not ("centre" in o and "z" in o)) or (free and not ("a" in o and "b" in o)):
                raise error(where, "give either centre and z (a vertical cylinder) or a and b (its axis), not both")
            if vertical:
                c, z = np.array(o["centre"], float) * L, np.array(o["z"], float) * L
                if z[0] > z[1]:
                    raise error(f"{where}.z", f"got {o['z']}; allowed: [lower, upper] with lower <= upper")
                a, b = np.array([c[0], c[1], z[0]]), np.array([c[0], c[1], z[1]])
            else:
                a, b = np.array(o["a"], float) * L, np.array(o["b"], float) * L
            fixed.append({**base, "kind": "capsule", "a": a, "b": b, "radius": float(o["radius"]) * L})
        elif k == "sphere":
            fixed.append({**base, "kind": "sphere", "centre": np.array(o["centre"], float) * L,
                          "radius": float(o["radius"]) * L})
        elif k == "half_space":
            n = np.array(o["normal"], float)
            if np.linalg.norm(n) < 1e-12:
                raise error(f"{where}.normal", "is the zero vector; allowed: a non-zero normal towards the free side")
            fixed.append({**base, "kind": "half_space", "normal": n, "offset": float(o["offset"]) * L})
        elif k in ("plant_stems", "canopy"):
            s = by_name.get(o["set"])
            want = ("plant_row", "stem_sectors") if k == "plant_stems" else ("canopy_face",)
            if s is None or s["generator"]["kind"] not in want:
                have = {n: v["generator"]["kind"] for n, v in by_name.items()}
                raise error(f"{where}.set", f"got {o['set']!r}; allowed: a target set with a {' or '.join(want)} "
                            f"generator (sets: {have})")
            g = s["generator"]
            if k == "canopy":
                fixed.append({**base, **_canopy(g, np.array(s.get("approach", [0, 1, 0]), float), L,
                                                float(o["thickness"]) * L), "kind": "box"})
            elif g["kind"] == "plant_row":
                z = np.array(o.get("z", g["z"]), float) * L
                if z[0] > z[1]:
                    raise error(f"{where}.z", f"got {o['z']}; allowed: [lower, upper] with lower <= upper")
                for p in range(int(g["n_plants"])):
                    x = (g["start"][0] + p * g["spacing"]) * L
                    y = g["start"][1] * L
                    fixed.append({**base, "name": f"{name} {p + 1}", "kind": "capsule", "a": np.array([x, y, z[0]]),
                                  "b": np.array([x, y, z[1]]), "radius": float(o["radius"]) * L, "set": o["set"]})
            else:
                length = float(o.get("length", 3 * g["stem_length"])) * L
                per_model.append({**base, "set": o["set"], "radius": float(o["radius"]) * L, "length": length})
    names = [o["name"] for o in items]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise error("obstacles", f"duplicate obstacle names {dup}; allowed: unique names")
    return fixed, per_model


def _canopy(g: dict, approach: np.ndarray, L: float, thickness: float) -> dict:
    """The slab behind a canopy_face generator (file units ``g``): from the deepest target plane
    along the approach ``thickness`` further, over the face's x and z ranges."""
    a = approach / np.linalg.norm(approach)
    depth = np.array(g.get("depth", [0, 0]), float) * L
    x, z, y = np.array(g["x"], float) * L, np.array(g["z"], float) * L, float(g["y"]) * L
    face_c = np.array([x.mean(), y, z.mean()])
    c = face_c + a * (depth[1] + thickness / 2)
    # box axes: x along the row, the approach, their complement
    ex = np.array([1.0, 0.0, 0.0]) - a * a[0]
    ex = ex / np.linalg.norm(ex) if np.linalg.norm(ex) > 1e-9 else np.array([0.0, 0.0, 1.0])
    ez = np.cross(ex, a)
    R = np.stack([ex, a, ez], axis=1)
    return {"centre": c, "rotation": R, "half_extents": np.array([(x[1] - x[0]) / 2, thickness / 2, (z[1] - z[0]) / 2])}


def task_scene(obstacles: list[dict] | tuple[dict, ...]) -> Scene:
    """The fixed obstacles of a task as a :class:`~pipeline.toolkit.collision.Scene` (task frame)."""
    return scene_from(obstacles)


def target_stems(per_model: list[dict] | tuple[dict, ...], set_names: list[str], set_index: np.ndarray,
                 extra: Any) -> np.ndarray | None:
    """(N, 9) per-target stem capsule [a (3), b (3), radius, margin, present] in the task frame:
    each stem_sectors model's main stem (crossing point A +- length along s) for the targets
    of its model; present = 0 for targets without one. None if the task has none."""
    if not per_model:
        return None
    N = len(set_index)
    out = np.zeros((N, 9))
    cols = [f"stem_{c}" for c in ("ax", "ay", "az", "sx", "sy", "sz")]
    for spec in per_model:
        k = set_names.index(spec["set"])
        rows = np.flatnonzero(set_index == k)
        if not all(c in extra.columns for c in cols):
            raise ValueError(f"plant_stems {spec['name']}: the sampled targets of set {spec['set']} carry no stem "
                             f"columns {cols}")
        E = extra.iloc[rows][cols].to_numpy(float)
        A, s = E[:, :3], E[:, 3:]
        out[rows, :3] = A - spec["length"] * s
        out[rows, 3:6] = A + spec["length"] * s
        out[rows, 6] = spec["radius"]
        out[rows, 7] = spec["margin"]
        out[rows, 8] = 1.0
    return out
