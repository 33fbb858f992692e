"""The study's steps as functions of the validated config section and the run seed."""
from __future__ import annotations

import logging
import time
from typing import Any, Mapping

import numpy as np

from casadi_models.kinematics import build_kinematics, kinematics
from pipeline.toolkit.sampling import rng_from

from . import indices as ix
from . import readings as rd
from .optimisation import DesignSpace, count_near, front_extremes, non_dominated, run_nsga2, sample_feasible
from .task_space import reach_bounds

log = logging.getLogger("pipeline.vine_prune")
INTEGRATED_JOINTS = (1, 2, 3)  # 0-based: joints 2-4; joint 1 leaves the singular values unchanged


def task_space(section: Mapping[str, Any]) -> dict:
    """Eq. 2-4 from ``task_space`` (A, B, R, rounding, margin)."""
    t = section["task_space"]
    return reach_bounds(t["A_m"], t["B_m"], t["R_m"], t["rounding_m"], t["margin_m"])


def grids(section: Mapping[str, Any], seed: int) -> tuple[ix.Evaluator, ix.Grid, ix.Grid]:
    """Evaluator of the arm section, its Gauss-Legendre grid and seeded Monte Carlo sample."""
    c = section["indices"]
    kin = kinematics(section["arm_section"])
    lo, hi = kin.arm.joint_limits()
    gl = ix.gauss_legendre_grid(lo, hi, INTEGRATED_JOINTS, c["nodes_per_interval"], c["breakpoints_deg"])
    mc = ix.monte_carlo_grid(lo, hi, INTEGRATED_JOINTS, c["n_monte_carlo"], rng_from(seed, "vine_prune", "indices_mc"))
    return ix.Evaluator(kin), gl, mc


def ratio_range(section: Mapping[str, Any]) -> tuple[float, float]:
    """Smallest and largest l3/l2 in the design box of Eq. 20."""
    lo, hi = section["optimisation"]["design_bounds_m"]
    return lo / hi, hi / lo


def indices_study(section: Mapping[str, Any], seed: int) -> tuple[dict, dict[str, np.ndarray]]:
    """Eq. 15 fit, quadrature/Monte Carlo cross-check, Eq. 16 check and the ratio tables."""
    t0 = time.perf_counter()
    c = section["indices"]
    ev, gl, mc = grids(section, seed)
    lo_b, hi_b = section["optimisation"]["design_bounds_m"]
    log.info("Gauss-Legendre grid: %d nodes; Monte Carlo: %d samples", len(gl.W), len(mc.W))
    fit = ix.fit_eq15(ev, gl, np.linspace(lo_b, hi_b, c["fit_grid"]))
    lo, hi = ev.kin.arm.joint_limits()
    a_exact = ix.exact_a(lo[1], hi[1], lo[3], hi[3])
    log.info("Eq. 15 fit: a = %.12g (closed form %.12g), b = %.12g, c = %.3g, residual %.3g",
             fit["a"], a_exact, fit["b"], fit["c_cross"], fit["max_rel_residual"])
    p0 = tuple(section["optimisation"]["near_design_m"])
    gl_p0, mc_p0 = ix.global_indices(ev, gl, p0), ix.global_indices(ev, mc, p0)
    se = ix.monte_carlo_stderr(ev, mc, p0)
    # Eq. 16: the same ratio at several scales gives the same isotropy
    scales = [0.5, 1.0, 1.5]
    iso_scaled = [ix.global_indices(ev, gl, (k * p0[0], k * 0.8 * p0[1])) for k in scales]
    r0, r1 = ratio_range(section)
    table = ix.ratio_table(ev, gl, np.geomspace(r0, r1, c["n_ratios"]))
    closed = ix.eq15_closed_form(lo, hi) if ev.kin.arm.joints[3].theta == 0 else None
    result = {
        "eq15_closed_form": closed, "eq15_exact": exact_digits(lo, hi) if closed else None,
        "task_space": task_space(section),
        "grid": {"kind": "composite Gauss-Legendre", "nodes": int(len(gl.W)), "joints_integrated": [2, 3, 4],
                 "nodes_per_interval": c["nodes_per_interval"], "breakpoints_deg": c["breakpoints_deg"],
                 "n_monte_carlo": int(len(mc.W))},
        "eq15_fit": fit, "a_closed_form": a_exact,
        "paper": {"a": c["paper_a"], "b": c["paper_b"]},
        "at_design": {"design_m": list(p0), "gauss_legendre": gl_p0, "monte_carlo": mc_p0, "monte_carlo_stderr": se},
        "eq16_check": {"ratio": 0.8 * p0[1] / p0[0], "scales": scales,
                       "iso_volume": [d["iso_volume"] for d in iso_scaled],
                       "iso_uniform": [d["iso_uniform"] for d in iso_scaled],
                       "w2_mean_over_k6": [d["w2_mean"] / k**6 for d, k in zip(iso_scaled, scales)]},
        "runtime_s": time.perf_counter() - t0,
    }
    cache: dict = {}  # readings on the same arm and grid share one ratio table
    result["readings"] = {r["name"]: reading_indices(section, r, cache) for r in rd.readings(section)}
    result["runtime_s"] = time.perf_counter() - t0
    return result, table


