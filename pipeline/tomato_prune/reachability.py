"""Reachability v(d1max, d4max) over all branch growth forms (Ma et al. 2024, Section 5.1).

A form (cut point D, direction l) is reachable by a design (d1max, d4max) if some posture
within the joint limits, with d1 <= d1max and d4 <= d4max, reaches D with alpha in the
band (Eq. 16); the posture-optimal IK then finds one (it maximises the line angle over
the same feasible set). On a slide grid the smallest d4 over the admissible postures
with d1 <= D1, m(D1), is a running minimum, so one pass over the forms gives v for
every (D1, D4) pair: v(D1, D4) = share of forms with m(D1) <= D4 (a 2-D histogram).

The same pass records each form's optimal posture at the search bounds (the "unbounded"
lengths), whose required (d1, d4) give the cumulative-count shortcut v_cum(D1, D4) =
share of forms reachable there with d1* <= D1 and d4* <= D4. v_cum <= v always; they are
equal only if shrinking the lengths never leaves another admissible posture.
"""
from __future__ import annotations

import logging
import time
from dataclasses import dataclass

import numpy as np

from .geometry import PrrprGeometry, posture_family
from .posture import d1_grid

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class ReachMap:
    """Counts over the design grid and the per-form optimum at the search bounds.

    ``d1`` (G,) and ``d4`` (K,) design axes [m]; ``v`` (G, K) reachability (share, exact on
    the slide grid); ``v_cum`` (G, K) the cumulative-count shortcut; ``v_d4_fixed`` (G,) v
    along ``d1`` at d4max = ``d4_fixed`` exactly; per form (point-major order):
    ``d1_opt``, ``d4_opt`` [m], ``beta_opt`` [deg], ``reach_opt`` at the search bounds.
    """

    d1: np.ndarray
    d4: np.ndarray
    v: np.ndarray
    v_cum: np.ndarray
    d4_fixed: float
    v_d4_fixed: np.ndarray
    d1_opt: np.ndarray
    d4_opt: np.ndarray
    beta_opt: np.ndarray
    reach_opt: np.ndarray


def _bins(values: np.ndarray, step: float, n: int) -> np.ndarray:
    """Index k of the first design value k * step >= value (n for out of range / inf)."""
    with np.errstate(invalid="ignore"):
        k = np.ceil(np.where(np.isfinite(values), values, np.inf) / step - 1e-9)
    return np.where(np.isfinite(k), np.clip(k, 0, n), n).astype(np.int64)


def reach_map(g: PrrprGeometry, points: np.ndarray, dirs: np.ndarray, d1_ub: float, d4_ub: float,
              alpha_band: tuple[float, float], d1_step: float, d4_step: float, d4_fixed: float,
              budget: int = 6_000_000) -> ReachMap:
    """One pass over all forms; see the module docstring. Lengths [m], angles [rad]."""
    grid = d1_grid(d1_ub, d1_step)
    d4_axis = d4_step * np.arange(int(np.floor(d4_ub / d4_step + 1e-9)) + 1)
    G, K, M = grid.size, d4_axis.size, len(dirs)
    counts = np.zeros(G * (K + 1), dtype=np.int64)
    fixed = np.zeros(G, dtype=np.int64)
    d1_opt, d4_opt, beta_opt = (np.empty(len(points) * M) for _ in range(3))
    reach_opt = np.zeros(len(points) * M, dtype=bool)
    c_lo, c_hi = np.cos(alpha_band[1]), np.cos(alpha_band[0])
    per = max(1, budget // (M * G))
    t0 = time.perf_counter()
    for s in range(0, len(points), per):
        f = posture_family(g, points[s:s + per, None, :], grid[None, :])
        ok = f.ok & (f.d4 <= d4_ub)                                      # (k, G)
        ca = np.einsum("kgi,mi->kmg", f.axis, dirs)                      # (k, M, G) cos alpha
        adm = ok[:, None, :] & (ca >= c_lo) & (ca <= c_hi)
        m = np.minimum.accumulate(np.where(adm, f.d4[:, None, :], np.inf), axis=2)
        idx = np.arange(G) * (K + 1) + _bins(m, d4_step, K)
        counts += np.bincount(idx.ravel(), minlength=G * (K + 1))
        fixed += np.sum(m <= d4_fixed + 1e-12, axis=(0, 1))
        rows = slice(s * M, (s + len(ok)) * M)
        i = _record_optimum(ok, ca, f.d4, grid, rows, d1_opt, d4_opt, beta_opt)
        reach_opt[rows] = np.take_along_axis(adm, i[..., None], axis=2)[..., 0].ravel()
        log.info("reach map: %d/%d points, %.1f s", min(s + per, len(points)), len(points), time.perf_counter() - t0)
    n = len(points) * M
    v = np.cumsum(counts.reshape(G, K + 1)[:, :K], axis=1) / n
    v_cum = cumulative_share(d1_opt[reach_opt], d4_opt[reach_opt], grid, d4_axis, n)
    return ReachMap(grid, d4_axis, v, v_cum, d4_fixed, fixed / n, d1_opt, d4_opt, beta_opt, reach_opt)


def _record_optimum(ok, ca, d4, grid, where, d1_opt, d4_opt, beta_opt) -> np.ndarray:
    """Grid optimum of |cos alpha| per form at the search bounds (ties: smallest d1); its grid index."""
    cost = np.where(ok[:, None, :], np.abs(ca), 2.0)
    i = np.argmin(cost, axis=2)                                          # (k, M)
    c = np.take_along_axis(cost, i[..., None], axis=2)[..., 0]
    feasible = c <= 1.0
    d1_opt[where] = np.where(feasible, grid[i], np.nan).ravel()
    d4_opt[where] = np.where(feasible, np.take_along_axis(d4, i, axis=1), np.nan).ravel()
    beta_opt[where] = np.where(feasible, np.degrees(np.arcsin(np.sqrt(1.0 - np.minimum(c, 1.0) ** 2))), 0.0).ravel()
    return i


def cumulative_share(d1: np.ndarray, d4: np.ndarray, d1_axis: np.ndarray, d4_axis: np.ndarray, n: int) -> np.ndarray:
    """Share of n forms with d1 <= D1 and d4 <= D4 on the design axes (G, K)."""
    i = np.searchsorted(d1_axis, d1 - 1e-12, side="left")
    k = np.searchsorted(d4_axis, d4 - 1e-12, side="left")
    H = np.zeros((d1_axis.size + 1, d4_axis.size + 1))
    np.add.at(H, (i, k), 1.0)
    return np.cumsum(np.cumsum(H, axis=0), axis=1)[:-1, :-1] / n


def share_at(rm: ReachMap, d1max: float, d4max: float) -> tuple[float, float]:
    """(v, v_cum) at a design [m] on the map (largest grid values not above it)."""
    j = int(np.searchsorted(rm.d1, d1max + 1e-12, side="right")) - 1
    k = int(np.searchsorted(rm.d4, d4max + 1e-12, side="right")) - 1
    if j < 0 or k < 0:
        return 0.0, 0.0
    return float(rm.v[j, k]), float(rm.v_cum[j, k])


def save_map(rm: ReachMap, path: str) -> None:
    """Write the map as NPZ (one array per field)."""
    np.savez_compressed(path, **{k: np.asarray(getattr(rm, k)) for k in ReachMap.__dataclass_fields__})


def load_map(path: str) -> ReachMap:
    """Read a map written by :func:`save_map`."""
    with np.load(path) as z:
        return ReachMap(**{k: (float(z[k]) if z[k].ndim == 0 else z[k]) for k in ReachMap.__dataclass_fields__})
