"""Study functions behind the tomato_prune rules: each takes the config section and files,
returns plain results (dicts of numbers, arrays) for the rule to write."""
from __future__ import annotations

import logging
import time
from typing import Any, Mapping

import numpy as np

from casadi_models.arm_files import load_arm
from casadi_models.kinematics import kinematics
from pipeline.toolkit.sampling import rng_from

from casadi_models.minimax import design_limits, minimax_design, minimax_front, smallest_limits
from casadi_models.posture_nlp import DONE_COS, build_posture_nlp, cold_starts, solve_best, solve_forms

from .baseline import paper_posture
from .casadi_check import agreement, exact_minimax
from .sensitivity import sensitivity_table
from .geometry import prrpr_geometry
from .optimisation import literal_minimax, optimise_lengths, plateau, sweep_d4
from .posture import PostureResult, assemble, axis_cost, solve_posture
from .reachability import ReachMap, reach_map, share_at
from .settings import MM, Settings, settings
from .task_space import branch_directions, sample_points

log = logging.getLogger(__name__)
STUDY = "tomato_prune"


def study_settings(section: Mapping[str, Any]) -> Settings:
    """Validated settings; the design bounds come from the arm file."""
    return settings(section, load_arm(section["arm"]).design_bounds)


def paper_design(s: Settings) -> tuple[float, float]:
    """The paper's optimum (d1max, d4max) [m]."""
    return s.paper["d1max_mm"] * MM, s.paper["d4max_mm"] * MM


def task_space_study(section: Mapping[str, Any], seed: int) -> dict[str, np.ndarray]:
    """Cut points, branch directions and their angles (arrays for task_space.npz)."""
    t = study_settings(section).task
    l, gamma, phi = branch_directions(t)
    return {"points": sample_points(t, seed), "directions": l, "opening": gamma, "azimuth": phi}