def exact_digits(lo: np.ndarray, hi: np.ndarray) -> dict | None:
    """Eq. 15's a, b of both globalisations to 25 digits (sympy), for symmetric whole-degree
    ranges of joints 2-4; None otherwise."""
    from .symbolic import exact_coefficients
    import sympy as sp

    deg = np.degrees(hi[1:4])
    if not (np.allclose(lo[1:4], -hi[1:4]) and np.allclose(deg, np.round(deg), atol=1e-9)):
        return None
    ex = exact_coefficients(*(int(round(d)) for d in deg))
    return {m: {k: str(sp.N(v, 25)) for k, v in ab.items()} for m, ab in ex.items()}


def reading_indices(section: Mapping[str, Any], reading: Mapping[str, Any], cache: dict | None = None) -> dict:
    """One reading's arm section, Eq. 15 fit of its manipulability form, indices at the chosen
    design and its ratio table (lists), on its own Gauss-Legendre grid. ``cache`` keeps the
    grid, ratio table and fits of readings with the same arm and quadrature."""
    t0 = time.perf_counter()
    c = rd.indices_settings(section, reading)
    arm = rd.section_arm(section, reading)
    cache = {} if cache is None else cache
    grid_key = (repr(arm.joints), repr(sorted((k, tuple(v)) for k, v in c["breakpoints_deg"].items())),
                c["nodes_per_interval"], c["n_ratios"], c["fit_grid"])
    if grid_key not in cache:
        ev = ix.Evaluator(build_kinematics(arm))
        lo, hi = arm.joint_limits()
        gl = ix.gauss_legendre_grid(lo, hi, INTEGRATED_JOINTS, c["nodes_per_interval"], c["breakpoints_deg"])
        r0, r1 = ratio_range(section)
        cache[grid_key] = {"ev": ev, "gl": gl, "table": ix.ratio_table(ev, gl, np.geomspace(r0, r1, c["n_ratios"])),
                           "fits": {}}
    entry = cache[grid_key]
    ev, gl, table = entry["ev"], entry["gl"], entry["table"]
    lo_b, hi_b = section["optimisation"]["design_bounds_m"]
    key = fit_key(c)
    if key not in entry["fits"]:
        entry["fits"][key] = ix.fit_eq15(ev, gl, np.linspace(lo_b, hi_b, c["fit_grid"]), key)
    fit = entry["fits"][key]
    p0 = tuple(section["optimisation"]["near_design_m"])
    log.info("reading %s: a = %.15g, b = %.15g (printed %.15g, %.15g)", reading["name"], fit["a"], fit["b"],
             c["paper_a"], c["paper_b"])
    return {
        "name": reading["name"], "note": reading.get("note", ""),
        "settings": {k: reading[k] for k in (*rd.INDEX_KEYS, *rd.ARM_KEYS) if k in reading},
        "manipulability_form": c["manipulability_form"], "isotropy_weighting": c["isotropy_weighting"],
        "section": {"name": arm.name, "joints": [[j.type, j.a, j.alpha, j.d, j.theta, j.lower, j.upper]
                                                  for j in arm.joints], "units": "m, rad"},
        "eq15_fit": {k: v for k, v in fit.items() if k != "points"}, "fit_key": fit_key(c),
        "printed_over_ours": {"a": c["paper_a"] / fit["a"], "b": c["paper_b"] / fit["b"]},
        "at_design": ix.global_indices(ev, gl, p0),
        "table": {k: np.asarray(v).tolist() for k, v in table.items()},
        "runtime_s": time.perf_counter() - t0,
    }


def fit_key(c: Mapping[str, Any]) -> str:
    key = rd.MANIPULABILITY_KEY[c["manipulability_form"]]
    return "w2_mean" if key == "w_gosselin" else key


