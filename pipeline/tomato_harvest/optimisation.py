"""NSGA-II over the arm lengths (d1, d3, d5, d7) within Eq. 14 (Peng et al. 2024, Section 2.3.2).

The problem only declares sizes and bounds and fills ``out["F"] = [sigma, L]``; the
algorithm (pymoo NSGA-II, SBX crossover, polynomial mutation) is set up separately and
seeded. Design variables are in mm inside the optimiser, m everywhere else.
"""
from __future__ import annotations

from typing import Any, Callable

import numpy as np
import pandas as pd

from pipeline.toolkit.optimisation import NSGA2Settings, OptimisationResult, choose_weighted
from pipeline.toolkit.optimisation import run_nsga2 as toolkit_nsga2

from .settings import DESIGN_NAMES, NSGA2, Choice

Objectives = Callable[[np.ndarray], tuple[float, float]]  # design [m] -> (sigma [deg], L [mm])
NAMES = ("sigma_deg", "L_mm")


def run_nsga2(objectives: Objectives, lower_mm: np.ndarray, upper_mm: np.ndarray, opts: NSGA2,
              seed: int, prefetch: Callable[[np.ndarray], Any] | None = None) -> OptimisationResult:
    """Seeded NSGA-II (:func:`pipeline.toolkit.optimisation.run_nsga2`) of min (sigma, L); the front
    sorted by L. ``prefetch``: called with each generation's designs [m] first (batching)."""
    res = toolkit_nsga2(lambda d: (objectives(d), ()), DESIGN_NAMES, lower_mm, upper_mm, NAMES, ("min", "min"),
                        NSGA2Settings(opts.pop_size, opts.n_gen, opts.pc, opts.pm, opts.eta_c, opts.eta_m), seed,
                        prefetch=prefetch)
    front = res.front.sort_values(["L_mm", "sigma_deg"]).reset_index(drop=True)
    return OptimisationResult(front, res.evaluated, res.history, res.converged_at)


def choose(front: pd.DataFrame, choice: Choice) -> int:
    """Row of the chosen design on the front.

    ``weighted_sum``: minimise ``w * L_hat + (1 - w) * sigma_hat`` (objectives min-max
    normalised over the front; w = ``weight_L``; our reading of the paper's "optimal
    individual coefficient lambda = 0.3"). ``min_sigma``: the smallest sigma (ties: smaller L).
    """
    if choice.rule == "min_sigma":
        s, L = front["sigma_deg"].to_numpy(), front["L_mm"].to_numpy()
        return int(np.lexsort((L, s))[0])
    return choose_weighted(front, NAMES, ("min", "min"), (1 - choice.weight_L, choice.weight_L), "sigma_deg")
