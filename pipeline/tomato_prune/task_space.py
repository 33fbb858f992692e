"""Target pruning space (Ma et al. 2024, Sections 2.1-2.3 and 4): seeded cut points and
the fixed set of branch directions; every (point, direction) pair is a branch growth form."""
from __future__ import annotations

import numpy as np

from pipeline.toolkit.sampling import rng_from

from .settings import TaskSpace


def sample_points(t: TaskSpace, seed: int) -> np.ndarray:
    """``t.n_points`` cut points D (n, 3) [m], uniform in the target box (stream "tomato_prune/points")."""
    rng = rng_from(seed, "tomato_prune/points")
    lo = np.array([t.x[0], t.y[0], t.z[0]])
    hi = np.array([t.x[1], t.y[1], t.z[1]])
    return lo + (hi - lo) * rng.random((t.n_points, 3))


def branch_directions(t: TaskSpace) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit branch directions l (n_opening * n_azimuth, 3), with their opening and azimuth [rad].

    Opening angle gamma from the upright main stem, evenly from ``t.opening[0]`` to
    ``t.opening[1]`` (both included; the paper's 30-90 deg, Section 2.2); azimuth evenly
    over ``t.azimuth`` (upper end excluded), 0 = +x (away from the arm, across the row).
    Default 7 x 30 = 210 over the full circle.
    """
    gamma = np.linspace(t.opening[0], t.opening[1], t.n_opening)
    phi = t.azimuth[0] + (t.azimuth[1] - t.azimuth[0]) * np.arange(t.n_azimuth) / t.n_azimuth
    G, P = np.meshgrid(gamma, phi, indexing="ij")
    G, P = G.ravel(), P.ravel()
    l = np.column_stack([np.sin(G) * np.cos(P), np.sin(G) * np.sin(P), np.cos(G)])
    return l, G, P
