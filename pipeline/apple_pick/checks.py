"""Checks on every trajectory table: continuity, joint ranges, speed limits, keep-out.

Each check returns a list of :class:`Violation` records naming the segment and the
time; nothing is dropped. Within one segment and joint, consecutive offending samples
are one violation (first time, worst time, worst value, number of samples).
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
import pandas as pd

from casadi_models.kinematics import Kinematics
from pipeline.toolkit.trajectory import joint_arrays


@dataclass(frozen=True)
class Violation:
    """One violated check: where (segment, time [s], joint) and by how much."""

    check: str
    trajectory: str
    segment: int
    t_first: float
    t_worst: float
    joint: int | None  # 1-based; None for checks on the tool point
    value: float
    limit: float
    n_samples: int

    def as_dict(self) -> dict:
        return asdict(self)


def _group(check: str, name: str, t: np.ndarray, seg: np.ndarray, bad: np.ndarray, value: np.ndarray,
           limit: np.ndarray | float, joint: int | None) -> list[Violation]:
    """One violation per segment over the samples flagged in ``bad`` (worst = largest ``value``)."""
    out = []
    limit = np.broadcast_to(np.asarray(limit, dtype=float), t.shape)
    for s in np.unique(seg[bad]):
        idx = np.flatnonzero(bad & (seg == s))
        w = idx[np.argmax(value[idx])]
        out.append(Violation(check, name, int(s), float(t[idx[0]]), float(t[w]), joint, float(value[w]),
                             float(limit[w]), int(idx.size)))
    return out


def check_continuity(df: pd.DataFrame, name: str, safety: float = 2.0, atol: float = 1e-9) -> list[Violation]:
    """q, qd and qdd continuous between samples, in particular across segment joints.

    Each step is predicted from the previous sample by Taylor expansion
    (q + qd dt + qdd dt^2/2, qd + qdd dt, qdd); a trajectory whose jerk is bounded by J
    misses by at most J dt^3/6, J dt^2/2 and J dt. J is estimated from the steps inside
    the segments, so a jump at a segment joint shows as a defect far above the bound.
    """
    t, q, qd, qdd = joint_arrays(df)
    seg = df["segment"].to_numpy()
    dt = np.diff(t)[:, None]
    if t.size < 3:
        return []
    defects = {
        "position": (q[1:] - q[:-1] - qd[:-1] * dt - 0.5 * qdd[:-1] * dt**2, dt**3 / 6),
        "velocity": (qd[1:] - qd[:-1] - qdd[:-1] * dt, dt**2 / 2),
        "acceleration": (qdd[1:] - qdd[:-1], dt),
    }
    inner = (seg[1:] == seg[:-1])[:, None]
    jerk = np.max(np.where(inner, np.abs(qdd[1:] - qdd[:-1]) / dt, 0.0), axis=0)  # per joint
    out = []
    for what, (d, scale) in defects.items():
        bound = safety * jerk[None, :] * scale + atol
        for j in range(q.shape[1]):
            bad = np.abs(d[:, j]) > bound[:, j]
            out += _group(f"continuity_{what}", name, t[1:], seg[1:], bad, np.abs(d[:, j]), bound[:, j], j + 1)
    return out


def check_joint_ranges(df: pd.DataFrame, name: str, lo: np.ndarray, hi: np.ndarray,
                       tol: float = 1e-9) -> list[Violation]:
    """Every sample (not only via points) within [lo, hi] [rad]; value = excess [rad]."""
    t, q, _, _ = joint_arrays(df)
    seg = df["segment"].to_numpy()
    out = []
    for j in range(q.shape[1]):
        excess = np.maximum(q[:, j] - hi[j], lo[j] - q[:, j])
        out += _group("joint_range", name, t, seg, excess > tol, excess, 0.0, j + 1)
    return out


def check_peaks(df: pd.DataFrame, name: str, qd_max: np.ndarray, qdd_max: np.ndarray) -> list[Violation]:
    """|qd| <= qd_max [rad/s] and |qdd| <= qdd_max [rad/s^2] per joint, at every sample."""
    t, _, qd, qdd = joint_arrays(df)
    seg = df["segment"].to_numpy()
    out = []
    for label, arr, lim in (("joint_speed", qd, qd_max), ("joint_acceleration", qdd, qdd_max)):
        for j in range(arr.shape[1]):
            v = np.abs(arr[:, j])
            out += _group(label, name, t, seg, v > lim[j], v, lim[j], j + 1)
    return out


def tool_motion(df: pd.DataFrame, kin: Kinematics, base: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Tool positions (k, 3) in the world frame [m] and tool speeds (k,) [m/s]."""
    _, q, qd, _ = joint_arrays(df)
    P = kin.positions(q) + base
    J = kin.jacobian(q)
    v = np.linalg.norm(np.einsum("kij,kj->ki", J[:, :3, :], qd), axis=1)
    return P, v


