"""NSGA-II over the arm lengths (d1, d3, d5, d7) within Eq. 14 (Peng et al. 2024, Section 2.3.2).

The problem only declares sizes and bounds and fills ``out["F"] = [sigma, L]``; the
algorithm (pymoo NSGA-II, SBX crossover, polynomial mutation) is set up separately and
seeded. Design variables are in mm inside the optimiser, m everywhere else.
"""
from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from typing import Callable

import numpy as np
import pandas as pd
from pymoo.algorithms.moo.nsga2 import NSGA2 as PymooNSGA2
from pymoo.core.callback import Callback
from pymoo.core.problem import Problem
from pymoo.operators.crossover.sbx import SBX
from pymoo.operators.mutation.pm import PM
from pymoo.operators.sampling.rnd import FloatRandomSampling
from pymoo.optimize import minimize

from .settings import DESIGN_NAMES, NSGA2, Choice

log = logging.getLogger("pipeline.tomato_harvest")

Objectives = Callable[[np.ndarray], tuple[float, float]]  # design [m] -> (sigma [deg], L [mm])


class ArmLengthProblem(Problem):
    """min (sigma, L) over (d1, d3, d5, d7) [mm] in the box ``[lower, upper]`` (Eq. 14)."""

    def __init__(self, objectives: Objectives, lower_mm: np.ndarray, upper_mm: np.ndarray):
        super().__init__(n_var=4, n_obj=2, n_ieq_constr=0, xl=np.asarray(lower_mm, float),
                         xu=np.asarray(upper_mm, float))
        self.objectives = objectives
        self.evaluated: list[list[float]] = []   # [generation, d1..d7 mm, sigma, L] per evaluation
        self.batches = 0                          # one batch per generation (the initial population first)

    def _evaluate(self, X, out, *args, **kwargs):
        self.batches += 1
        F = np.array([self.objectives(x * 1e-3) for x in X])
        self.evaluated += [[self.batches, *x, *f] for x, f in zip(X, F)]
        out["F"] = F


class ProgressLog(Callback):
    """Per generation: evaluations, front size, best sigma and L, elapsed time (to the log)."""

    def __init__(self):
        super().__init__()
        self.rows: list[dict] = []
        self.t0 = time.perf_counter()

    def notify(self, algorithm):
        F = algorithm.opt.get("F")
        row = {"generation": algorithm.n_gen, "n_eval": algorithm.evaluator.n_eval, "front_size": len(F),
               "best_sigma_deg": float(F[:, 0].min()), "best_L_mm": float(F[:, 1].min()),
               "elapsed_s": time.perf_counter() - self.t0}
        self.rows.append(row)
        log.info("NSGA-II generation %(generation)d: %(n_eval)d evaluations, front %(front_size)d, "
                 "best sigma %(best_sigma_deg).3f deg, best L %(best_L_mm).1f mm, %(elapsed_s).1f s", row)


@dataclass(frozen=True)
class OptimisationResult:
    front: pd.DataFrame      # Pareto set: d1..d7 [mm], sigma_deg, L_mm (sorted by L)
    evaluated: pd.DataFrame  # every evaluated design, generation-tagged
    history: pd.DataFrame    # per-generation progress


def run_nsga2(objectives: Objectives, lower_mm: np.ndarray, upper_mm: np.ndarray, opts: NSGA2,
              seed: int) -> OptimisationResult:
    """Seeded NSGA-II; same seed and objectives give the same result."""
    algorithm = PymooNSGA2(pop_size=opts.pop_size, sampling=FloatRandomSampling(),
                           crossover=SBX(prob=opts.pc, eta=opts.eta_c),
                           mutation=PM(prob=1.0, prob_var=opts.pm, eta=opts.eta_m), eliminate_duplicates=True)
    progress = ProgressLog()
    problem = ArmLengthProblem(objectives, lower_mm, upper_mm)
    res = minimize(problem, algorithm, ("n_gen", opts.n_gen), seed=int(seed), callback=progress, verbose=False)
    cols = [f"{k}_mm" for k in DESIGN_NAMES]
    front = pd.DataFrame(np.atleast_2d(res.X), columns=cols)
    F = np.atleast_2d(res.F)
    front["sigma_deg"], front["L_mm"] = F[:, 0], F[:, 1]
    front = front.sort_values(["L_mm", "sigma_deg"]).reset_index(drop=True)
    ev = pd.DataFrame(problem.evaluated, columns=["generation", *cols, "sigma_deg", "L_mm"])
    ev["generation"] = ev["generation"].astype(int)
    return OptimisationResult(front, ev, pd.DataFrame(progress.rows))


def choose(front: pd.DataFrame, choice: Choice) -> int:
    """Row of the chosen design on the front.

    ``weighted_sum``: minimise ``w * L_hat + (1 - w) * sigma_hat`` (objectives min-max
    normalised over the front; w = ``weight_L``; our reading of the paper's "optimal
    individual coefficient lambda = 0.3"). ``min_sigma``: the smallest sigma (ties: smaller L).
    """
    s, L = front["sigma_deg"].to_numpy(), front["L_mm"].to_numpy()
    if choice.rule == "min_sigma":
        return int(np.lexsort((L, s))[0])
    norm = lambda v: (v - v.min()) / (v.max() - v.min()) if v.max() > v.min() else np.zeros_like(v)  # noqa: E731
    score = choice.weight_L * norm(L) + (1 - choice.weight_L) * norm(s)
    return int(np.lexsort((s, score))[0])
