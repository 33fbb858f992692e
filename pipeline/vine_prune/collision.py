"""Collision model of Prubot in the vine row (Molaei & Ghatrehsamani 2022, Sections 4, 6, 10).

The robot links are capsules around the segments between successive distinct frame origins
of the CasADi FK (``kin.frames``): base -> shoulder (l1), upper arm (l2), forearm (l3) with
the paper's link radius of 0.1 m (Section 6), and the pruning end-effector (l4) with its own
radius. The vine row (world frame of :mod:`pipeline.vine_prune.evaluation`: x along the row,
y from the trunk towards the robot, z up, trunk foot at the origin) is made of capsules
(trunk, wire 1, posts, kept canes), one sphere (the vine head) and two half-spaces (the
ground and the platform wall the base is fixed to). All distances are vectorised over a
batch of N postures; a posture is free when every clearance is >= 0 (touching is allowed,
which is how l1 = 0.45 m gives exactly the link radius of wall clearance at the joint-2
limits).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from casadi_models.kinematics import Kinematics

EPS = 1e-12


@dataclass(frozen=True)
class Scene:
    """Static obstacles [m, world]: capsules (a, b, r), spheres (c, r), half-spaces n.x >= c."""

    cap_a: np.ndarray      # (K, 3) capsule segment starts
    cap_b: np.ndarray      # (K, 3) capsule segment ends
    cap_r: np.ndarray      # (K,) radii
    cap_names: tuple[str, ...]
    sph_c: np.ndarray      # (S, 3) sphere centres
    sph_r: np.ndarray      # (S,)
    sph_names: tuple[str, ...]
    plane_n: np.ndarray    # (P, 3) outward unit normals of the free side
    plane_c: np.ndarray    # (P,) free side: n . x >= c
    plane_names: tuple[str, ...]


def vine_scene(c: Mapping[str, Any], A: float, B: float, wall_y: float, canes: np.ndarray) -> Scene:
    """The vine row as primitives from the ``planning.scene`` settings ``c``.

    Trunk: vertical capsule from the ground to the head (radius ``trunk_radius_m``); head:
    sphere at height A (``head_radius_m``); wire 1: horizontal capsule at height A between
    the posts at x = +-``post_spacing_m``/2 (``wire_radius_m``); posts: vertical capsules to
    ``post_height_m``; kept canes: capsules from the head to each cane end in ``canes`` (M, 3)
    (``cane_radius_m``); ground z >= 0; platform wall y <= ``wall_y``.
    """
    h = c["post_spacing_m"] / 2
    head = np.array([0.0, 0.0, A])
    a = [np.zeros(3), np.array([-h, 0.0, A]), np.array([-h, 0.0, 0.0]), np.array([h, 0.0, 0.0])]
    b = [head, np.array([h, 0.0, A]), np.array([-h, 0.0, c["post_height_m"]]), np.array([h, 0.0, c["post_height_m"]])]
    r = [c["trunk_radius_m"], c["wire_radius_m"], c["post_radius_m"], c["post_radius_m"]]
    names = ["trunk", "wire 1", "post", "post"]
    for x in np.atleast_2d(canes):
        a.append(head); b.append(np.asarray(x, float)); r.append(c["cane_radius_m"]); names.append("cane")
    return Scene(np.array(a), np.array(b), np.array(r), tuple(names),
                 head[None], np.array([c["head_radius_m"]]), ("head",),
                 np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0]]), np.array([0.0, -wall_y]), ("ground", "wall"))


def link_segments(kin: Kinematics, p=None, tol: float = 1e-9) -> list[tuple[int, int]]:
    """Frame index pairs (i, j) of the links: successive distinct origins at the zero posture."""
    O = kin.frames(np.zeros(kin.n), p)[:, :3, 3]
    keep = [0] + [k for k in range(1, len(O)) if np.linalg.norm(O[k] - O[k - 1]) > tol]
    return list(zip(keep[:-1], keep[1:]))


@dataclass(frozen=True)
class RobotModel:
    """Capsule links of an arm: frame pairs, radii, pairs checked for self-collision."""

    kin: Kinematics
    T_base: np.ndarray                 # (4, 4) world pose of the base
    segments: tuple[tuple[int, int], ...]
    radii: np.ndarray                  # (L,)
    self_pairs: tuple[tuple[int, int], ...]  # non-adjacent link pairs
    wall_exempt: tuple[int, ...]       # links fixed to the wall (the first)

    def capsules(self, Q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Link segment ends (N, L, 3) each [m, world] of postures Q (N, n)."""
        O = self.kin.frames(np.atleast_2d(Q))[:, :, :3, 3] @ self.T_base[:3, :3].T + self.T_base[:3, 3]
        i, j = np.array(self.segments).T
        return O[:, i], O[:, j]