def objectives(section: Mapping[str, Any], fit: Mapping[str, float], table: Mapping[str, np.ndarray],
               cross: bool = False):
    """Eq. 17-18 as a vectorised function of (l2, l3) [m] from the derived closed forms.

    ``cross``: add the fitted l2^3 l3^3 term (zero for Table 2's joint box, not for every reading).
    """
    c = section["indices"]
    sur = ix.Surrogate(table)
    iso = rd.ISOTROPY_KEY[c["isotropy_weighting"]]

    def f(l2, l3):
        if c["manipulability_form"] in ("paper", "workspace_mean"):
            w = ix.eq15(fit["a"], fit["b"], l2, l3)
            if cross:
                w = w + fit["c_cross"] * l2**3 * l3**3
        else:
            w = sur("w_gosselin", l2, l3)
        return np.exp(-w), -sur(iso, l2, l3)
    return f


def optimisation_study(section: Mapping[str, Any], seed: int, indices_result: Mapping[str, Any],
                       table: Mapping[str, np.ndarray]) -> tuple[dict, dict[str, np.ndarray]]:
    """Feasible design space (Fig. 5-6), NSGA-II Pareto front (Fig. 7), extremes and counts."""
    t0 = time.perf_counter()
    o = section["optimisation"]
    ts = indices_result["task_space"]
    space = DesignSpace(ts["lower_m"], ts["upper_m"], *o["design_bounds_m"])
    fit = indices_result["eq15_fit"]
    f = objectives(section, fit, table)
    Xf = sample_feasible(space, o["n_feasible"], rng_from(seed, "vine_prune", "feasible"))
    F1, F2 = f(Xf[:, 0], Xf[:, 1])
    Ff = np.column_stack([F1, F2])
    sampled_front = non_dominated(Ff)
    log.info("feasible space: %d pairs, %d non-dominated", len(Xf), int(sampled_front.sum()))
    res = run_nsga2(space, f, o["pop_size"], o["n_gen"], o["crossover_prob"], o["mutation_prob"], seed)
    ext = front_extremes(res["front_X"], res["front_F"])
    ext_sampled = front_extremes(Xf[sampled_front], Ff[sampled_front])
    near = count_near(res["front_X"], tuple(o["near_design_m"]), o["near_tolerance_m"])
    # the chosen design's objectives, and how far it is from the front
    d = np.array([o["near_design_m"]])
    fd = np.column_stack(f(d[:, 0], d[:, 1]))[0]
    result = {
        "design_space": {"reach_lower_m": space.reach_lower, "reach_upper_m": space.reach_upper,
                         "length_bounds_m": o["design_bounds_m"]},
        "constraint_handling": "inequality constraints g <= 0, pymoo constrained dominance (paper: penalty)",
        "nsga2": {k: o[k] for k in ("pop_size", "n_gen", "crossover_prob", "mutation_prob")},
        "n_front": int(len(res["front_X"])), "n_population": int(len(res["X"])),
        "extremes": ext, "extremes_sampled": ext_sampled,
        "paper_point1_m": o["paper_point1_m"], "paper_point2_m": o["paper_point2_m"],
        "n_near_design": near, "near_tolerance_m": o["near_tolerance_m"], "paper_near_count": o["paper_near_count"],
        "chosen_design": {"l2_m": o["near_design_m"][0], "l3_m": o["near_design_m"][1],
                          "objective1": float(fd[0]), "objective2": float(fd[1]),
                          "dominated_by_front_members": int(((res["front_F"] <= fd).all(axis=1)
                                                             & (res["front_F"] < fd).any(axis=1)).sum())},
        "eq15_max_on_upper_reach": {"ours": eq15_maximiser(fit["a"], fit["b"], space),
                                    "paper_ab": eq15_maximiser(section["indices"]["paper_a"],
                                                               section["indices"]["paper_b"], space)},
        "n_feasible": int(len(Xf)), "n_sampled_front": int(sampled_front.sum()),
        "objective_ranges": {"f1": [float(F1.min()), float(F1.max())], "f2": [float(F2.min()), float(F2.max())]},
        "runtime_s": time.perf_counter() - t0,
    }
    result["readings"] = {name: reading_front(section, seed, r, space)
                          for name, r in indices_result.get("readings", {}).items()}
    result["runtime_s"] = time.perf_counter() - t0
    data = {"feasible_X": Xf, "feasible_F": Ff, "sampled_front": sampled_front, **res}
    return result, data


