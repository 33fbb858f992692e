"""Closed-form inverse kinematics of the apple6 arm (Guo et al. 2023, Eq. 4-9).

The arm has the structure of a UR-type 6R arm: a shoulder offset ``d1``, two parallel
links ``a2, a3``, and a wrist with offsets ``d4, d5, d6`` (standard DH, Table 2). Every
pose has up to eight solutions, one per choice of the signs in Eq. 4 (shoulder, θ1),
Eq. 8 (wrist, θ5) and Eq. 6 (elbow, θ3).

Where the printed equations are garbled we use the derivation below (each step is
checked by the round-trip tests):

* Eq. 4 (θ1) is correct as printed: the wrist point ``o5 = p - d6 a`` lies at distance
  ``d4`` from the arm plane, ``s1 o5x - c1 o5y = d4``.
* Eq. 8 (θ5) is correct: ``c5 = a . z1 = a_x s1 - a_y c1``.
* Eq. 9 (θ6) is garbled (``n_y o_x`` for ``n_y c1``, and arguments swapped): from
  ``n . z1 = c6 s5`` and ``o . z1 = -s6 s5`` we use
  ``θ6 = atan2(-(o_x s1 - o_y c1)/s5, (n_x s1 - n_y c1)/s5)``.
* Eq. 7 (θ234) is correct: ``z4 = -(s6 n + c6 o)``.
* In ``m`` (under Eq. 9) the term ``90(a_x c1 + a_y s1)`` must be ``d6 = 80``; ``n`` is
  correct. Eq. 6 reads ``m^2 + n^2`` for the printed ``m_2 + n_2``; Eq. 5 is used in the
  equivalent form ``θ2 = atan2(n, m) - atan2(a3 s3, a2 + a3 c3)``.
* Eq. 3 prints ``n_y = c6(c5 s1 c234 - c1 s5) - s6 s5 s234``; the DH product gives
  ``- s6 s1 s234`` in the last term (the pipeline uses the DH product, not Eq. 3).

At ``s5 = 0`` (wrist singularity) θ6 and θ234 are coupled; we then set θ6 = 0.
"""
from __future__ import annotations

from dataclasses import dataclass
from itertools import product

import numpy as np

from casadi_models.arm import Arm

# Branch order: (shoulder, wrist, elbow) signs, as in Eq. 4, 8, 6.
BRANCHES = tuple(product((1, -1), (1, -1), (1, -1)))
BRANCH_NAMES = tuple(f"shoulder{'+-'[s < 0]}wrist{'+-'[w < 0]}elbow{'+-'[e < 0]}" for s, w, e in BRANCHES)
SINGULAR_EPS = 1e-9


@dataclass(frozen=True)
class UR6Geometry:
    """The six lengths of a UR-type standard-DH 6R arm [m]."""

    d1: float
    a2: float
    a3: float
    d4: float
    d5: float
    d6: float


def geometry_of(arm: Arm) -> UR6Geometry:
    """Check that ``arm`` has the UR-type structure of Table 2 and return its lengths.

    Raises ValueError naming the arm file and the DH entry that does not fit.
    """
    if arm.n != 6 or arm.joint_types != "RRRRRR" or arm.convention != "standard":
        raise ValueError(f"{arm.path}: analytic IK needs a standard-DH 6R arm, got "
                         f"{arm.convention} {arm.joint_types}")
    want_alpha = (np.pi / 2, 0.0, 0.0, np.pi / 2, -np.pi / 2, 0.0)
    zero_a, zero_d = (0, 3, 4, 5), (1, 2)
    for i, j in enumerate(arm.joints):
        checks = [("alpha", arm.resolve(j.alpha), want_alpha[i]), ("theta", arm.resolve(j.theta), 0.0)]
        if i in zero_a:
            checks.append(("a", arm.resolve(j.a), 0.0))
        if i in zero_d:
            checks.append(("d", arm.resolve(j.d), 0.0))
        for name, got, want in checks:
            if abs(got - want) > 1e-12:
                raise ValueError(f"{arm.path}: joints[{i}].{name} = {got:g}; the analytic IK "
                                 f"(Guo et al. 2023, Eq. 4-9) needs {want:g}")
    if arm.tool_d != 0.0:
        raise ValueError(f"{arm.path}: tool.d must be 0 for the analytic IK, got {arm.tool_d}")
    r = arm.resolve
    J = arm.joints
    return UR6Geometry(r(J[0].d), r(J[1].a), r(J[2].a), r(J[3].d), r(J[4].d), r(J[5].d))


