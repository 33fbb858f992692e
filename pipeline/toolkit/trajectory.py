"""Joint-space quintic trajectories (as MATLAB's ``jtraj``) and the trajectory table.

A trajectory table is a CSV with columns ``t, segment, q1..qn, qd1..qdn, qdd1..qdn``
in SI units (s, rad or m, per s, per s^2). It is the contract between the studies
that plan motions and the FMU check that co-simulates them.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd


def quintic(q0, q1, T: float, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Quintic from ``q0`` to ``q1`` in time ``T`` with zero end velocity and acceleration.

    Parameters
    ----------
    q0, q1 : (n,) start and end joint vectors.
    T : duration [s], > 0.
    t : (k,) times in [0, T] [s].

    Returns q, qd, qdd, each (k, n). The peak speed is 1.875 |dq| / T at T/2 and the
    peak acceleration (10 / sqrt(3)) |dq| / T^2.
    """
    q0, q1 = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
    if not (np.isfinite(T) and T > 0):
        raise ValueError(f"quintic: duration T must be a finite number > 0 s, got {T!r}")
    if q0.shape != q1.shape or not (np.all(np.isfinite(q0)) and np.all(np.isfinite(q1))):
        raise ValueError("quintic: q0 and q1 must be finite vectors of the same length")
    s = np.clip(np.asarray(t, dtype=float) / T, 0.0, 1.0)[:, None]
    dq = (q1 - q0)[None, :]
    # s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 and its derivatives.
    pos = 10 * s**3 - 15 * s**4 + 6 * s**5
    vel = (30 * s**2 - 60 * s**3 + 30 * s**4) / T
    acc = (60 * s - 180 * s**2 + 120 * s**3) / T**2
    return q0[None, :] + dq * pos, dq * vel, dq * acc


# Peaks of the unit quintic s(tau): max ds/dtau = 1.875 at tau = 1/2, max d2s/dtau2 = 10/sqrt(3).
QUINTIC_PEAK_VELOCITY = 1.875
QUINTIC_PEAK_ACCELERATION = 10.0 / np.sqrt(3.0)


def limit_durations(Q: np.ndarray, T_min: float, dt: float, qd_max, qdd_max, margin: float = 1.0,
                    speed_fn=None, v_max: float | None = None, n_probe: int = 101) -> np.ndarray:
    """Shortest quintic segment durations through via points ``Q`` (m+1, n) within limits.

    Each segment lasts at least ``T_min`` s and long enough that its peak joint speed stays
    within ``margin * qd_max`` and its peak acceleration within ``margin * qdd_max``
    (per joint). With ``speed_fn(q, qd) -> (k,)`` (e.g. the tool speed [m/s]) and ``v_max``,
    that speed stays within ``margin * v_max`` too. All three scale exactly with 1/T or
    1/T^2 along a fixed joint path, so one evaluation at ``T_min`` gives the duration.
    Durations are rounded up to whole multiples of ``dt``.
    """
    Q = np.asarray(Q, dtype=float)
    dQ = np.abs(np.diff(Q, axis=0))
    qd_max, qdd_max = (np.broadcast_to(np.asarray(x, dtype=float), (Q.shape[1],)) for x in (qd_max, qdd_max))
    if not (0 < margin <= 1):
        raise ValueError(f"limit_durations: margin must be in (0, 1], got {margin!r}")
    ratio = np.maximum.reduce([
        np.ones(len(dQ)),
        (QUINTIC_PEAK_VELOCITY * dQ / (T_min * margin * qd_max)).max(axis=1),
        np.sqrt((QUINTIC_PEAK_ACCELERATION * dQ / (T_min**2 * margin * qdd_max)).max(axis=1)),
    ])
    if speed_fn is not None and v_max is not None:
        t = np.linspace(0.0, T_min, n_probe)
        for k in range(len(dQ)):
            q, qd, _ = quintic(Q[k], Q[k + 1], T_min, t)
            ratio[k] = max(ratio[k], float(np.max(speed_fn(q, qd))) / (margin * v_max))
    return np.ceil(T_min * ratio / dt - 1e-9) * dt


def via_point_trajectory(Q: np.ndarray, durations, dt: float) -> pd.DataFrame:
    """Chain quintic segments through via points ``Q`` (m+1, n) with the given durations.

    Each segment is sampled every ``dt`` seconds including both ends; the shared
    instant between two segments appears once (it belongs to the later segment).
    """
    Q = np.asarray(Q, dtype=float)
    durations = np.broadcast_to(np.asarray(durations, dtype=float), (Q.shape[0] - 1,))
    if not (np.isfinite(dt) and dt > 0):
        raise ValueError(f"via_point_trajectory: dt must be > 0 s, got {dt!r}")
    parts, t0 = [], 0.0
    for k, T in enumerate(durations):
        steps = max(int(round(T / dt)), 1)
        t = np.linspace(0.0, T, steps + 1)
        if k < len(durations) - 1:
            t = t[:-1]
        q, qd, qdd = quintic(Q[k], Q[k + 1], T, t)
        parts.append(trajectory_frame(t0 + t, np.full(t.size, k), q, qd, qdd))
        t0 += T
    return pd.concat(parts, ignore_index=True)


def trajectory_frame(t, segment, q, qd, qdd) -> pd.DataFrame:
    """A trajectory table from arrays (k,), (k,), (k, n) x 3."""
    n = q.shape[1]
    cols = {"t": t, "segment": np.asarray(segment, dtype=int)}
    for name, arr in (("q", q), ("qd", qd), ("qdd", qdd)):
        for i in range(n):
            cols[f"{name}{i + 1}"] = arr[:, i]
    return pd.DataFrame(cols)


def joint_arrays(df: pd.DataFrame) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """t, q, qd, qdd arrays from a trajectory table."""
    n = sum(1 for c in df.columns if c.startswith("q") and c[1:].isdigit())
    get = lambda p: df[[f"{p}{i + 1}" for i in range(n)]].to_numpy()  # noqa: E731
    return df["t"].to_numpy(), get("q"), get("qd"), get("qdd")


def write_trajectory(df: pd.DataFrame, path: str | Path) -> None:
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    df.to_csv(path, index=False, float_format="%.12g")


def read_trajectory(path: str | Path) -> pd.DataFrame:
    df = pd.read_csv(path)
    missing = {"t", "segment", "q1", "qd1", "qdd1"} - set(df.columns)
    if missing:
        raise ValueError(f"{path}: not a trajectory table, missing columns {sorted(missing)}")
    return df
