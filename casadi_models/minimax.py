"""The smallest joint limits that keep a set of reached targets reachable (Ma et al. 2024, Section 4).

Two problems, both arm-generic and both written as CasADi problems in epigraph form
(min w . t with every target's required joint travel bounded by t):

* :func:`smallest_limits` - the postures are given (one per target, e.g. the
  posture-optimal IK): ``travel`` (N, k) the required travel of k limited joints ->
  the smallest upper limits t (k,). An LP (HiGHS through ``casadi.qpsol``); its optimum
  is the column-wise maximum, which the tests check. :func:`smallest_design_limits` wraps it
  for an arm file (postures of the reached targets -> {design variable: smallest limit}): the
  plain function the co-design objective registry calls.
* :func:`minimax_design` - the postures are free: each target's joints are decision
  variables that must still put the tool on the target with the line angle in the band,
  and only the limits named by design variables of the arm file move. An NLP (IPOPT) over
  all targets at once, started from given postures. Local: its answer is an upper bound
  on the global minimax (the closed-form map gives the global one for PRRPR).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import casadi as ca
import numpy as np

from .arm import Arm
from .arm_files import load_arm
from .posture_nlp import DONE_COS, solve_best, tool_function


def smallest_limits(travel: np.ndarray, weights: np.ndarray | None = None) -> np.ndarray:
    """Smallest upper limits t (k,) with travel[i, j] <= t[j] for every target i, minimising
    weights . t (default all ones). ``travel`` (N, k) in the joints' units (m or rad)."""
    T = np.atleast_2d(np.asarray(travel, dtype=float))
    if T.ndim != 2 or T.shape[0] == 0 or not np.all(np.isfinite(T)):
        raise ValueError(f"smallest_limits: travel must be a finite (N >= 1, k) array, got shape {T.shape}")
    N, k = T.shape
    w = np.ones(k) if weights is None else np.asarray(weights, dtype=float).reshape(-1)
    if w.size != k or np.any(w <= 0):
        raise ValueError(f"smallest_limits: weights must be {k} positive numbers, got {w.tolist()}")
    t = ca.SX.sym("t", k)
    # epigraph rows t_j - travel_ij >= 0, as one sparse linear map A t >= b
    A = ca.DM(ca.Sparsity.triplet(N * k, k, list(range(N * k)), [j for _ in range(N) for j in range(k)]), 1.0)
    lp = ca.qpsol("smallest_limits", "highs", {"x": t, "f": ca.dot(ca.DM(w), t), "g": ca.mtimes(A, t)},
                  {"highs": {"output_flag": False}, "error_on_fail": True})
    r = lp(lbg=T.ravel(), ubg=np.inf, lbx=-np.inf, ubx=np.inf)
    return np.asarray(r["x"]).ravel()


def design_limits(arm: Arm) -> list[tuple[int, str]]:
    """(joint index, design variable) of every upper joint limit that names a design variable.

    ValueError if a design variable also sets a lower limit or the geometry: the minimax
    moves limits only."""
    out = []
    for i, j in enumerate(arm.joints):
        for col in ("a", "alpha", "d", "theta", "lower"):
            if isinstance(getattr(j, col), str):
                raise ValueError(f"arm {arm.name} ({arm.path}): joints[{i}].{col} names design variable "
                                 f"{getattr(j, col)!r}; the minimax moves upper joint limits only")
        if isinstance(j.upper, str):
            out.append((i, j.upper))
    if not out:
        raise ValueError(f"arm {arm.name} ({arm.path}): no upper joint limit names a design variable")
    return out


def smallest_design_limits(arm: Arm | str, q: np.ndarray, weights: Mapping[str, float] | None = None
                           ) -> dict[str, float]:
    """Smallest value of every design variable that sets an upper joint limit, given the postures
    ``q`` (N, n) [m, rad] of the reached targets: {design variable: limit} (arm file's SI units).

    The objective for the co-design registry: required joint travel per reached target -> the
    smallest limits (:func:`smallest_limits` on the design-limited joints; a variable that limits
    several joints gets the largest of their travels)."""
    arm = load_arm(arm) if isinstance(arm, str) else arm
    Q = np.atleast_2d(np.asarray(q, dtype=float))
    if Q.shape[1] != arm.n:
        raise ValueError(f"arm {arm.name}: postures have {Q.shape[1]} columns, expected {arm.n}")
    lim = design_limits(arm)
    names = sorted({v for _, v in lim}, key=arm.design_names.index)
    w = np.array([1.0 if weights is None else float(weights.get(v, 1.0)) for _, v in lim])
    t = smallest_limits(Q[:, [i for i, _ in lim]], w)
    return {v: float(max(t[k] for k, (_, u) in enumerate(lim) if u == v)) for v in names}


@dataclass(frozen=True)
class MinimaxResult:
    """``limits`` (k,) smallest upper limits found, in the order of ``names``; ``q`` (N, n) the
    postures at the optimum; ``status`` IPOPT's return status; ``max_violation`` of the constraints."""

    names: tuple[str, ...]
    limits: np.ndarray
    q: np.ndarray
    status: str
    max_violation: float


