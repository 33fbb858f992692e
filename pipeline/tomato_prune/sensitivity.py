"""Sensitivity of the gap to the paper to its unstated task-space geometry (issue 13, item 5).

Each reading (config ``tomato_prune.sensitivity.variants``) is a task space of its own:
v at the paper's design and the designed lengths from the exact reachability map, and the
paper's own solver (penalty + golden section + Powell) on a seeded subsample, both at the
paper's design (its v) and at the search bounds (its required d1, d4 per reached form,
whose largest values are the paper's minimax read literally). Every reading uses the same
seeded uniform numbers (common random numbers), so the rows differ by the reading only.
"""
from __future__ import annotations

import logging
import time
from typing import Any

import numpy as np

from pipeline.toolkit.sampling import rng_from

from .baseline import paper_posture
from .geometry import PrrprGeometry
from .optimisation import literal_minimax, optimise_lengths
from .posture import assemble, axis_cost, solve_posture
from .reachability import reach_map, share_at
from .settings import Settings, TaskSpace
from .task_space import branch_directions, sample_points

log = logging.getLogger(__name__)


def paper_solver_share(g: PrrprGeometry, D: np.ndarray, l: np.ndarray, d1max: float, d4max: float,
                       band: tuple[float, float], penalty: float) -> tuple[np.ndarray, np.ndarray]:
    """(reachable, q) of the paper's solver on forms D, l at a design [m]."""
    d1 = np.array([paper_posture(g, D[i], l[i], d1max, d4max, penalty) for i in range(len(D))])
    r = assemble(g, D, l, d1, axis_cost(g, D, l, d1, d4max), band)
    return r.reachable, r.q


def reading_row(s: Settings, g: PrrprGeometry, t: TaskSpace, seed: int, paper: tuple[float, float]) -> dict[str, Any]:
    """All numbers of one reading (lengths [m], shares 0..1)."""
    sens = s.sensitivity
    P = sample_points(t, seed)
    L, _, _ = branch_directions(t)
    rm = reach_map(g, P, L, s.sweep_d1[1], s.sweep_d4[1], s.alpha_band, sens.d1_step, sens.d4_step, paper[1])
    v_paper, _ = share_at(rm, *paper)
    design = optimise_lengths(rm, s.loss_pct)
    lit = literal_minimax(rm) if rm.reach_opt.any() else (np.nan, np.nan)   # a reading may reach nothing
    D, l = np.repeat(P, len(L), axis=0), np.tile(L, (len(P), 1))
    idx = np.sort(rng_from(seed, "tomato_prune/sensitivity").choice(len(D), size=min(sens.paper_solver_forms, len(D)),
                                                                     replace=False))
    reach_pp, _ = paper_solver_share(g, D[idx], l[idx], *paper, s.alpha_band, s.baseline_penalty)
    cf = solve_posture(g, D[idx], l[idx], *paper, s.alpha_band, sens.d1_step, s.iterations)
    reach_pb, qb = paper_solver_share(g, D[idx], l[idx], s.sweep_d1[1], s.sweep_d4[1], s.alpha_band,
                                      s.baseline_penalty)
    lit_p = (float(np.max(qb[reach_pb, 0])), float(np.max(qb[reach_pb, 3]))) if reach_pb.any() else (np.nan, np.nan)
    none = not rm.reach_opt.any()                  # nothing reachable: no design to speak of
    return {"v_paper_design": v_paper, "v_search_bounds": float(rm.v[-1, -1]),
            "design_d1max_m": np.nan if none else design.d1max, "design_d4max_m": np.nan if none else design.d4max,
            "v_design": design.v,
            "literal_minimax_d1_m": lit[0], "literal_minimax_d4_m": lit[1],
            "n_subsample": int(len(idx)), "v_closed_form_subsample": float(cf.reachable.mean()),
            "v_paper_solver_subsample": float(reach_pp.mean()),
            "paper_solver_minimax_d1_m": lit_p[0], "paper_solver_minimax_d4_m": lit_p[1]}


def sensitivity_table(s: Settings, g: PrrprGeometry, seed: int, paper: tuple[float, float]) -> list[dict[str, Any]]:
    """One row per reading, in config order, with the overrides that define it."""
    rows = []
    for name, t in s.sensitivity.variants.items():
        t0 = time.perf_counter()
        row = {"reading": name, "overrides": " ".join(f"{k}={v}" for k, v in s.sensitivity.overrides[name].items())
               or "(default task space)", **reading_row(s, g, t, seed, paper)}
        rows.append(row)
        log.info("reading %s: v at the paper's design %.2f %%, design %.0f / %.0f mm (%.1f s)", name,
                 100 * row["v_paper_design"], 1e3 * row["design_d1max_m"], 1e3 * row["design_d4max_m"],
                 time.perf_counter() - t0)
    return rows


def closest_reading(rows: list[dict[str, Any]], v_pct: float, d1_mm: float, d4_mm: float) -> dict[str, Any]:
    """The reading nearest the paper: smallest |v - v_paper| [pp] + relative length error [%]."""
    rows = [r for r in rows if np.isfinite(r["design_d1max_m"])] or rows

    def score(r):
        return (abs(100 * r["v_paper_design"] - v_pct) + 100 * abs(1e3 * r["design_d1max_m"] - d1_mm) / d1_mm
                + 100 * abs(1e3 * r["design_d4max_m"] - d4_mm) / d4_mm)
    return min(rows, key=score)