def forms(task: Mapping[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Every (point, direction) pair, point-major: D (N, 3), l (N, 3)."""
    P, l = task["points"], task["directions"]
    return np.repeat(P, len(l), axis=0), np.tile(l, (len(P), 1))


def reach_study(section: Mapping[str, Any], task: Mapping[str, np.ndarray]) -> ReachMap:
    """The reachability map over the design bounds of the arm file."""
    s = study_settings(section)
    g = prrpr_geometry(load_arm(s.arm))
    return reach_map(g, task["points"], task["directions"], s.sweep_d1[1], s.sweep_d4[1], s.alpha_band,
                     s.d1_step, s.d4_step, paper_design(s)[1])


def verify_postures(arm_name: str, D: np.ndarray, l: np.ndarray, q: np.ndarray, p: np.ndarray) -> dict[str, float]:
    """Section 5.1 steps (3)-(4): FK (CasADi, Table 1) of the solutions; worst position error [m],
    worst alpha mismatch [deg] against acos(l . z5), worst |X5 . l|, limit violations."""
    arm, ok = load_arm(arm_name), np.all(np.isfinite(q), axis=1)
    T = kinematics(arm_name).fk(q[ok], p)
    lo, hi = arm.joint_limits(p)
    return {"n_checked": int(ok.sum()),
            "max_position_error_m": float(np.max(np.linalg.norm(T[:, :3, 3] - D[ok], axis=1), initial=0.0)),
            "max_x5_dot_l": float(np.max(np.abs(np.sum(T[:, :3, 0] * l[ok], axis=1)), initial=0.0)),
            "limit_violations": int(np.sum((q[ok] < lo - 1e-12) | (q[ok] > hi + 1e-12)))}


def posture_study(section: Mapping[str, Any], task: Mapping[str, np.ndarray], seed: int) -> tuple[dict, dict]:
    """Posture-optimal IK of every form at the paper's design, checked by FK, and the paper's
    solver on a seeded subsample. Returns (result json, arrays)."""
    s = study_settings(section)
    g, (d1max, d4max) = prrpr_geometry(load_arm(s.arm)), paper_design(s)
    D, l = forms(task)
    t0 = time.perf_counter()
    r = solve_posture(g, D, l, d1max, d4max, s.alpha_band, s.d1_step, s.iterations)
    t_ours = time.perf_counter() - t0
    log.info("posture IK of %d forms: %.1f s", len(D), t_ours)
    check = verify_postures(s.arm, D, l, r.q, np.array([d1max, d4max]))
    base = baseline_comparison(s, g, D, l, r, seed)
    n_dir = len(task["directions"])
    result = {"design_m": [d1max, d4max], "n_forms": len(D), "reachable_share": float(r.reachable.mean()),
              "feasible_share": float(r.feasible.mean()), "runtime_s": t_ours,
              "forms_per_s": len(D) / t_ours, "fk_check": check, "baseline": base,
              "beta_percentiles_deg": dict(zip(("p5", "p25", "p50", "p75", "p95"),
                                               np.percentile(r.beta, [5, 25, 50, 75, 95]).tolist()))}
    arrays = {"q": r.q, "alpha": r.alpha, "beta": r.beta, "reachable": r.reachable,
              "reach_by_direction": r.reachable.reshape(-1, n_dir).mean(axis=0)}
    return result, arrays


def posture_result(arrays: Mapping[str, np.ndarray], section: Mapping[str, Any]) -> PostureResult:
    """The closed-form answers of posture.npz (the posture rule's arrays) as a PostureResult."""
    q = np.asarray(arrays["q"])
    return PostureResult(q, np.asarray(arrays["alpha"]), np.asarray(arrays["beta"]), np.isfinite(q).all(axis=1),
                         np.asarray(arrays["reachable"], dtype=bool))


def baseline_comparison(s: Settings, g, D, l, r, seed: int) -> dict[str, Any]:
    """The paper's penalty + golden section + Powell on ``s.baseline_forms`` seeded forms."""
    d1max, d4max = paper_design(s)
    idx = np.sort(rng_from(seed, "tomato_prune/baseline").choice(len(D), size=min(s.baseline_forms, len(D)),
                                                                  replace=False))
    t0 = time.perf_counter()
    d1 = np.array([paper_posture(g, D[i], l[i], d1max, d4max, s.baseline_penalty) for i in idx])
    t_paper = time.perf_counter() - t0
    cost = axis_cost(g, D[idx], l[idx], d1, d4max)
    b = assemble(g, D[idx], l[idx], d1, cost, s.alpha_band)
    t0 = time.perf_counter()
    solve_posture(g, D[idx], l[idx], d1max, d4max, s.alpha_band, s.d1_step, s.iterations)
    t_ours = time.perf_counter() - t0
    log.info("paper solver on %d forms: %.1f s", len(idx), t_paper)
    dbeta = r.beta[idx] - b.beta
    return {"n_forms": int(len(idx)), "index": idx.tolist(), "beta_paper_deg": b.beta.tolist(),
            "beta_ours_deg": r.beta[idx].tolist(), "reachable_paper": b.reachable.tolist(),
            "reachable_ours": r.reachable[idx].tolist(),
            "reach_agreement": float(np.mean(b.reachable == r.reachable[idx])),
            "ours_better_deg_max": float(dbeta.max()), "paper_better_deg_max": float(-dbeta.min()),
            "share_paper_worse_1deg": float(np.mean(dbeta > 1.0)),
            "seconds_per_form_paper": t_paper / len(idx), "seconds_per_form_ours": t_ours / len(idx),
            "speedup": t_paper / t_ours}


def optimise_study(section: Mapping[str, Any], rm: ReachMap) -> dict[str, Any]:
    """Optimum lengths, the literal minimax, the Fig. 6/7 sweeps and their plateaus, the shortcut check."""
    s = study_settings(section)
    d1p, d4p = paper_design(s)
    best = optimise_lengths(rm, s.loss_pct)
    others = {f"{x:g}": optimise_lengths(rm, x) for x in (0.0, 0.1, 0.5, 1.0, 2.0)}
    x6, v6 = sweep_d4(rm, d1p)
    w7 = (s.paper["fig7_plateau_from_mm"] * MM, s.paper["fig7_plateau_to_mm"] * MM)
    v_p, vc_p = share_at(rm, d1p, d4p)
    v_o, vc_o = share_at(rm, best.d1max, best.d4max)
    lit = literal_minimax(rm)
    return {
        "design_m": [best.d1max, best.d4max], "v_design": best.v, "v_target": best.v_target,
        "loss_pct": s.loss_pct, "v_search_bounds": float(rm.v[-1, -1]),
        "search_bounds_m": [float(rm.d1[-1]), float(rm.d4[-1])],
        "designs_by_loss_pct": {k: {"d1max_m": d.d1max, "d4max_m": d.d4max, "v": d.v} for k, d in others.items()},
        "literal_minimax_m": list(lit),
        "v_paper_design": v_p, "v_cum_paper_design": vc_p, "v_cum_design": vc_o,
        "max_shortcut_gap": float(np.max(rm.v - rm.v_cum)),
        "fig6_plateau": float(v6[-1]), "fig6_first_max_d4_m": float(x6[np.argmax(v6 >= v6[-1] - 1e-12)]),
        "fig6_v_at_630mm": float(v6[int(np.searchsorted(x6, 0.63 + 1e-12)) - 1]),
        "fig7_plateau": plateau(rm.d1, rm.v_d4_fixed, w7), "fig7_window_m": list(w7),
        "fig7_v_end": float(rm.v_d4_fixed[-1]),
        "fig7_monotone": bool(np.all(np.diff(rm.v_d4_fixed) >= 0)),
        "fig6_monotone": bool(np.all(np.diff(v6) >= 0)),
        "front_d1_m": best.front_d1.tolist(), "front_d4_m": best.front_d4.tolist(),
    }


def casadi_study(section: Mapping[str, Any], task: Mapping[str, np.ndarray], seed: int,
                 closed_form: PostureResult | None = None) -> tuple[dict, dict]:
    """Issue 15: the posture NLP (built from the arm file) on every form at the paper's design
    against the closed form (``closed_form``: the posture rule's answers on every form, else
    solved here), and the minimax as CasADi problems on a seeded subsample of forms.
    Returns (result json, arrays)."""
    s = study_settings(section)
    c = s.casadi
    arm = load_arm(s.arm)
    g, paper = prrpr_geometry(arm), np.array(paper_design(s))
    bounds = np.array([s.sweep_d1[1], s.sweep_d4[1]])
    band_deg = tuple(np.degrees(s.alpha_band))
    if c.nlp_points:
        task = {**task, "points": task["points"][:c.nlp_points]}
    D, l = forms(task)
    if closed_form is None:
        closed_form = solve_posture(g, D, l, *paper, s.alpha_band, s.d1_step, s.iterations)
    cf = _first(closed_form, len(D))
    nlp = build_posture_nlp(arm, tol=c.ipopt_tol, tol_pos=c.tol_pos, method=c.method, threads=c.threads)
    t0 = time.perf_counter()
    r = solve_forms(nlp, task["points"], task["directions"], paper, c.n_cold, rng_from(seed, "tomato_prune/nlp"),
                    c.threads, c.sweeps)
    t_nlp = time.perf_counter() - t0
    log.info("posture NLP (%s) of %d forms: %.1f s", c.method, len(D), t_nlp)
    agree = agreement(cf, r, band_deg)
    agree.update({"method": c.method, "runtime_nlp_s": t_nlp, "nlp_solves": r.solves, "forms_per_s_nlp": len(D) / t_nlp})
    if c.ipopt_points:
        agree["solvers"] = solver_comparison(s, arm, task, paper, cf, band_deg, seed)
    minimax = minimax_study(s, g, nlp, D, l, r, paper, bounds, band_deg, seed)
    result = {"design_m": paper.tolist(), "agreement": agree, "minimax": minimax,
              "settings": {"n_cold_starts": c.n_cold, "sweeps": c.sweeps, "threads": c.threads,
                           "ipopt_tol": c.ipopt_tol, "tol_pos_m": c.tol_pos}}
    arrays = {"q_nlp": r.q, "alpha_nlp": r.alpha, "beta_nlp": r.beta, "reachable_nlp": r.reachable(band_deg),
              "beta_closed_form": cf.beta, "reachable_closed_form": cf.reachable}
    return result, arrays


def _first(r: PostureResult, n: int) -> PostureResult:
    """The first ``n`` forms of a closed-form result."""
    if len(r.q) < n:
        raise ValueError(f"closed-form result has {len(r.q)} forms, the NLP solves {n}")
    return PostureResult(*(getattr(r, k)[:n] for k in PostureResult.__dataclass_fields__))


def solver_comparison(s: Settings, arm, task: Mapping[str, np.ndarray], paper: np.ndarray, cf, band_deg,
                      seed: int) -> dict[str, Any]:
    """IPOPT and the batched SQP on the first ``ipopt_points`` cut points (x all directions), same
    driver and starts, timed in this process: forms/s, agreement with the closed form, the SQP's
    speed ratio over IPOPT."""
    c = s.casadi
    sub = {**task, "points": task["points"][:c.ipopt_points]}
    n = len(sub["points"]) * len(sub["directions"])
    cf_sub = _first(cf, n)
    Ds, ls = forms(sub)
    t0 = time.perf_counter()
    solve_posture(prrpr_geometry(arm), Ds, ls, *paper, s.alpha_band, s.d1_step, s.iterations)
    t = time.perf_counter() - t0
    out: dict[str, Any] = {"n_forms": n, "closed_form": {"runtime_s": t, "forms_per_s": n / t}}
    for method in ("ipopt", "sqp"):
        nlp = build_posture_nlp(arm, tol=c.ipopt_tol, tol_pos=c.tol_pos, method=method, threads=c.threads)
        t0 = time.perf_counter()
        r = solve_forms(nlp, sub["points"], sub["directions"], paper, c.n_cold, rng_from(seed, "tomato_prune/nlp"),
                        c.threads, c.sweeps)
        t = time.perf_counter() - t0
        a = agreement(cf_sub, r, band_deg)
        out[method] = {"runtime_s": t, "forms_per_s": n / t, "solves": r.solves,
                       **{k: a[k] for k in ("same_verdict", "closed_form_better_deg_max", "nlp_better_deg_max",
                                            "share_closed_form_better_0p1deg", "reachable_nlp")}}
        log.info("%s on %d forms: %.1f s", method, n, t)
    out["speed_ratio_sqp_over_ipopt"] = out["ipopt"]["runtime_s"] / out["sqp"]["runtime_s"]
    out["speed_ratio_sqp_over_closed_form"] = out["closed_form"]["runtime_s"] / out["sqp"]["runtime_s"]
    return out


def minimax_study(s: Settings, g, nlp, D, l, r, paper, bounds, band_deg, seed: int) -> dict[str, Any]:
    """The minimax over the forms the NLP reaches (seeded subsample), at the paper's design and at
    the search bounds, each beside the closed-form brute force: the all-reachable front with the
    posture NLP as the oracle (global to its grid), the coupled epigraph NLP (postures free)
    started from the front's answer and, at the search bounds, also from the posture-optimal
    postures (local: where last session's answer came from); and with the posture-optimal
    postures fixed (the paper's procedure, an LP)."""
    c = s.casadi
    idx = np.sort(rng_from(seed, "tomato_prune/minimax").choice(len(D), size=min(c.minimax_forms, len(D)),
                                                                 replace=False))
    Ds, ls = D[idx], l[idx]
    w = np.array(c.weights)
    out: dict[str, Any] = {"n_forms": int(len(idx)), "weights": list(c.weights), "brute_force_d1_step_m": s.d1_step}
    at = {"paper_design": (paper, r.q[idx], r.reachable(band_deg)[idx])}
    cold = cold_starts(nlp, bounds, c.minimax_starts, rng_from(seed, "tomato_prune/minimax_starts"))
    starts = [np.where(np.isfinite(r.q[idx]), r.q[idx], cold[0])] + [np.repeat(q0[None], len(idx), axis=0)
                                                                       for q0 in cold]
    rb = solve_best(nlp, Ds, ls, bounds, starts, c.threads, DONE_COS)
    at["search_bounds"] = (bounds, rb.q, rb.reachable(band_deg))
    for key, (p, q, reach) in at.items():
        t0 = time.perf_counter()
        fr = minimax_front(nlp, Ds[reach], ls[reach], q[reach], band_deg, w, c.minimax_grid, c.minimax_bisections,
                           cold)
        t_f = time.perf_counter() - t0
        t0 = time.perf_counter()
        m = minimax_design(nlp.arm, Ds[reach], ls[reach], fr.q, band_deg, w, warm=True)
        t_m = time.perf_counter() - t0
        # the coupled NLP started feasible at the front's design: an answer that is not better
        # (failed, or violating its constraints) is not taken; the front's design stands
        taken = m.max_violation <= 1e-6 and float(w @ m.limits) <= float(w @ fr.best) + 1e-9
        ex = exact_minimax(g, Ds[reach], ls[reach], bounds[0], bounds[1], s.alpha_band, s.d1_step, c.weights)
        out[key] = {"design_m": p.tolist(), "n_reached": int(reach.sum()),
                    "casadi_m": (m.limits if taken else fr.best).tolist(), "coupled_m": m.limits.tolist(),
                    "coupled_taken": bool(taken),
                    "status": m.status, "max_violation": m.max_violation, "runtime_s": t_m,
                    "front_m": fr.best.tolist(), "front_runtime_s": t_f, "front_solves": fr.solves,
                    "front_grid_m": fr.grid.tolist(), "front_need_m": fr.need.tolist(), "closed_form_m": list(ex)}
        if key == "search_bounds":
            t0 = time.perf_counter()
            ml = minimax_design(nlp.arm, Ds[reach], ls[reach], q[reach], band_deg, w)
            out[key]["local_from_optimal_postures_m"] = ml.limits.tolist()
            out[key]["local_status"] = ml.status
            out[key]["local_runtime_s"] = time.perf_counter() - t0
        log.info("minimax over %d forms reached at %s: front %s, CasADi %s, closed form %s (%.1f + %.1f s)",
                 reach.sum(), key, np.round(1e3 * fr.best, 1), np.round(1e3 * m.limits, 1),
                 np.round(1e3 * np.array(ex), 1), t_f, t_m)
    rb_reach = at["search_bounds"][2]
    cols = [i for i, _ in design_limits(nlp.arm)]
    fixed = smallest_limits(rb.q[rb_reach][:, cols], w)
    cf_b = solve_posture(g, Ds, ls, *bounds, s.alpha_band, s.d1_step, s.iterations)
    out["fixed_postures"] = {"casadi_m": fixed.tolist(),
                             "closed_form_m": [float(np.nanmax(cf_b.q[cf_b.reachable, 0])),
                                               float(np.nanmax(cf_b.q[cf_b.reachable, 3]))]}
    return out


def sensitivity_study(section: Mapping[str, Any], seed: int) -> list[dict[str, Any]]:
    """Issue 13 item 5: one row per task-space reading (see sensitivity.py)."""
    s = study_settings(section)
    return sensitivity_table(s, prrpr_geometry(load_arm(s.arm)), seed, paper_design(s))