def analytic_ik(arm: Arm, T: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """All eight closed-form IK branches of tool poses ``T``.

    Parameters
    ----------
    arm : a UR-type arm (see :func:`geometry_of`).
    T : (4, 4) or (N, 4, 4) tool poses in the base frame [m].

    Returns
    -------
    Q : (N, 8, 6) joint angles [rad] in ``BRANCHES`` order, wrapped to (-pi, pi]; NaN
        where the branch does not exist (target out of reach of that branch).
    exists : (N, 8) bool, the branch exists geometrically (joint limits not applied;
        see :func:`admissible`).
    """
    g = geometry_of(arm)
    T = np.asarray(T, dtype=float).reshape(-1, 4, 4)
    if not np.all(np.isfinite(T)):
        raise ValueError("analytic_ik: target poses must be finite (got NaN or inf)")
    nx, ny, nz = T[:, 0, 0], T[:, 1, 0], T[:, 2, 0]
    ox, oy, oz = T[:, 0, 1], T[:, 1, 1], T[:, 2, 1]
    ax, ay, az = T[:, 0, 2], T[:, 1, 2], T[:, 2, 2]
    px, py, pz = T[:, 0, 3], T[:, 1, 3], T[:, 2, 3]
    N = T.shape[0]
    Q = np.full((N, 8, 6), np.nan)
    # Eq. 4: wrist point o5 = p - d6 a is d4 off the arm plane.
    wx, wy = px - g.d6 * ax, py - g.d6 * ay
    r2 = wx**2 + wy**2 - g.d4**2
    for b, (s_sh, s_wr, s_el) in enumerate(BRANCHES):
        with np.errstate(invalid="ignore"):
            th1 = np.arctan2(-wy, -wx) - np.arctan2(g.d4, s_sh * np.sqrt(r2))
            s1, c1 = np.sin(th1), np.cos(th1)
            # Eq. 8
            c5 = np.clip(ax * s1 - ay * c1, -1.0, 1.0)
            th5 = s_wr * np.arccos(c5)
            s5 = np.sin(th5)
            # Eq. 9 (derived; see module docstring)
            sing = np.abs(s5) < SINGULAR_EPS
            s5_safe = np.where(sing, 1.0, s5)
            th6 = np.where(sing, 0.0, np.arctan2(-(ox * s1 - oy * c1) / s5_safe, (nx * s1 - ny * c1) / s5_safe))
            s6, c6 = np.sin(th6), np.cos(th6)
            # Eq. 7: theta234 from z4 = -(s6 n + c6 o)
            th234 = np.arctan2(-s6 * (nx * c1 + ny * s1) - c6 * (ox * c1 + oy * s1), oz * c6 + nz * s6)
            # m, n under Eq. 9 (with d6 in the approach term)
            zr = -(s6 * (nx * c1 + ny * s1) + c6 * (ox * c1 + oy * s1))
            zz = -(s6 * nz + c6 * oz)
            m = px * c1 + py * s1 - g.d6 * (ax * c1 + ay * s1) - g.d5 * zr
            n = pz - g.d1 - g.d6 * az - g.d5 * zz
            # Eq. 6 and Eq. 5
            c3 = (m**2 + n**2 - g.a2**2 - g.a3**2) / (2 * g.a2 * g.a3)
            th3 = s_el * np.arccos(np.where(np.abs(c3) <= 1.0 + 1e-12, np.clip(c3, -1, 1), np.nan))
            th2 = np.arctan2(n, m) - np.arctan2(g.a3 * np.sin(th3), g.a2 + g.a3 * np.cos(th3))
            th4 = th234 - th2 - th3
        q = np.stack([th1, th2, th3, th4, th5, th6], axis=1)
        Q[:, b, :] = _wrap(q)
    exists = np.all(np.isfinite(Q), axis=2)
    return Q, exists


def _wrap(q: np.ndarray) -> np.ndarray:
    """Angles wrapped to (-pi, pi]."""
    return np.pi - np.mod(np.pi - q, 2 * np.pi)


def admissible(arm: Arm, Q: np.ndarray, q_ref: np.ndarray | None = None,
               free_joints: tuple[int, ...] = ()) -> tuple[np.ndarray, np.ndarray]:
    """Shift each angle by multiples of 2 pi into the joint range, nearest ``q_ref``.

    Parameters
    ----------
    Q : (..., 6) joint angles [rad] (NaN for missing branches).
    q_ref : (6,) or broadcastable reference posture [rad]; default zero.
    free_joints : joint indices (0-based) not checked against their range (e.g. the
        roll joint when the gripper roll is free).

    Returns
    -------
    Qa : (..., 6) shifted angles (the alias nearest ``q_ref`` inside the range).
    ok : (...) bool, every checked joint has an alias inside its range.
    """
    lo, hi = arm.joint_limits()
    ref = np.zeros(6) if q_ref is None else np.asarray(q_ref, dtype=float)
    best = np.full(Q.shape, np.nan)
    best_d = np.full(Q.shape, np.inf)
    for k in (-2, -1, 0, 1, 2):
        cand = Q + 2 * np.pi * k
        inside = (cand >= lo - 1e-9) & (cand <= hi + 1e-9)
        d = np.where(inside, np.abs(cand - ref), np.inf)
        better = d < best_d
        best = np.where(better, cand, best)
        best_d = np.where(better, d, best_d)
    checked = np.ones(6, dtype=bool)
    checked[list(free_joints)] = False
    ok_joint = np.isfinite(best_d) | ~checked
    best = np.where(np.isfinite(best_d), best, Q)
    return best, np.all(ok_joint, axis=-1) & np.all(np.isfinite(Q), axis=-1)


def nearest_branch(arm: Arm, T: np.ndarray, q_prev: np.ndarray, roll_free: bool = False) -> tuple[np.ndarray, int]:
    """The admissible IK solution of one pose ``T`` nearest ``q_prev`` (Euclidean, rad).

    With ``roll_free`` the roll about the tool's approach axis is not prescribed: joint
    6 (which alone rolls the tool about z6 and does not move the tool point) is held at
    ``q_prev[5]`` clipped into its range. Returns the joint vector and its branch index;
    raises ValueError if no branch is within the joint ranges.
    """
    Q, _ = analytic_ik(arm, T)
    Q = Q[0]
    if roll_free:
        lo, hi = arm.joint_limits()
        Q[:, 5] = np.clip(q_prev[5], lo[5], hi[5])
    Qa, ok = admissible(arm, Q, q_ref=q_prev)
    if not ok.any():
        raise ValueError("no IK branch within the joint ranges")
    d = np.where(ok, np.linalg.norm(Qa - q_prev, axis=1), np.inf)
    b = int(np.argmin(d))
    return Qa[b], b
