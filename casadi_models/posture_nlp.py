"""Posture-optimal IK of any arm file as a CasADi NLP (Ma et al. 2024, Eq. 11-13, generalised).

For a cut point D [m] and a unit branch direction l the tool frame must put its point on D,
its x axis perpendicular to l (Section 2.4: X5 = l x Z5 up to sign) and its z axis as close
to perpendicular to l as the joint limits allow::

    min_q  (z(q) . l)^2      s.t.  p(q) = D,  x(q) . l = 0,  lo(p) <= q <= hi(p)

Minimising cos^2 of the angle alpha between z and l maximises the acute line angle
beta = 90 - |alpha - 90| deg, the objective of the closed-form PRRPR reduction
(pipeline/tomato_prune/posture.py). Nothing here knows the PRRPR structure: the FK comes
from the arm file through :func:`casadi_models.kinematics.frames`, the bounds from its
joint limits at the design vector ``p`` (so the same NLP serves every design).

Solvers (``method``): "ipopt", one small IPOPT NLP per form mapped over a batch
(``Function.map``, optional threads); "sqp", the batched feasible-path SQP of
:mod:`casadi_models.posture_sqp`, whose KKT step is generated from the same FK to C (speed
ratio: benchmarks/tomato_prune.py and the tomato_prune summary). :func:`solve_forms` runs a grid of forms (cut points x directions)
direction by direction, each direction warm-started from the previous direction's answer at
the same cut point plus one seeded cold start. Verdicts are computed from the FK of the
answer, not from a solver's return status.
"""
from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np

from .arm import Arm
from .arm_files import load_arm
from .kinematics import frames
from .posture_sqp import PostureSQP, build_posture_sqp

log = logging.getLogger(__name__)


@dataclass
class PostureNLP:
    """The NLP of one arm. ``solver`` is an IPOPT ``nlpsol`` with parameters [D; l; p];
    ``tool`` maps (q, p) to the tool point, z axis and x axis (3 x 3, columns); ``sqp`` the
    compiled batched SQP of the same problem (method "sqp") or None (method "ipopt")."""

    arm: Arm
    solver: ca.Function
    tool: ca.Function
    tol_pos: float
    sqp: PostureSQP | None = None        # method "sqp": the batched SQP in generated C
    _maps: dict = field(default_factory=dict, repr=False)

    @property
    def method(self) -> str:
        return "ipopt" if self.sqp is None else "sqp"

    @property
    def n(self) -> int:
        return self.arm.n

    def mapped(self, N: int, threads: int) -> ca.Function:
        key = (N, threads)
        if key not in self._maps:
            self._maps[key] = self.solver.map(N, "thread", threads) if threads > 1 else self.solver.map(N)
        return self._maps[key]


def tool_function(arm: Arm) -> ca.Function:
    """(q, p) -> [tool point, tool z axis, tool x axis] as a 3 x 3 matrix (columns), SI units."""
    q = ca.SX.sym("q", arm.n)
    p = ca.SX.sym("p", len(arm.design_variables))
    T = frames(arm, q, p)[-1]
    return ca.Function(f"{arm.name}_tool", [q, p], [ca.horzcat(T[:3, 3], T[:3, 2], T[:3, 0])], ["q", "p"], ["X"])


METHODS = ("ipopt", "sqp")


def build_posture_nlp(arm: Arm | str, tol: float = 1e-10, max_iter: int = 200, tol_pos: float = 1e-6,
                      method: str = "ipopt", cache_dir: Path | str | None = None, threads: int = 1) -> PostureNLP:
    """The posture NLP of an arm file (name, path or :class:`Arm`); ``tol`` IPOPT's tolerance,
    ``tol_pos`` [m] the position error (and |x . l|) below which an answer counts as reaching D.
    ``method`` "ipopt" (one IPOPT call per form) or "sqp" (:mod:`casadi_models.posture_sqp`, the
    batched SQP in generated C compiled into ``cache_dir``, default results/_build)."""
    arm = load_arm(arm) if isinstance(arm, str) else arm
    if not 0 < tol_pos < 1e-2:
        raise ValueError(f"posture NLP of {arm.name}: tol_pos {tol_pos} m must lie in (0, 0.01)")
    if method not in METHODS:
        raise ValueError(f"posture NLP of {arm.name}: method {method!r}, allowed {list(METHODS)}")
    tool = tool_function(arm)
    q = ca.SX.sym("q", arm.n)
    P = ca.SX.sym("P", 6 + len(arm.design_variables))
    X = tool(q, P[6:])
    D, l = P[:3], P[3:6]
    nlp = {"x": q, "p": P, "f": ca.dot(X[:, 1], l) ** 2, "g": ca.vertcat(X[:, 0] - D, ca.dot(X[:, 2], l))}
    opts = {"print_time": False, "ipopt.print_level": 0, "ipopt.sb": "yes", "ipopt.tol": tol,
            "ipopt.max_iter": max_iter, "error_on_fail": False}
    solver = ca.nlpsol(f"{arm.name}_posture", "ipopt", nlp, opts)
    sqp = build_posture_sqp(arm, tool, cache_dir, threads=threads) if method == "sqp" else None
    return PostureNLP(arm, solver, tool, tol_pos, sqp)


