"""Design of the two prismatic lengths (Ma et al. 2024, Section 4) from the reachability map.

The paper minimises the largest required slide travel d1 and telescope extension d4 over
the reachable branch forms (a minimax, solved with a multi-objective routine). On the
exact map v(D1, D4) this becomes: the smallest lengths that keep the reachability of the
search bounds, less an allowed loss. For each D1 the smallest admissible D4 is read off
the map (the Pareto front); the design is the front point with the smallest total
travel D1 + D4 (ties: smaller D1). The map is exhaustive on the slide grid, so this is
the global optimum at the grid resolution, not a local search.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .reachability import ReachMap


@dataclass(frozen=True)
class Design:
    """An optimised design: lengths [m], its reachability and the target it keeps."""

    d1max: float
    d4max: float
    v: float
    v_target: float
    front_d1: np.ndarray
    front_d4: np.ndarray


def pareto_front(rm: ReachMap, v_target: float) -> tuple[np.ndarray, np.ndarray]:
    """(D1, smallest D4 with v >= v_target) for every D1 of the map that can reach it [m]."""
    okay = rm.v >= v_target - 1e-12
    has = okay.any(axis=1)
    k = np.argmax(okay, axis=1)
    return rm.d1[has], rm.d4[k[has]]


def optimise_lengths(rm: ReachMap, loss_pct: float) -> Design:
    """Smallest D1 + D4 keeping v >= v(search bounds) - loss_pct / 100."""
    v_target = float(rm.v[-1, -1]) - loss_pct / 100.0
    d1, d4 = pareto_front(rm, v_target)
    i = int(np.argmin(d1 + d4 + 1e-9 * d1))
    j, k = int(np.searchsorted(rm.d1, d1[i])), int(np.searchsorted(rm.d4, d4[i]))
    return Design(float(d1[i]), float(d4[i]), float(rm.v[j, k]), v_target, d1, d4)


def literal_minimax(rm: ReachMap) -> tuple[float, float]:
    """Largest required (d1*, d4*) [m] over the forms reachable with their optimal posture at the
    search bounds: the paper's minimax read literally on the posture-optimal IK."""
    r = rm.reach_opt
    return float(np.nanmax(rm.d1_opt[r])), float(np.nanmax(rm.d4_opt[r]))


def sweep_d4(rm: ReachMap, d1max: float) -> tuple[np.ndarray, np.ndarray]:
    """Fig. 6: v along the d4max axis at a fixed d1max [m] (grid value not above it)."""
    j = int(np.searchsorted(rm.d1, d1max + 1e-12, side="right")) - 1
    return rm.d4, rm.v[j]


def plateau(x: np.ndarray, v: np.ndarray, window: tuple[float, float]) -> float:
    """Mean v over the x window [m] (the paper's plateau reading of Fig. 6/7)."""
    sel = (x >= window[0] - 1e-12) & (x <= window[1] + 1e-12)
    return float(np.mean(v[sel])) if sel.any() else float("nan")