def minimax_design(arm: Arm | str, D: np.ndarray, l: np.ndarray, q0: np.ndarray, band_deg: tuple[float, float],
                   weights: np.ndarray | None = None, max_iter: int = 500, tol: float = 1e-8,
                   warm: bool = False) -> MinimaxResult:
    """min w . t over postures Q (N, n) and limits t, every target i kept reachable:
    p(q_i) = D_i, x(q_i) . l_i = 0, |z(q_i) . l_i| <= cos(band_deg[0]) (Eq. 16, symmetric band),
    fixed limits on the other joints, q_ij <= t_j for the design-limited joints, t inside the
    arm's design bounds. ``q0`` (N, n) feasible starts (e.g. the posture NLP's answers). With ``warm``
    the start is kept (small initial barrier parameter, no push off the bounds): for a start
    that is already near the optimum, e.g. :func:`minimax_front`'s, which the default
    barrier would move into the box's interior and possibly into another local optimum."""
    arm = load_arm(arm) if isinstance(arm, str) else arm
    if abs(band_deg[0] + band_deg[1] - 180.0) > 1e-9:
        raise ValueError(f"minimax_design: the alpha band {band_deg} deg must be symmetric about 90 deg")
    lim = design_limits(arm)
    names = tuple(v for _, v in lim)
    N, n = len(D), arm.n
    w = np.ones(len(lim)) if weights is None else np.asarray(weights, dtype=float)
    blo, bhi = arm.design_bounds
    p_hi = bhi.copy()                       # geometry does not depend on the design variables
    lo, hi = arm.joint_limits(p_hi)
    Q = ca.MX.sym("Q", n, N)
    t = ca.MX.sym("t", len(lim))
    X = tool_function(arm).map(N)(Q, ca.repmat(ca.DM(p_hi), 1, N))      # 3 x 3N: [pos, z, x] per target
    pos, z, x = X[:, 0::3], X[:, 1::3], X[:, 2::3]
    Dm, lm = ca.DM(D.T), ca.DM(l.T)
    cz, cx = ca.sum1(z * lm), ca.sum1(x * lm)
    travel = ca.vertcat(*[Q[i, :] - t[k] for k, (i, _) in enumerate(lim)])
    g = ca.vertcat(ca.vec(pos - Dm), cx.T, (cz ** 2).T, ca.vec(travel.T))
    cmax = np.cos(np.radians(band_deg[0])) ** 2
    lbg = np.r_[np.zeros(3 * N + N), np.zeros(N), -np.inf * np.ones(N * len(lim))]
    ubg = np.r_[np.zeros(3 * N + N), cmax * np.ones(N), np.zeros(N * len(lim))]
    t_lo, t_hi = blo[[arm.design_names.index(v) for v in names]], bhi[[arm.design_names.index(v) for v in names]]
    solver = ca.nlpsol("minimax_design", "ipopt", {"x": ca.vertcat(ca.vec(Q), t), "f": ca.dot(ca.DM(w), t), "g": g},
                       {"print_time": False, "ipopt.print_level": 0, "ipopt.sb": "yes", "ipopt.max_iter": max_iter,
                        "ipopt.tol": tol, "error_on_fail": False,
                        **({"ipopt.mu_init": 1e-6, "ipopt.bound_push": 1e-9, "ipopt.bound_frac": 1e-9,
                            "ipopt.warm_start_init_point": "yes"} if warm else {})})
    q0 = np.clip(q0, lo, hi)
    t0 = np.array([q0[:, i].max() for i, _ in lim])
    x0 = np.r_[q0.ravel(), t0]
    r = solver(x0=x0, lbx=np.r_[np.tile(lo, N), t_lo], ubx=np.r_[np.tile(hi, N), t_hi], lbg=lbg, ubg=ubg)
    xs = np.asarray(r["x"]).ravel()
    gv = np.asarray(r["g"]).ravel()
    viol = float(np.max(np.r_[np.maximum(lbg - gv, 0), np.maximum(gv - ubg, 0)]))
    return MinimaxResult(names, xs[n * N:], xs[:n * N].reshape(N, n), solver.stats()["return_status"], viol)


@dataclass(frozen=True)
class FrontResult:
    """The all-reachable front of two design limits found by the posture NLP as an oracle:
    ``grid`` (G,) values of the first limit, ``need`` (G,) the smallest second limit keeping every
    target reachable (inf where none within the bounds), ``best`` (2,) the grid design with the
    smallest w . t, ``q`` (N, n) admissible postures of every target at ``best``; ``solves``
    posture-NLP forms solved."""

    names: tuple[str, ...]
    grid: np.ndarray
    need: np.ndarray
    best: np.ndarray
    q: np.ndarray
    solves: int


