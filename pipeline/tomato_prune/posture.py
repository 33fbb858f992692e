"""Posture-optimal IK (Ma et al. 2024, Section 3.4, Eq. 11-13), batched.

For a branch with cut point D and unit direction l, every slide position d1 gives one
posture (:func:`~pipeline.tomato_prune.geometry.posture_family`) and a tool axis z5. The
paper maximises the angle alpha = acos(l . z5) (Eq. 12-13) inside the band 30..150 deg
(Eq. 16): the shear plane (spanned by X5 and Z5, X5 perpendicular to l) then cuts the
branch as squarely as possible. We maximise the acute angle beta = 90 - |alpha - 90| deg
between the tool axis line and the branch (= minimise |l . z5|); the band is beta >= 30.

Method: a dense grid over d1 in [0, d1max] for all forms at once (NumPy), then a
vectorised golden-section search on the grid cell around each form's best node. Joint
limits are hard: infeasible postures (theta2, theta3 out of range, d4 outside [0, d4max],
point out of reach) are never returned as solutions.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .geometry import PrrprGeometry, posture_family, wrist_roll

INFEASIBLE = 2.0  # cost of an infeasible posture; |l . z5| <= 1 for every feasible one
GOLDEN = (np.sqrt(5.0) - 1.0) / 2.0


@dataclass(frozen=True)
class PostureResult:
    """Posture-optimal IK of N branch forms.

    ``q`` (N, 5) joints (m, rad), NaN where no feasible posture exists; ``alpha`` [deg]
    angle between z5 and l (Eq. 12); ``beta`` [deg] the acute line angle (0 if
    infeasible); ``feasible``: some posture within the limits reaches D; ``reachable``:
    feasible and alpha in the band (Eq. 16).
    """

    q: np.ndarray
    alpha: np.ndarray
    beta: np.ndarray
    feasible: np.ndarray
    reachable: np.ndarray


def d1_grid(d1max: float, step: float) -> np.ndarray:
    """Slide positions 0..d1max [m] at most ``step`` [m] apart (both ends included)."""
    return np.linspace(0.0, d1max, int(np.ceil(d1max / step - 1e-9)) + 1)


def axis_cost(g: PrrprGeometry, D: np.ndarray, l: np.ndarray, d1: np.ndarray, d4max: float) -> np.ndarray:
    """|l . z5| of the posture at slide ``d1`` (INFEASIBLE where limits are violated)."""
    f = posture_family(g, D, d1)
    c = np.abs(np.sum(f.axis * l, axis=-1))
    return np.where(f.ok & (f.d4 <= d4max), c, INFEASIBLE)


def grid_cost(g: PrrprGeometry, D: np.ndarray, l: np.ndarray, grid: np.ndarray, d4max: float) -> np.ndarray:
    """:func:`axis_cost` of every form (N) at every slide position of ``grid`` (G): (N, G).

    The posture at (D, d1) does not depend on the branch direction, and the forms of one cut
    point share it (210 directions per point), so the family is computed once per distinct
    point and gathered: the same numbers as ``axis_cost(g, D[:, None], l[:, None], grid, d4max)``.
    """
    P, inv = np.unique(D, axis=0, return_inverse=True)
    inv = inv.ravel()
    f = posture_family(g, P[:, None, :], grid[None, :])                 # (u, G)
    ok = f.ok & (f.d4 <= d4max)
    c = np.abs(np.sum(f.axis[inv] * l[:, None, :], axis=-1))
    return np.where(ok[inv], c, INFEASIBLE)


def golden_refine(g: PrrprGeometry, D: np.ndarray, l: np.ndarray, a: np.ndarray, b: np.ndarray,
                  d4max: float, iterations: int) -> tuple[np.ndarray, np.ndarray]:
    """Vectorised golden-section minimum of :func:`axis_cost` on [a, b] per form.

    Returns (d1 [m], cost). The interval shrinks by 0.618 per iteration.
    """
    x1, x2 = b - GOLDEN * (b - a), a + GOLDEN * (b - a)
    f1, f2 = axis_cost(g, D, l, x1, d4max), axis_cost(g, D, l, x2, d4max)
    for _ in range(iterations):
        left = f1 <= f2   # minimum in [a, x2]
        b = np.where(left, x2, b)
        a = np.where(left, a, x1)
        x2n = np.where(left, x1, a + GOLDEN * (b - a))
        x1n = np.where(left, b - GOLDEN * (b - a), x2)
        fnew = axis_cost(g, D, l, np.where(left, x1n, x2n), d4max)
        f2, f1 = np.where(left, f1, fnew), np.where(left, fnew, f2)
        x1, x2 = x1n, x2n
    pick = f1 <= f2
    return np.where(pick, x1, x2), np.where(pick, f1, f2)


def solve_posture(g: PrrprGeometry, D: np.ndarray, l: np.ndarray, d1max: float, d4max: float,
                  alpha_band: tuple[float, float], d1_step: float = 1e-3, iterations: int = 30,
                  chunk: int = 4000) -> PostureResult:
    """Posture-optimal IK for cut points ``D`` (N, 3) [m] and unit directions ``l`` (N, 3).

    ``d1max``, ``d4max`` [m]: the design's prismatic limits; ``alpha_band`` [rad]: the
    admissible alpha range (Eq. 16, default use 30..150 deg); ``d1_step`` [m] grid step.
    """
    D, l = np.atleast_2d(D).astype(float), np.atleast_2d(l).astype(float)
    parts = [_solve_chunk(g, D[i:i + chunk], l[i:i + chunk], d1max, d4max, alpha_band, d1_step, iterations)
             for i in range(0, len(D), chunk)]
    return PostureResult(*(np.concatenate([getattr(p, k) for p in parts]) for k in PostureResult.__dataclass_fields__))


def _solve_chunk(g, D, l, d1max, d4max, alpha_band, d1_step, iterations) -> PostureResult:
    grid = d1_grid(d1max, d1_step)
    cost = grid_cost(g, D, l, grid, d4max)
    i = np.argmin(cost, axis=1)
    c_grid = cost[np.arange(len(D)), i]
    h = grid[1] - grid[0] if grid.size > 1 else 0.0
    a, b = np.maximum(grid[i] - h, 0.0), np.minimum(grid[i] + h, d1max)
    d1_gold, c_gold = golden_refine(g, D, l, a, b, d4max, iterations)
    better = c_gold < c_grid
    d1 = np.where(better, d1_gold, grid[i])
    c = np.where(better, c_gold, c_grid)
    return assemble(g, D, l, d1, c, alpha_band)


def assemble(g: PrrprGeometry, D: np.ndarray, l: np.ndarray, d1: np.ndarray, cost: np.ndarray,
             alpha_band: tuple[float, float]) -> PostureResult:
    """Full joint vectors, angles and flags from the chosen slide positions ``d1`` [m]."""
    f = posture_family(g, D, d1)
    feasible = cost <= 1.0
    cos_a = np.clip(np.sum(f.axis * l, axis=-1), -1.0, 1.0)
    alpha = np.degrees(np.arccos(cos_a))
    beta = np.where(feasible, 90.0 - np.abs(alpha - 90.0), 0.0)
    t5 = wrist_roll(g, f.theta2, f.theta3, l)
    q = np.column_stack([d1, f.theta2, f.theta3, f.d4, t5])
    q[~feasible] = np.nan
    lo, hi = np.degrees(alpha_band[0]), np.degrees(alpha_band[1])
    reachable = feasible & (alpha >= lo) & (alpha <= hi)
    return PostureResult(q, np.where(feasible, alpha, np.nan), beta, feasible, reachable)