@dataclass(frozen=True)
class NLPResult:
    """Posture NLP answers for N forms: ``q`` (N, n) (NaN where not feasible); ``cos`` z . l;
    ``alpha`` [deg] angle between z and l; ``beta`` [deg] acute line angle (0 if not feasible);
    ``feasible``: the answer reaches D within ``tol_pos`` inside the limits; ``solves``: NLPs run."""

    q: np.ndarray
    cos: np.ndarray
    alpha: np.ndarray
    beta: np.ndarray
    feasible: np.ndarray
    solves: int

    def reachable(self, band_deg: tuple[float, float]) -> np.ndarray:
        """Feasible with alpha in the band [deg] (Eq. 16)."""
        return self.feasible & (self.alpha >= band_deg[0]) & (self.alpha <= band_deg[1])


def _bounds(nlp: PostureNLP, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return nlp.arm.joint_limits(p)


def evaluate(nlp: PostureNLP, q: np.ndarray, D: np.ndarray, l: np.ndarray, p: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray]:
    """(feasible, cos z.l) of postures ``q`` (N, n) clipped into the limits: position error and
    |x . l| within ``tol_pos``."""
    lo, hi = _bounds(nlp, p)
    N = len(q)
    qc = np.clip(np.nan_to_num(q, nan=0.0), lo, hi)
    X = np.asarray(nlp.tool.map(N)(qc.T, np.repeat(p[:, None], N, axis=1))).reshape(3, N, 3)
    pos, z, x = X[:, :, 0].T, X[:, :, 1].T, X[:, :, 2].T
    err = np.linalg.norm(pos - D, axis=1)
    ok = np.isfinite(q).all(axis=1) & (err <= nlp.tol_pos) & (np.abs(np.sum(x * l, axis=1)) <= nlp.tol_pos)
    return ok, np.sum(z * l, axis=1)


def solve_batch(nlp: PostureNLP, D: np.ndarray, l: np.ndarray, p: np.ndarray, q0: np.ndarray,
                threads: int = 1) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One IPOPT solve per form from starts ``q0`` (N, n): (q, feasible, cos) after clipping."""
    N = len(D)
    lo, hi = _bounds(nlp, p)
    P = np.vstack([D.T, l.T, np.repeat(p[:, None], N, axis=1)])
    if nlp.sqp is not None:
        q = nlp.sqp.solve(q0, P, lo, hi, DONE_COS)[0]
        ok, c = evaluate(nlp, q, D, l, p)
        return np.clip(np.nan_to_num(q), lo, hi), ok, c
    r = nlp.mapped(N, threads)(x0=np.clip(q0, lo, hi).T, p=P, lbx=np.repeat(lo[:, None], N, axis=1),
                               ubx=np.repeat(hi[:, None], N, axis=1), lbg=0, ubg=0)
    q = np.clip(np.asarray(r["x"]).T, lo, hi)
    ok, c = evaluate(nlp, q, D, l, p)
    return q, ok, c


def _better(ok_new, c_new, ok_old, c_old) -> np.ndarray:
    return ok_new & (~ok_old | (np.abs(c_new) < np.abs(c_old) - 1e-12))


def result_from(q: np.ndarray, ok: np.ndarray, c: np.ndarray, solves: int) -> NLPResult:
    """Angles and NaN-masked joints from answers."""
    alpha = np.degrees(np.arccos(np.clip(c, -1.0, 1.0)))
    q = np.where(ok[:, None], q, np.nan)
    return NLPResult(q, np.where(ok, c, np.nan), np.where(ok, alpha, np.nan),
                     np.where(ok, 90.0 - np.abs(alpha - 90.0), 0.0), ok, solves)


def solve_best(nlp: PostureNLP, D: np.ndarray, l: np.ndarray, p: np.ndarray, starts: list[np.ndarray],
               threads: int = 1, done_cos: float = 0.0) -> NLPResult:
    """Best answer per form over several start arrays (each (N, n)). A form whose answer already
    has |z . l| <= ``done_cos`` is at the global optimum (the objective's lower bound 0 is reached
    to that tolerance) and gets no further starts."""
    N = len(D)
    if nlp.sqp is not None:                 # every start of every form in one call of the C driver
        lo, hi = _bounds(nlp, p)
        P = np.vstack([D.T, l.T, np.repeat(p[:, None], N, axis=1)])
        q, _, used, _ = nlp.sqp.solve(np.stack(starts, axis=1), P, lo, hi, done_cos)
        ok, c = evaluate(nlp, q, D, l, p)
        return result_from(np.clip(np.nan_to_num(q), lo, hi), ok, c, int(used.sum()))
    q, ok, c = np.zeros((N, nlp.n)), np.zeros(N, bool), np.full(N, 2.0)
    solves = 0
    for q0 in starts:
        todo = ~(ok & (np.abs(c) <= done_cos))
        if not todo.any():
            break
        qn, okn, cn = solve_batch(nlp, D[todo], l[todo], p, q0[todo], threads)
        solves += int(todo.sum())
        b = np.zeros(N, bool)
        b[todo] = _better(okn, cn, ok[todo], c[todo])
        sel = b[todo]
        q[b], ok[b], c[b] = qn[sel], True, cn[sel]
    return result_from(q, ok, c, solves)


def cold_starts(nlp: PostureNLP, p: np.ndarray, k: int, rng: np.random.Generator) -> np.ndarray:
    """``k`` postures (k, n) uniform within the limits at design ``p``; the first is mid-range."""
    lo, hi = _bounds(nlp, p)
    u = rng.random((k, nlp.n))
    u[0] = 0.5
    return lo + (hi - lo) * u


# |z . l| below which a posture is square to the branch to 1e-4 deg: nothing can beat it.
DONE_COS = 1e-6


def solve_forms(nlp: PostureNLP, points: np.ndarray, dirs: np.ndarray, p: np.ndarray, n_cold: int,
                rng: np.random.Generator, threads: int = 1, sweeps: int = 2, cold_every: int = 1) -> NLPResult:
    """Every (point, direction) form, point-major like the closed form's ``forms``.

    Direction j of every cut point starts from direction j-1's answer at that point (the
    directions are ordered so that neighbours are close) and, every ``cold_every``-th
    direction, from cold start j mod n_cold; direction 0 from all cold starts. ``n_cold``
    cold postures are drawn once from ``rng``. Each further sweep runs the directions the
    other way, warm-started from the neighbour just solved, and keeps the better answer
    (a good posture found for one direction spreads to its neighbours both ways). Forms
    already square to their branch (|z . l| <= DONE_COS, the global optimum) are skipped
    by every later start.
    """
    K, M = len(points), len(dirs)
    cold = cold_starts(nlp, p, n_cold, rng)
    q = np.zeros((K, M, nlp.n))
    ok, c = np.zeros((K, M), bool), np.full((K, M), 2.0)
    solves, t0 = 0, time.perf_counter()
    prev = None
    for j in range(M):
        lj = np.repeat(dirs[j][None], K, axis=0)
        use = cold if prev is None else (cold[[j % n_cold]] if j % cold_every == 0 else cold[:0])
        starts = [np.repeat(s[None], K, axis=0) for s in use]
        if prev is not None:
            starts.insert(0, prev)
        r = solve_best(nlp, points, lj, p, starts, threads, DONE_COS)
        solves += r.solves
        q[:, j], ok[:, j], c[:, j] = np.nan_to_num(r.q), r.feasible, np.nan_to_num(r.cos, nan=2.0)
        # a point whose answer failed keeps the last good posture as its warm start
        prev = q[:, j].copy() if prev is None else np.where(r.feasible[:, None], q[:, j], prev)
        if (j + 1) % 30 == 0 or j + 1 == M:
            log.info("posture NLP: %d/%d directions x %d points, %.1f s", j + 1, M, K, time.perf_counter() - t0)
    for sweep in range(1, sweeps):
        order = range(M - 2, -1, -1) if sweep % 2 else range(1, M)
        step = 1 if sweep % 2 else -1
        for j in order:
            todo = ~(ok[:, j] & (np.abs(c[:, j]) <= DONE_COS)) & ok[:, j + step]
            if not todo.any():
                continue
            lj = np.repeat(dirs[j][None], int(todo.sum()), axis=0)
            qn, okn, cn = solve_batch(nlp, points[todo], lj, p, q[todo, j + step], threads)
            solves += int(todo.sum())
            b = np.zeros(K, bool)
            b[todo] = _better(okn, cn, ok[todo, j], c[todo, j])
            q[b, j], ok[b, j], c[b, j] = qn[b[todo]], True, cn[b[todo]]
        log.info("posture NLP: sweep %d, %.1f s", sweep + 1, time.perf_counter() - t0)
    return result_from(q.reshape(K * M, -1), ok.ravel(), c.ravel(), solves)