def check_tool_speed(df: pd.DataFrame, name: str, speed: np.ndarray, v_max: float) -> list[Violation]:
    """Tool speed [m/s] at most ``v_max`` at every sample."""
    seg = df["segment"].to_numpy()
    return _group("tool_speed", name, df["t"].to_numpy(), seg, speed > v_max, speed, v_max, None)


def penetration(P: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """Depth [m] of points P (k, 3) inside the box [lo, hi]; <= 0 outside."""
    return np.min(np.minimum(P - lo, hi - P), axis=1)


def check_keep_out(df: pd.DataFrame, name: str, P: np.ndarray, segments: list[dict], lo: np.ndarray,
                   hi: np.ndarray) -> list[Violation]:
    """No tool point of a transfer segment (between Pr and H) inside the keep-out box."""
    seg = df["segment"].to_numpy()
    transfer = np.isin(seg, [s["id"] for s in segments if s["kind"] == "transfer"])
    depth = penetration(P, lo, hi)
    return _group("keep_out", name, df["t"].to_numpy(), seg, transfer & (depth > 0), depth, 0.0, None)


def body_clearance(df: pd.DataFrame, kin: Kinematics, base: np.ndarray, lo: np.ndarray, hi: np.ndarray,
                   margin: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Clearance [m] of the arm's capsule bodies (arm file collision block) to the crown box
    [lo, hi] (world) less ``margin`` at every sample, with the closest body per sample."""
    from pipeline.toolkit.collision import arm_robot_model, closest, scene_from
    _, q, _, _ = joint_arrays(df)
    T = np.eye(4)
    T[:3, 3] = base
    robot = arm_robot_model(kin, T)
    scene = scene_from([{"name": "crown", "kind": "box", "centre": (lo + hi) / 2, "half_extents": (hi - lo) / 2,
                         "margin": margin}])
    # the arm's own links are not this check's business (the planner keeps them apart): scene only
    d = closest(robot, scene, q, None, self_collision=False)
    return d["clearance"], d["body"], d["obstacle"]


def check_clearance(df: pd.DataFrame, name: str, clearance: np.ndarray, segments: list[dict]) -> list[Violation]:
    """No body of the arm within the keep-out margin of the crown on a transfer segment (between
    Pr and H): the keep-out check of the tool point extended to every capsule of the arm."""
    seg = df["segment"].to_numpy()
    transfer = np.isin(seg, [s["id"] for s in segments if s["kind"] == "transfer"])
    return _group("clearance", name, df["t"].to_numpy(), seg, transfer & (clearance < 0), -clearance, 0.0, None)


def peaks(df: pd.DataFrame) -> dict[str, list[float]]:
    """Peak |qd| [rad/s] and |qdd| [rad/s^2] per joint."""
    _, _, qd, qdd = joint_arrays(df)
    return {"qd_peak_rad_s": np.abs(qd).max(axis=0).tolist(), "qdd_peak_rad_s2": np.abs(qdd).max(axis=0).tolist()}


def approach_deviation(P: np.ndarray, seg: np.ndarray, segments: list[dict]) -> float:
    """Largest distance [m] of the tool path from the straight line Pr-P on approach and
    retreat segments (a joint-space quintic does not move the tool on a line); 0 if none."""
    worst = 0.0
    for s in segments:
        if s["kind"] not in ("approach", "retreat"):
            continue
        X = P[seg == s["id"]]
        if len(X) < 2:
            continue
        a, b = X[0], X[-1]
        u = (b - a) / max(np.linalg.norm(b - a), 1e-12)
        r = (X - a) - np.outer((X - a) @ u, u)
        worst = max(worst, float(np.linalg.norm(r, axis=1).max()))
    return worst
