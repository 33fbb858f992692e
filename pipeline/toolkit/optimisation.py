"""Design optimisation over an arm file's design variables: seeded pymoo NSGA-II.

The problem only declares sizes and bounds and fills ``out["F"]`` (objectives, maximised
ones negated) and ``out["G"]`` (constraints g <= 0); the algorithm (NSGA-II, SBX crossover,
polynomial mutation) is set up separately and seeded. Length design variables are in mm
inside the optimiser (as tomato_harvest has always run it), m everywhere else.

Stopping: at ``n_gen`` generations, or earlier by the convergence rule of Peng et al. 2024
(Algorithm 1, line 25: stop when |current_best - best_fitness| < beta) applied to the best
weighted objective sum on the front, here required for ``patience`` generations in a row
(one unchanged generation is common in an elitist NSGA-II and says little).
"""
from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from typing import Any, Callable, Sequence

import numpy as np
import pandas as pd
from pymoo.algorithms.moo.nsga2 import NSGA2 as PymooNSGA2
from pymoo.core.callback import Callback
from pymoo.core.problem import Problem
from pymoo.operators.crossover.sbx import SBX
from pymoo.operators.mutation.pm import PM
from pymoo.core.sampling import Sampling
from pymoo.operators.sampling.rnd import FloatRandomSampling
from pymoo.optimize import minimize

log = logging.getLogger("pipeline.toolkit.optimisation")

# design [m] -> (objective values in their own units and senses, constraint values g)
Evaluate = Callable[[np.ndarray], tuple[Sequence[float], Sequence[float]]]


@dataclass(frozen=True)
class NSGA2Settings:
    pop_size: int
    n_gen: int                  # generation cap
    pc: float = 0.9
    pm: float = 0.1
    eta_c: float = 15.0
    eta_m: float = 20.0
    beta: float | None = None   # convergence threshold of the best weighted sum (None: run n_gen)
    patience: int = 3           # generations in a row below beta before stopping
    # What pm is the probability of: "variable" (each variable of every offspring mutates with
    # probability pm), or "individual" (an offspring mutates with probability pm, then each
    # variable with pymoo's default 1/n_var; vine_prune's reading of Molaei & Ghatrehsamani).
    pm_per: str = "variable"


class DesignProblem(Problem):
    """min F(x) s.t. G(x) <= 0 over the box ``[lower_mm, upper_mm]``."""

    def __init__(self, evaluate: Evaluate, lower_mm, upper_mm, senses: Sequence[str], n_constr: int,
                 prefetch: Callable[[np.ndarray], Any] | None = None):
        super().__init__(n_var=len(lower_mm), n_obj=len(senses), n_ieq_constr=n_constr,
                         xl=np.asarray(lower_mm, float), xu=np.asarray(upper_mm, float))
        self.evaluate_design = evaluate
        self.prefetch = prefetch  # called with a generation's designs (SI, (k, n_var)) before evaluate
        self.sign = np.array([1.0 if s == "min" else -1.0 for s in senses])
        self.evaluated: list[list[float]] = []  # [generation, x (mm)..., objectives (own sense)..., g...]
        self.batches = 0

    def _evaluate(self, X, out, *args, **kwargs):
        self.batches += 1
        if self.prefetch is not None:
            self.prefetch(np.asarray(X, float) * 1e-3)
        rows = [self.evaluate_design(x * 1e-3) for x in X]
        F = np.array([r[0] for r in rows], dtype=float)
        self.evaluated += [[self.batches, *x, *f, *g] for x, (f, g) in zip(X, [(r[0], r[1]) for r in rows])]
        out["F"] = F * self.sign
        if self.n_ieq_constr:
            out["G"] = np.array([r[1] for r in rows], dtype=float)


class Progress(Callback):
    """Per generation: evaluations, front size, best of each objective, the best weighted sum
    and its change; stops the run by the beta rule."""

    def __init__(self, names: Sequence[str], sign: np.ndarray, weights: np.ndarray, opts: NSGA2Settings):
        super().__init__()
        self.names, self.sign, self.weights, self.opts = list(names), sign, weights, opts
        self.rows: list[dict] = []
        self.t0 = time.perf_counter()
        self.calm = 0
        self.converged_at: int | None = None

    def notify(self, algorithm):
        F = algorithm.opt.get("F") * self.sign  # own sense
        best = float(np.min((F * self.sign) @ self.weights))
        prev = self.rows[-1]["best_weighted"] if self.rows else None
        delta = abs(best - prev) if prev is not None else None
        row = {"generation": algorithm.n_gen, "n_eval": algorithm.evaluator.n_eval, "front_size": len(F)}
        for k, n in enumerate(self.names):
            row[f"best_{n}"] = float(F[:, k].min() if self.sign[k] > 0 else F[:, k].max())
        row.update(best_weighted=best, change=delta, elapsed_s=time.perf_counter() - self.t0)
        self.rows.append(row)
        log.info("NSGA-II generation %d: %d evaluations, front %d, best weighted %.6g (change %s), %.1f s",
                 row["generation"], row["n_eval"], row["front_size"], best,
                 "-" if delta is None else f"{delta:.3g}", row["elapsed_s"])
        if self.opts.beta is not None and delta is not None:
            self.calm = self.calm + 1 if delta < self.opts.beta else 0
            if self.calm >= self.opts.patience and self.converged_at is None:
                self.converged_at = algorithm.n_gen
                # pymoo updates its termination before the callback: mark it done now, not a generation later
                algorithm.termination.terminate()
                algorithm.termination.perc = 1.0
                log.info("converged: change < beta = %g for %d generations", self.opts.beta, self.opts.patience)