def reading_front(section: Mapping[str, Any], seed: int, reading: Mapping[str, Any], space: DesignSpace) -> dict:
    """The Pareto front (NSGA-II, same seed and settings) and its extremes under one reading."""
    o = section["optimisation"]
    sec = rd.with_reading(section, reading["settings"])
    table = {k: np.asarray(v) for k, v in reading["table"].items()}
    f = objectives(sec, reading["eq15_fit"], table, cross=True)
    Xf = sample_feasible(space, o["n_feasible"], rng_from(seed, "vine_prune", "feasible"))
    Ff = np.column_stack(f(Xf[:, 0], Xf[:, 1]))
    sampled = non_dominated(Ff)
    res = run_nsga2(space, f, o["pop_size"], o["n_gen"], o["crossover_prob"], o["mutation_prob"], seed)
    d = np.array([o["near_design_m"]])
    fd = np.column_stack(f(d[:, 0], d[:, 1]))[0]
    fit = reading["eq15_fit"]
    return {"extremes": front_extremes(res["front_X"], res["front_F"]),
            "extremes_sampled": front_extremes(Xf[sampled], Ff[sampled]),
            "n_front": int(len(res["front_X"])), "n_sampled_front": int(sampled.sum()),
            "n_near_design": count_near(res["front_X"], tuple(o["near_design_m"]), o["near_tolerance_m"]),
            "chosen_dominated_by_front_members": int(((res["front_F"] <= fd).all(axis=1)
                                                      & (res["front_F"] < fd).any(axis=1)).sum()),
            "eq15_max_on_upper_reach": eq15_maximiser(fit["a"], fit["b"], space, c=fit["c_cross"]),
            "front_X": res["front_X"][np.argsort(res["front_X"][:, 0])].tolist()}


def readings_evaluation(section: Mapping[str, Any], seed: int, arms_dir) -> dict:
    """Cut-point reachability and elbow-wall clearance of the 7R arm under each twist reading
    (the default's cut-points: same seed and config), its derived arm file in ``arms_dir``."""
    from pathlib import Path

    from .evaluation import cut_points, reach_cut_points

    c, ts = section["evaluation"], section["task_space"]
    X, kinds = cut_points(c, ts["A_m"], ts["B_m"], rng_from(seed, "vine_prune", "cut_points"))
    out = {}
    for r in rd.readings(section):
        if "joint2_twist_deg" not in r:
            continue
        t0 = time.perf_counter()
        path = rd.write_arm_variant(section["arm"], r, Path(arms_dir) / f"{section['arm']}_{r['name']}.yaml")
        ok = reach_cut_points(c, str(path), X, seed)["success"]
        out[r["name"]] = {"arm_file": path.name, "joint2_twist_deg": r["joint2_twist_deg"],
                          "n_cut_points": int(len(X)), "success_pct": 100 * float(ok.mean()),
                          "per_kind_pct": {k: 100 * float(ok[kinds == i].mean()) if (kinds == i).any() else None
                                           for i, k in enumerate(("trunk", "head", "cane"))},
                          "elbow_wall_clearance_m": elbow_wall_clearance(str(path)),
                          "runtime_s": time.perf_counter() - t0}
        log.info("reading %s: %.1f %% of %d cut-points reached", r["name"], out[r["name"]]["success_pct"], len(X))
    return out


def elbow_wall_clearance(arm_name: str, n: int = 2401) -> float:
    """Smallest distance [m] of the elbow (frame 3 origin) in front of the wall plane z0 = 0 over
    joint 2's range (joint 1 turns about z0 and does not change it; later joints do not move it)."""
    kin = kinematics(arm_name)
    lo, hi = kin.arm.joint_limits()
    Q = np.zeros((n, kin.n))
    Q[:, 1] = np.linspace(lo[1], hi[1], n)
    return float(kin.frames(Q)[:, 3, 2, 3].min())


def surrogate_check(section: Mapping[str, Any], seed: int, fit, table, n: int = 6) -> dict:
    """Direct quadrature against the closed forms at seeded random designs (relative errors)."""
    ev, gl, _ = grids(section, seed)
    lo, hi = section["optimisation"]["design_bounds_m"]
    P = rng_from(seed, "vine_prune", "surrogate_check").uniform(lo, hi, (n, 2))
    sur = ix.Surrogate(table)
    err_w, err_i = [], []
    for l2, l3 in P:
        g = ix.global_indices(ev, gl, (l2, l3))
        err_w.append(abs(ix.eq15(fit["a"], fit["b"], l2, l3) / g["w2_mean"] - 1))
        err_i.append(abs(sur("iso_volume", l2, l3) / g["iso_volume"] - 1))
    return {"n_designs": n, "max_rel_error_eq15": float(max(err_w)), "max_rel_error_isotropy": float(max(err_i))}


def eq15_maximiser(a: float, b: float, space: DesignSpace, n: int = 200001, c: float = 0.0) -> list[float]:
    """(l2, l3) [m] maximising Eq. 15 (with a cross term c l2^3 l3^3) on l2 + l3 = the upper reach bound."""
    s = space.reach_upper
    l2 = np.linspace(max(space.length_lower, s - space.length_upper), min(space.length_upper, s - space.length_lower), n)
    k = int(np.argmax(ix.eq15(a, b, l2, s - l2) + c * l2**3 * (s - l2)**3))
    return [float(l2[k]), float(s - l2[k])]