def robot_model(kin: Kinematics, T_base: np.ndarray, link_radius: float, tool_radius: float) -> RobotModel:
    """Capsules of radius ``link_radius`` [m], the last (end-effector) ``tool_radius`` [m]."""
    seg = link_segments(kin)
    r = np.full(len(seg), float(link_radius))
    r[-1] = tool_radius
    pairs = tuple((i, j) for i in range(len(seg)) for j in range(i + 2, len(seg)))
    return RobotModel(kin, np.asarray(T_base, float), tuple(seg), r, pairs, (0,))


def point_segment_distance(P: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance [m] of points P (..., 3) to segments a-b (..., 3) (broadcast)."""
    d = b - a
    t = np.clip(np.sum((P - a) * d, -1) / np.maximum(np.sum(d * d, -1), EPS), 0.0, 1.0)
    return np.linalg.norm(P - (a + t[..., None] * d), axis=-1)


def segment_distance(a1: np.ndarray, b1: np.ndarray, a2: np.ndarray, b2: np.ndarray) -> np.ndarray:
    """Distance [m] between segments a1-b1 and a2-b2 (..., 3), broadcast (Ericson 2005, 5.1.9)."""
    d1, d2, r = b1 - a1, b2 - a2, a1 - a2
    a, e, f = np.sum(d1 * d1, -1), np.sum(d2 * d2, -1), np.sum(d2 * r, -1)
    c, bb = np.sum(d1 * r, -1), np.sum(d1 * d2, -1)
    den = a * e - bb * bb
    s = np.where(den > EPS * np.maximum(a * e, EPS), np.clip((bb * f - c * e) / np.maximum(den, EPS), 0, 1), 0.0)
    t = (bb * s + f) / np.maximum(e, EPS)
    # t outside [0, 1]: clamp it and recompute s for the clamped t
    s = np.where(t < 0, np.clip(-c / np.maximum(a, EPS), 0, 1), np.where(t > 1, np.clip((bb - c) / np.maximum(a, EPS), 0, 1), s))
    t = np.clip(t, 0, 1)
    return np.linalg.norm(a1 + s[..., None] * d1 - (a2 + t[..., None] * d2), axis=-1)


def clearances(robot: RobotModel, scene: Scene, Q: np.ndarray) -> dict[str, np.ndarray]:
    """Smallest surface distances [m] per posture (N,): to the environment and between links.

    Negative = penetration. Keys ``environment``, ``self`` and ``min``.
    """
    a, b = robot.capsules(Q)                      # (N, L, 3)
    r = robot.radii
    A_, B_ = a[:, :, None], b[:, :, None]         # (N, L, 1, 3)
    d_cap = segment_distance(A_, B_, scene.cap_a[None, None], scene.cap_b[None, None]) - r[:, None] - scene.cap_r
    d_sph = point_segment_distance(scene.sph_c[None, None], A_, B_) - r[:, None] - scene.sph_r
    s = np.minimum(a @ scene.plane_n.T, b @ scene.plane_n.T) - scene.plane_c - r[:, None]   # (N, L, P)
    wall = scene.plane_names.index("wall")
    s[:, list(robot.wall_exempt), wall] = np.inf
    env = np.minimum(np.minimum(d_cap.min((1, 2)), d_sph.min((1, 2))), s.min((1, 2)))
    if robot.self_pairs:
        i, j = np.array(robot.self_pairs).T
        own = (segment_distance(a[:, i], b[:, i], a[:, j], b[:, j]) - r[i] - r[j]).min(1)
    else:
        own = np.full(len(env), np.inf)
    return {"environment": env, "self": own, "min": np.minimum(env, own)}


def is_free(robot: RobotModel, scene: Scene, Q: np.ndarray, self_collision: bool = True) -> np.ndarray:
    """Collision-free flags (N,) of postures Q (N, n)."""
    c = clearances(robot, scene, Q)
    return (c["min"] if self_collision else c["environment"]) >= 0.0


def _clip01(x):
    import casadi as ca
    return ca.fmin(ca.fmax(x, 0.0), 1.0)


def _point_segment_sx(P, a, b):
    import casadi as ca
    d = b - a
    t = _clip01(ca.dot(P - a, d) / ca.fmax(ca.dot(d, d), EPS))
    return ca.norm_2(P - (a + t * d))


def _segment_sx(a1, b1, a2, b2):
    """CasADi form of :func:`segment_distance` (same clamping, no degenerate segments)."""
    import casadi as ca
    d1, d2, r = b1 - a1, b2 - a2, a1 - a2
    a, e, f, c, bb = ca.dot(d1, d1), ca.dot(d2, d2), ca.dot(d2, r), ca.dot(d1, r), ca.dot(d1, d2)
    den = a * e - bb * bb
    s = ca.if_else(den > EPS * a * e, _clip01((bb * f - c * e) / ca.fmax(den, EPS)), 0.0)
    t = (bb * s + f) / e
    s = ca.if_else(t < 0, _clip01(-c / a), ca.if_else(t > 1, _clip01((bb - c) / a), s))
    t = _clip01(t)
    return ca.norm_2(a1 + s * d1 - (a2 + t * d2))


def clearance_function(robot: RobotModel, scene: Scene):
    """CasADi Function q (n,) -> (environment, self) smallest clearances [m] (as :func:`clearances`).

    The scene and design are constants, so one call costs a few microseconds: this is the
    planners' state validity check (one posture at a time).
    """
    import casadi as ca
    kin = robot.kin
    q = ca.SX.sym("q", kin.n)
    F = kin.frames_fn(q, kin.arm.p0)
    R, o = ca.DM(robot.T_base[:3, :3]), ca.DM(robot.T_base[:3, 3])
    O = [R @ F[:3, 4 * k + 3] + o for k in range(F.shape[1] // 4)]
    links = [(O[i], O[j], float(rr)) for (i, j), rr in zip(robot.segments, robot.radii)]
    env = []
    wall = scene.plane_names.index("wall")
    for li, (a, b, rr) in enumerate(links):
        env += [_segment_sx(a, b, ca.DM(ca_), ca.DM(cb)) - rr - cr for ca_, cb, cr in zip(scene.cap_a, scene.cap_b, scene.cap_r)]
        env += [_point_segment_sx(ca.DM(c), a, b) - rr - cr for c, cr in zip(scene.sph_c, scene.sph_r)]
        env += [ca.fmin(ca.dot(ca.DM(n), a), ca.dot(ca.DM(n), b)) - pc - rr
                for k, (n, pc) in enumerate(zip(scene.plane_n, scene.plane_c)) if not (k == wall and li in robot.wall_exempt)]
    own = [_segment_sx(*links[i][:2], *links[j][:2]) - links[i][2] - links[j][2] for i, j in robot.self_pairs]
    own = ca.mmin(ca.vertcat(*own)) if own else ca.inf
    return ca.Function("vine_clearance", [q], [ca.mmin(ca.vertcat(*env)), own], ["q"], ["environment", "self"])