class SeededSampling(FloatRandomSampling):
    """Uniform random designs within the bounds (pymoo's seeded stream) whose first rows are
    replaced by given designs [mm] (clipped into the bounds): the designs a user brings enter
    the initial population, so an elitist NSGA-II never ends with a front they dominate."""

    def __init__(self, designs_mm: np.ndarray):
        super().__init__()
        self.designs_mm = np.atleast_2d(np.asarray(designs_mm, float))

    def _do(self, problem, n_samples: int, *args, **kwargs):
        X = super()._do(problem, n_samples, *args, **kwargs)
        k = min(len(self.designs_mm), n_samples)
        X[:k] = np.clip(self.designs_mm[:k], problem.xl, problem.xu)
        return X


def nsga2_algorithm(opts: NSGA2Settings, sampling: Sampling | None = None) -> PymooNSGA2:
    """The project's one NSGA-II set-up (Deb et al. 2002): SBX crossover and polynomial
    mutation as ``opts`` says, duplicates eliminated; uniform random sampling unless given."""
    mutation = (PM(prob=1.0, prob_var=opts.pm, eta=opts.eta_m) if opts.pm_per == "variable"
                else PM(prob=opts.pm, eta=opts.eta_m))
    return PymooNSGA2(pop_size=opts.pop_size, sampling=sampling or FloatRandomSampling(),
                      crossover=SBX(prob=opts.pc, eta=opts.eta_c), mutation=mutation, eliminate_duplicates=True)


@dataclass(frozen=True)
class OptimisationResult:
    front: pd.DataFrame       # Pareto set: <var>_mm..., objectives (own units)
    evaluated: pd.DataFrame   # every evaluated design, generation-tagged
    history: pd.DataFrame     # per-generation progress
    converged_at: int | None  # generation where the beta rule stopped the run (None: cap reached)


def run_nsga2(evaluate: Evaluate, var_names: Sequence[str], lower_mm, upper_mm, objectives: Sequence[str],
              senses: Sequence[str], opts: NSGA2Settings, seed: int, constraints: Sequence[str] = (),
              weights: Sequence[float] | None = None, initial_mm: np.ndarray | None = None,
              prefetch: Callable[[np.ndarray], Any] | None = None) -> OptimisationResult:
    """Seeded NSGA-II; the same seed and objectives give the same result.

    ``prefetch``: called with each generation's designs (SI, (k, n_var)) before ``evaluate``
    sees them one by one, e.g. :meth:`pipeline.toolkit.objectives.Evaluator.batch`, which
    evaluates them together and caches the results.

    ``weights`` (per objective, for the convergence rule; default equal) weigh the objectives
    in their minimised form. ``initial_mm`` (k, n_var): designs [mm] that enter the initial
    population (:class:`SeededSampling`; the rest uniform random), e.g. the arm file's design
    and the reference designs; None: all random (as before).
    """
    sampling = FloatRandomSampling() if initial_mm is None or len(initial_mm) == 0 else SeededSampling(initial_mm)
    algorithm = nsga2_algorithm(opts, sampling)
    problem = DesignProblem(evaluate, lower_mm, upper_mm, senses, len(constraints), prefetch)
    w = np.ones(len(objectives)) if weights is None else np.asarray(weights, float)
    progress = Progress(objectives, problem.sign, w, opts)
    res = minimize(problem, algorithm, ("n_gen", opts.n_gen), seed=int(seed), callback=progress, verbose=False)
    cols = [f"{k}_mm" for k in var_names]
    X = res.X if res.X is not None else np.zeros((0, len(cols)))
    front = pd.DataFrame(np.atleast_2d(X), columns=cols)
    F = np.atleast_2d(res.F) * problem.sign if res.F is not None else np.zeros((0, len(objectives)))
    for k, n in enumerate(objectives):
        front[n] = F[:, k]
    ev = pd.DataFrame(problem.evaluated, columns=["generation", *cols, *objectives, *[f"g_{c}" for c in constraints]])
    ev["generation"] = ev["generation"].astype(int)
    return OptimisationResult(front, ev, pd.DataFrame(progress.rows), progress.converged_at)


def weakly_dominates(a: Sequence[float], b: Sequence[float], senses: Sequence[str], tol: float = 1e-12) -> bool:
    """True if objective vector ``a`` is at least as good as ``b`` in every objective (own senses)."""
    sign = np.array([1.0 if s == "min" else -1.0 for s in senses])
    da, db = np.asarray(a, float) * sign, np.asarray(b, float) * sign
    return bool(np.all(da <= db + tol * np.maximum(1.0, np.abs(db))))


def dominates(a: Sequence[float], b: Sequence[float], senses: Sequence[str], tol: float = 1e-12) -> bool:
    """True if ``a`` weakly dominates ``b`` and is better in at least one objective."""
    return weakly_dominates(a, b, senses, tol) and not weakly_dominates(b, a, senses, tol)


def choose_weighted(front: pd.DataFrame, objectives: Sequence[str], senses: Sequence[str],
                    weights: Sequence[float], tie: str) -> int:
    """Row of the front minimising sum_k w_k F_hat_k (objectives min-max normalised over the
    front, maximised ones flipped); ties: the smaller ``tie`` objective (in its minimised form)."""
    score = np.zeros(len(front))
    for n, s, w in zip(objectives, senses, weights):
        v = front[n].to_numpy() * (1.0 if s == "min" else -1.0)
        score = score + w * ((v - v.min()) / (v.max() - v.min()) if v.max() > v.min() else np.zeros_like(v))
    t = front[tie].to_numpy() * (1.0 if senses[list(objectives).index(tie)] == "min" else -1.0)
    return int(np.lexsort((t, score))[0])
