"""Reachable and dexterous workspace of the apple6 arm (Guo et al. 2023, Fig. 5-6).

The reachable workspace is estimated by Monte Carlo FK, as in the paper (uniform joint
draws within the ranges of Table 2). The dexterous workspace, which the paper shows
(Fig. 6) but does not define, is defined here on a grid: a grid point is dexterous when
the closed-form IK puts the tool there with at least ``k`` of ``M`` gripper approach
directions inside the joint ranges. The directions fill a cone about the horizontal
direction into the canopy (the picking direction); the roll about the approach axis is
free, because it is joint 6 alone and does not change θ1..θ5.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from casadi_models.arm import Arm
from casadi_models.kinematics import Kinematics

from pipeline.toolkit.geometry import cone_directions, frame_from_approach  # noqa: F401

from .analytic_ik import admissible, analytic_ik

AXES = ("x", "y", "z")


def sample_workspace(kin: Kinematics, lo: np.ndarray, hi: np.ndarray, n: int, rng: np.random.Generator,
                     tool_length: float = 0.0, chunk: int = 100_000) -> np.ndarray:
    """Monte Carlo tool points: joints uniform in [lo, hi] (rad), FK in chunks.

    ``tool_length`` [m] extends the tool point along the approach axis (z6), e.g. by
    the gripper. Returns (n, 3) positions in the base frame [m].
    """
    out = np.empty((n, 3))
    for start in range(0, n, chunk):
        k = min(chunk, n - start)
        Q = lo + (hi - lo) * rng.random((k, lo.size))
        if tool_length:
            T = kin.fk(Q)
            out[start:start + k] = T[:, :3, 3] + tool_length * T[:, :3, 2]
        else:
            out[start:start + k] = kin.positions(Q)
    return out


def extents(P: np.ndarray) -> dict[str, dict[str, float]]:
    """Min, max and span [m] of points P (n, 3) along x, y, z."""
    lo, hi = P.min(axis=0), P.max(axis=0)
    return {a: {"min": float(lo[i]), "max": float(hi[i]), "span": float(hi[i] - lo[i])} for i, a in enumerate(AXES)}


@dataclass(frozen=True)
class Hypothesis:
    """One way of reading the paper's workspace set-up.

    ``joint_limits_deg`` overrides the range of some joints (0-based index -> [lo, hi]
    in degrees); ``tool_length_m`` extends the tool point along the approach axis.
    """

    name: str
    joint_limits_deg: dict[int, tuple[float, float]] = field(default_factory=dict)
    tool_length_m: float = 0.0

    def limits(self, arm: Arm) -> tuple[np.ndarray, np.ndarray]:
        lo, hi = (x.copy() for x in arm.joint_limits())
        for i, (a, b) in self.joint_limits_deg.items():
            lo[int(i)], hi[int(i)] = np.radians(a), np.radians(b)
        return lo, hi


def extent_table(arm: Arm, kin: Kinematics, hypotheses: list[Hypothesis], n: int, seed_rng,
                 paper_span: dict[str, float]) -> list[dict]:
    """Monte Carlo spans under each hypothesis beside the paper's spans.

    ``seed_rng(name)`` returns the generator of one hypothesis. Each row holds the
    spans [m], their relative differences to the paper and the largest of those.
    """
    rows = []
    for h in hypotheses:
        lo, hi = h.limits(arm)
        P = sample_workspace(kin, lo, hi, n, seed_rng(h.name), tool_length=h.tool_length_m)
        ext = extents(P)
        rel = {a: ext[a]["span"] / paper_span[a] - 1.0 for a in AXES}
        rows.append({"hypothesis": h.name, **{f"{a}_span_m": ext[a]["span"] for a in AXES},
                     **{f"{a}_rel_diff": rel[a] for a in AXES},
                     "max_abs_rel_diff": max(abs(v) for v in rel.values())})
    return rows


def poses(points: np.ndarray, R: np.ndarray) -> np.ndarray:
    """Homogeneous poses (N, 4, 4) from positions (N, 3) and rotations (N, 3, 3)."""
    T = np.zeros((points.shape[0], 4, 4))
    T[:, :3, :3], T[:, :3, 3], T[:, 3, 3] = R, points, 1.0
    return T


def reachable_directions(arm: Arm, points: np.ndarray, directions: np.ndarray, chunk: int = 50_000) -> np.ndarray:
    """(N, M) bool: point i is reachable with approach direction j (roll free, joints in range)."""
    M = directions.shape[0]
    out = np.zeros((points.shape[0], M), dtype=bool)
    R = frame_from_approach(directions)
    for j in range(M):
        for s in range(0, points.shape[0], chunk):
            P = points[s:s + chunk]
            Q, _ = analytic_ik(arm, poses(P, np.repeat(R[j][None], P.shape[0], axis=0)))
            _, ok = admissible(arm, Q, free_joints=(5,))
            out[s:s + chunk, j] = ok.any(axis=1)
    return out


def grid(lo: np.ndarray, hi: np.ndarray, step: float) -> np.ndarray:
    """Cell centres (N, 3) of a regular grid with spacing ``step`` [m] covering [lo, hi]."""
    axes = [np.arange(l + step / 2, h, step) for l, h in zip(lo, hi)]
    return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)


def in_box(P: np.ndarray, lo, hi) -> np.ndarray:
    """(N,) bool: points inside the axis-aligned box [lo, hi]."""
    return np.all((P >= np.asarray(lo)) & (P <= np.asarray(hi)), axis=1)