def minimax_front(nlp, D: np.ndarray, l: np.ndarray, q_ref: np.ndarray, band_deg: tuple[float, float],
                  weights: np.ndarray | None = None, n_grid: int = 8, bisections: int = 8,
                  starts: list[np.ndarray] | None = None) -> FrontResult:
    """Global (to the grid and the oracle) minimax of an arm whose design vector is two upper
    joint limits (t1, t2): for t1 on ``n_grid`` values between its design bounds, the smallest t2
    keeping every target reachable by bisection (``bisections`` halvings of the t2 bounds), each
    test a posture-NLP solve (``nlp``: :func:`casadi_models.posture_nlp.build_posture_nlp`) of the
    targets no admissible posture found so far covers (reachability only grows with the limits,
    so a posture found at one design serves every larger one). ``q_ref`` (N, n) postures of the
    targets at the design bounds (all must be reachable there); ``starts`` extra start postures
    (k, n). The coupled NLP :func:`minimax_design` started at ``best`` / ``q`` refines the grid
    answer."""

    arm = nlp.arm
    lim = design_limits(arm)
    if len(lim) != 2 or len(arm.design_variables) != 2:
        raise ValueError(f"minimax_front of {arm.name}: needs exactly two design variables, both upper joint "
                         f"limits (got {arm.design_names})")
    if n_grid < 2 or bisections < 1:
        raise ValueError(f"minimax_front: n_grid {n_grid} must be >= 2 and bisections {bisections} >= 1")
    cols = [i for i, _ in lim]
    order = [arm.design_names.index(v) for _, v in lim]
    blo, bhi = arm.design_bounds
    lo_t, hi_t = blo[order], bhi[order]
    w = np.ones(2) if weights is None else np.asarray(weights, dtype=float)
    N = len(D)
    pool = [np.asarray(q_ref, dtype=float)]          # admissible postures found so far, one array per solve
    # extra starts as fractions of the joint ranges at the design bounds, mapped into each trial
    # design's ranges (drawn in the bounds' box and clipped, many would pile up on the limits)
    lo_b, hi_b = arm.joint_limits(arm.design_vector(bhi))
    span = np.where(hi_b > lo_b, hi_b - lo_b, 1.0)
    frac = [] if starts is None else [np.clip((s - lo_b) / span, 0, 1) for s in np.atleast_2d(starts)]
    solves = 0

    def design(t: np.ndarray) -> np.ndarray:
        p = np.empty(2)
        p[order] = t
        return p

    def covered(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        q = np.full((N, arm.n), np.nan)
        ok = np.zeros(N, bool)
        for Q in pool:
            inside = np.isfinite(Q).all(axis=1) & np.all(Q[:, cols] <= t + 1e-12, axis=1) & ~ok
            q[inside], ok[inside] = Q[inside], True
        return ok, q

    def all_reachable(t: np.ndarray) -> tuple[bool, np.ndarray]:
        nonlocal solves
        ok, q = covered(t)
        todo = ~ok
        if todo.any():
            p = design(t)
            lo, hi = arm.joint_limits(p)
            st = [np.clip(Q[todo], lo, hi) for Q in pool[-3:]] + [np.repeat((lo + (hi - lo) * u)[None], todo.sum(), axis=0)
                                                                  for u in frac]
            r = solve_best(nlp, D[todo], l[todo], p, st, 1, DONE_COS)
            solves += int(todo.sum())
            reach = r.reachable(band_deg)
            Q = np.full((N, arm.n), np.nan)
            Q[np.flatnonzero(todo)[reach]] = r.q[reach]
            pool.append(Q)
            q[np.flatnonzero(todo)[reach]] = r.q[reach]
            ok[np.flatnonzero(todo)[reach]] = True
        return bool(ok.all()), q

    def bisect(a: float, b: float, test) -> float:
        """Smallest value in [a, b] passing ``test`` (b passes), to (b - a) / 2^bisections."""
        if test(a):
            return a
        for _ in range(bisections):
            mid = 0.5 * (a + b)
            a, b = (a, mid) if test(mid) else (mid, b)
        return b

    if not all_reachable(hi_t)[0]:
        raise ValueError(f"minimax_front of {arm.name}: not every target is reachable at the design bounds")
    # the smallest t1 with t2 at its bound, then the front t2(t1) on a grid above it; t2 only
    # grows as t1 shrinks, so each bisection starts from the need of the next larger t1
    t1_min = bisect(lo_t[0], hi_t[0], lambda x: all_reachable(np.array([x, hi_t[1]]))[0])
    grid = np.linspace(t1_min, hi_t[0], n_grid)
    need = np.full(n_grid, np.inf)
    a = lo_t[1]
    for g in range(n_grid - 1, -1, -1):
        need[g] = bisect(a, hi_t[1], lambda x: all_reachable(np.array([grid[g], x]))[0])
        a = need[g] * (1 - 1e-9)
    cost = np.where(np.isfinite(need), w[0] * grid + w[1] * need, np.inf)
    i = int(np.argmin(cost))
    best = np.array([grid[i], need[i]])
    ok, q = all_reachable(best)
    return FrontResult(tuple(v for _, v in lim), grid, need, best, q, solves)
