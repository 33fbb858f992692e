"""Collision-planned motions: a straight joint-space segment between two waypoints is kept where
it is free; where it is not, the native OMPL driver (:mod:`pipeline.toolkit.ompl_native`) plans
around the obstacles, the path is shortcut (greedy farthest-visible, every kept segment
checked), and its via points join the motion, which the limit-keeping timing of
:mod:`pipeline.toolkit.motion` then parameterises (a quintic segment follows its straight
joint-space line, so the timed path is the checked one).

Checks run at joint-space steps of at most ``resolution`` (rad, or m for a prismatic joint);
the state validity check of the planner is the scene's clearance Function compiled to C with
the design fixed (:func:`pipeline.toolkit.collision.clearance_function`). Each segment may have
its own capsule (e.g. the stem of the target it approaches), added to its scene. A segment
the planner does not solve keeps its straight line and is reported (``failed``), never raised.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np

from .collision import (RobotModel, Scene, clearance_function, clearances, own_capsule_clearances, scene_from,
                        scene_obstacles)
from .ompl_native import PLANNERS, native_check, plan_native

log = logging.getLogger("pipeline.toolkit.planning")


@dataclass(frozen=True)
class PlanSettings:
    """Planner (an OMPL planner of :data:`pipeline.toolkit.ompl_native.PLANNERS`), check step
    [rad], budgets (validity checks, sampled states, wall-time cap [s])."""

    planner: str = "RRTConnect"
    resolution: float = 0.02
    max_checks: int = 200000
    max_samples: int = 100000
    time_limit_s: float = 20.0

    def __post_init__(self):
        if self.planner not in PLANNERS:
            raise ValueError(f"planner {self.planner!r}; allowed: {list(PLANNERS)}")


def _clear(robot: RobotModel, scene: Scene, Q: np.ndarray, p, G: np.ndarray | None) -> np.ndarray:
    c = clearances(robot, scene, Q, p)
    out = c["min"]
    if G is not None:
        out = np.minimum(out, own_capsule_clearances(robot, Q, np.broadcast_to(G, (len(Q), 9)), p).min(axis=1))
    return out


def segment_clearance(robot: RobotModel, scene: Scene, a: np.ndarray, b: np.ndarray, p, resolution: float,
                      G: np.ndarray | None = None) -> tuple[float, float]:
    """(smallest clearance [m], where along the segment 0..1) of the straight segment a -> b,
    checked at both ends and at joint-space steps of at most ``resolution`` (Euclidean, as OMPL)."""
    n = max(int(np.ceil(np.linalg.norm(b - a) / resolution)), 1)
    s = np.linspace(0.0, 1.0, n + 1)
    c = _clear(robot, scene, a + s[:, None] * (b - a), p, G)
    k = int(np.argmin(c))
    return float(c[k]), float(s[k])


def segment_free(robot: RobotModel, scene: Scene, a, b, p, resolution: float, G=None) -> bool:
    return segment_clearance(robot, scene, a, b, p, resolution, G)[0] >= 0.0


def shortcut(robot: RobotModel, scene: Scene, path: np.ndarray, p, resolution: float, G=None) -> np.ndarray:
    """The waypoints of ``path`` (m, n) kept by the greedy farthest-visible shortcut (ends kept)."""
    keep, i = [0], 0
    while i < len(path) - 1:
        j = len(path) - 1
        while j > i + 1 and not segment_free(robot, scene, path[i], path[j], p, resolution, G):
            j -= 1
        keep.append(j)
        i = j
    return path[keep]


def with_capsule(scene: Scene, G: np.ndarray | None, name: str) -> Scene:
    """``scene`` plus the present own capsule ``G`` (9,) as a fixed obstacle."""
    if G is None or G[8] <= 0:
        return scene
    extra = {"name": name, "kind": "capsule", "a": G[0:3], "b": G[3:6], "radius": G[6], "margin": G[7]}
    return scene_from(scene_obstacles(scene) + [extra])


def plan_path(robot: RobotModel, scene: Scene, Q: np.ndarray, p, settings: PlanSettings, seed: int,
              G: Sequence[np.ndarray | None] | None = None, own_name: str = "own") -> tuple[list[np.ndarray], list[dict]]:
    """Per segment k of the waypoints ``Q`` (m, n): its via points (k-th list entry, (j, n), the
    ends excluded) and a report row (straight clearance [m], whether planned, the planner's
    outcome, the planned path's clearance). ``G[k]``: segment k's own capsule or None. OMPL's
    RNG is seeded per segment from ``seed``."""
    kin = robot.kin
    pv = kin.arm.p0 if p is None else kin.arm.design_vector(p)
    lo, hi = kin.arm.joint_limits(pv)
    vias, rows = [], []
    checks: dict[int, object] = {}
    for k in range(len(Q) - 1):
        a, b = Q[k], Q[k + 1]
        g = None if G is None else G[k]
        c0, at = segment_clearance(robot, scene, a, b, pv, settings.resolution, g)
        row = {"segment": k, "straight_clearance_m": c0, "straight_closest_at": at, "planned": False}
        if c0 >= 0:
            vias.append(np.zeros((0, kin.n)))
            rows.append(row)
            continue
        key = -1 if g is None or g[8] <= 0 else k
        if key not in checks:
            sc = with_capsule(scene, g, own_name)
            f = clearance_function(robot, sc, "plan_clearance", p=pv)
            checks[key] = (f, native_check(f))
        budget = {"resolution_rad": settings.resolution, "max_checks": settings.max_checks,
                  "max_samples": settings.max_samples, "time_limit_s": settings.time_limit_s}
        s = int(np.random.SeedSequence([seed, k]).generate_state(1)[0]) or 1
        r = plan_native(checks[key][1], settings.planner, lo, hi, a, b, budget, s, bool(robot.self_pairs))
        row.update(planned=True, planner=settings.planner, outcome=r["terminated_by"], checks=r["checks"],
                   planner_time_s=r["time_s"])
        if not r["success"]:
            row["failed"] = True
            log.warning("segment %d: %s did not find a collision-free path (%s); the straight segment is kept",
                        k, settings.planner, r["terminated_by"])
            vias.append(np.zeros((0, kin.n)))
            rows.append(row)
            continue
        path = shortcut(robot, scene, r["Q"], pv, settings.resolution, g)
        cl = min(segment_clearance(robot, scene, path[j], path[j + 1], pv, settings.resolution, g)[0]
                 for j in range(len(path) - 1))
        row.update(failed=False, raw_waypoints=int(len(r["Q"])), waypoints=int(len(path)), planned_clearance_m=cl)
        vias.append(path[1:-1])
        rows.append(row)
    return vias, rows


def plan_settings(c) -> PlanSettings:
    """:class:`PlanSettings` of a validated config block (``planner``, ``resolution_rad``,
    ``max_checks``, ``max_samples``, ``time_limit_s``)."""
    return PlanSettings(c["planner"], float(c["resolution_rad"]), int(c["max_checks"]), int(c["max_samples"]),
                        float(c["time_limit_s"]))


def planned_waypoints(robot: RobotModel, scene: Scene, way: list, p, settings: PlanSettings, seed: int,
                      G: Sequence[np.ndarray | None] | None = None, own_name: str = "own") -> tuple[list, dict]:
    """The waypoints (:class:`pipeline.toolkit.motion.Waypoint`) with the via points of every planned
    segment inserted (labelled ``<from>><to>.<k>``) and the report: one row per segment (from, to,
    straight clearance, planned, outcome), the count planned and the failures."""
    from .motion import Waypoint
    Q = np.stack([w.q for w in way])
    vias, rows = plan_path(robot, scene, Q, p, settings, seed, G, own_name)
    out = [way[0]]
    for k, (a, b) in enumerate(zip(way[:-1], way[1:])):
        out += [Waypoint(f"{a.label}>{b.label}.{j + 1}", q) for j, q in enumerate(vias[k])]
        out.append(b)
        rows[k].update({"from": a.label, "to": b.label})
    failed = [{"segment": r["segment"], "from": r["from"], "to": r["to"], "outcome": r.get("outcome"),
               "straight_clearance_m": r["straight_clearance_m"]} for r in rows if r.get("failed")]
    return out, {"use": True, "planner": settings.planner, "resolution_rad": settings.resolution, "segments": rows,
                 "planned": int(sum(r["planned"] for r in rows)), "failed": failed}


def collision_block(robot: RobotModel, scene: Scene) -> dict:
    """The manifest's ``collision`` entry of a scene (read by the FMU checks' clearance)."""
    return {"base_pose": np.asarray(robot.T_base, float).tolist(), "obstacles": scene_obstacles(scene),
            "self_collision": bool(robot.self_pairs)}


def executed_clearance(report: Mapping) -> tuple[float | None, int, int]:
    """(smallest clearance [m] of the segments as executed, segments planned, segments) of a
    :func:`planned_waypoints` report: a planned segment's shortcut path, else its straight
    segment (also where planning failed). None without segments."""
    rows = report.get("segments") or []
    c = [r["planned_clearance_m"] if r.get("planned") and not r.get("failed") and "planned_clearance_m" in r
         else r["straight_clearance_m"] for r in rows]
    return (float(min(c)) if c else None), int(sum(bool(r.get("planned")) for r in rows)), len(rows)


def executed_clearance_row(quantity: str, reports, around: str):
    """The summary row of the smallest clearance over the motions' reports (:func:`executed_clearance`),
    or None without segments; ``around``: what the planned segments avoided (e.g. "the plant")."""
    from pipeline.core.summary import Headline
    got = [g for g in (executed_clearance(r) for r in reports) if g[0] is not None]
    if not got:
        return None
    return Headline(quantity, "m", None, min(g[0] for g in got),
                    f"surface distance less the margin over {sum(g[2] for g in got)} segments as executed, "
                    f"{sum(g[1] for g in got)} of them planned around {around} (OMPL); the FMU check reports it "
                    "along the simulated path")
