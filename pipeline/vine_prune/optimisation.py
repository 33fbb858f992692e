"""Design optimisation of (l2, l3) (Molaei & Ghatrehsamani 2022, Sections 8-9, Eq. 17-20).

minimise  f1 = exp(-w'_T,Global(l2, l3))      (Eq. 17)
minimise  f2 = -Delta'_T,Global(l3 / l2)      (Eq. 18)
s.t.      lower <= l2 + l3 <= upper           (Eq. 19, from the task space)
          0.1 <= l2, l3 <= 1.3 m              (Eq. 20, variable bounds)

The paper handles Eq. 19 with a penalty function; here it is two inequality constraints
g <= 0 handled by pymoo's constrained dominance (feasible beats infeasible, then less
violation), which needs no penalty weight.
"""
from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Callable

import numpy as np
from pymoo.core.problem import Problem
from pymoo.optimize import minimize

from pipeline.toolkit.optimisation import NSGA2Settings, nsga2_algorithm

log = logging.getLogger("pipeline.vine_prune")

# objectives(l2, l3) -> (f1, f2), each (N,)
Objectives = Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]


@dataclass(frozen=True)
class DesignSpace:
    """Eq. 19-20: reach bounds on l2 + l3 [m] and box bounds on each length [m]."""

    reach_lower: float
    reach_upper: float
    length_lower: float
    length_upper: float

    def constraints(self, l2: np.ndarray, l3: np.ndarray) -> np.ndarray:
        """(N, 2) constraint values, feasible when <= 0 [m]."""
        s = l2 + l3
        return np.column_stack([self.reach_lower - s, s - self.reach_upper])


class PrubotDesign(Problem):
    """Two variables (l2, l3), two objectives (Eq. 17-18), two constraints (Eq. 19)."""

    def __init__(self, space: DesignSpace, objectives: Objectives):
        super().__init__(n_var=2, n_obj=2, n_ieq_constr=2, xl=np.full(2, space.length_lower),
                         xu=np.full(2, space.length_upper))
        self.space, self.objectives = space, objectives

    def _evaluate(self, X, out, *args, **kwargs):
        f1, f2 = self.objectives(X[:, 0], X[:, 1])
        out["F"] = np.column_stack([f1, f2])
        out["G"] = self.space.constraints(X[:, 0], X[:, 1])


def run_nsga2(space: DesignSpace, objectives: Objectives, pop_size: int, n_gen: int,
              crossover_prob: float, mutation_prob: float, seed: int) -> dict[str, np.ndarray]:
    """NSGA-II (Deb et al. 2002) on Eq. 17-20; returns the final population and its front.

    ``X`` (pop, 2) [m], ``F`` (pop, 2), ``G`` (pop, 2) [m] and ``rank`` of the final
    population; ``front_X``/``front_F`` the feasible non-dominated members.
    """
    # The toolkit's NSGA-II; the paper's mutation probability is per offspring (pm_per).
    opts = NSGA2Settings(pop_size=pop_size, n_gen=n_gen, pc=crossover_prob, pm=mutation_prob, eta_c=15.0,
                         eta_m=20.0, pm_per="individual")
    res = minimize(PrubotDesign(space, objectives), nsga2_algorithm(opts), ("n_gen", n_gen), seed=seed, verbose=False)
    pop = res.pop
    X, F, G = pop.get("X"), pop.get("F"), pop.get("G")
    rank = pop.get("rank")
    feasible = (G <= 0).all(axis=1)
    front = feasible & (rank == 0)
    log.info("NSGA-II: %d generations, %d of %d in the final population on the feasible front",
             n_gen, int(front.sum()), len(X))
    return {"X": X, "F": F, "G": G, "rank": rank, "front_X": X[front], "front_F": F[front]}


def sample_feasible(space: DesignSpace, n: int, rng: np.random.Generator, batch: int = 1_000_000) -> np.ndarray:
    """n uniform (l2, l3) pairs [m] in the box of Eq. 20 that satisfy Eq. 19 (rejection)."""
    out, have = [], 0
    while have < n:
        X = rng.uniform(space.length_lower, space.length_upper, (batch, 2))
        X = X[(space.constraints(X[:, 0], X[:, 1]) <= 0).all(axis=1)]
        out.append(X); have += len(X)
    return np.concatenate(out)[:n]


def non_dominated(F: np.ndarray) -> np.ndarray:
    """Boolean mask of the non-dominated rows of F (N, 2), both minimised (sort and sweep)."""
    order = np.lexsort((F[:, 1], F[:, 0]))
    mask = np.zeros(len(F), dtype=bool)
    best = np.inf
    for i in order:
        if F[i, 1] < best:
            mask[i], best = True, F[i, 1]
    return mask


def front_extremes(front_X: np.ndarray, front_F: np.ndarray) -> dict[str, list[float]]:
    """Point 1 (best f1: largest manipulability) and point 2 (best f2: largest isotropy), (l2, l3) [m]."""
    return {"point1": front_X[np.argmin(front_F[:, 0])].tolist(),
            "point2": front_X[np.argmin(front_F[:, 1])].tolist()}


def count_near(front_X: np.ndarray, design: tuple[float, float], tol: float) -> int:
    """Front members with both |l2 - design_l2| and |l3 - design_l3| <= tol [m]."""
    return int((np.abs(front_X - np.asarray(design)) <= tol).all(axis=1).sum())
