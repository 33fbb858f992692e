"""The steps of study tomato_harvest, one function per rule: task space, optimisation,
design comparison, validation (Section 3). Each returns JSON-ready results plus tables."""
from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np
import pandas as pd

from casadi_models import kinematics, load_arm
from pipeline.toolkit.sampling import rng_from

from .optimisation import OptimisationResult, choose, run_nsga2
from .reachability import DesignEval, arm_length_mm, evaluate_design, evaluate_designs, evaluate_discrete, picking_angle_deg
from .settings import DESIGN_NAMES, REGIONS, Settings, settings
from .sigma import sigma_readings
from .task_space import (candidate_mask, classify, grid_points, ideal_rotation, poses, sample_bunch,
                         sample_task_space, stem_vector, uniform_directions)

log = logging.getLogger("pipeline.tomato_harvest")
STUDY = "tomato_harvest"


def ik_seed(seed: int) -> int:
    """The IK restart seed of the study: the same for every design (common random numbers)."""
    return int(rng_from(seed, STUDY, "ik").integers(2**31))


def design_mm(d: np.ndarray) -> dict[str, float]:
    return {k: round(float(v) * 1e3, 6) for k, v in zip(DESIGN_NAMES, d)}


def design_row(d: np.ndarray, ev: DesignEval, regions: np.ndarray | None = None) -> dict[str, Any]:
    """sigma [deg], L [mm], reachability and solved share of one evaluated design."""
    row = {**design_mm(d), "L_mm": arm_length_mm(d), "sigma_deg": ev.sigma_deg, "reachability": ev.reachability,
           "solved_any_angle": float(np.mean(ev.solved))}
    if regions is not None:
        row["reachability_by_region"] = {REGIONS[r - 1]: float(np.mean(ev.reachable[regions == r]))
                                         for r in range(1, 5) if np.any(regions == r)}
    return row


# --------------------------------------------------------------------------- task space
def task_space_study(section: Mapping[str, Any], seed: int) -> tuple[pd.DataFrame, dict]:
    """The picking-pose table and its geometry checks."""
    t0 = time.perf_counter()
    ts = settings(section).task
    table = sample_task_space(ts, rng_from(seed, STUDY, "task_space"))
    T = poses(table)
    A, O = table[["A_x", "A_y", "A_z"]].to_numpy(), table[["O_x", "O_y", "O_z"]].to_numpy()
    s, u = table[["s_x", "s_y", "s_z"]].to_numpy(), table[["u_x", "u_y", "u_z"]].to_numpy()
    det = np.linalg.det(T[:, :3, :3])
    result = {
        "n_models": ts.n_models, "n_poses": len(table), "crossing_points_redrawn": int(table.attrs["redraws"]),
        "poses_per_region": {REGIONS[r - 1]: int(np.sum(table.region == r)) for r in range(1, 5)},
        "det_R_range": [float(det.min()), float(det.max())],
        "stem_angle_to_x_deg_range": _range_of(np.degrees(np.arccos(np.clip(s[:, 0], -1, 1)))),
        "picking_distance_mm_range": _range_of(np.linalg.norm(O - A, axis=1) * 1e3),
        "alpha_ideal_deg_range": _ideal_alpha_range(T, u),
        "picking_points_in_workspace": bool(np.all((O >= ts.lo - 1e-12) & (O <= ts.hi + 1e-12))),
        "runtime_s": time.perf_counter() - t0,
    }
    return table, result


def _range_of(v: np.ndarray) -> list[float]:
    return [float(np.min(v)), float(np.max(v))]


def _ideal_alpha_range(T: np.ndarray, u: np.ndarray) -> list[float]:
    """Angle between the ideal tool Z axis and the peduncle [deg] (90 by Eq. 1)."""
    return _range_of(np.degrees(np.arccos(np.clip(np.einsum("ni,ni->n", T[:, :3, 2], u), -1, 1))))


# --------------------------------------------------------------------------- optimisation
def optimise_study(section: Mapping[str, Any], seed: int, table: pd.DataFrame,
                   threads: int = 0) -> tuple[OptimisationResult, dict]:
    """NSGA-II over (d1, d3, d5, d7) within the arm file's bounds (Eq. 14) and the chosen design."""
    t0 = time.perf_counter()
    st = settings(section)
    kin = kinematics(st.arm)
    T, s_ik = poses(table), ik_seed(seed)
    lower, upper = load_arm(st.arm).design_bounds

    cache: dict[tuple, float] = {}

    def prefetch(X: np.ndarray) -> None:  # a generation's designs share engine calls (same numbers)
        todo = [x for x in X if tuple(x) not in cache]
        for x, r in zip(todo, evaluate_designs(kin, T, todo, st.picking, s_ik, threads)):
            cache[tuple(x)] = r.sigma_deg

    def objectives(d: np.ndarray) -> tuple[float, float]:
        sigma = cache.pop(tuple(d), None)
        if sigma is None:
            sigma = evaluate_design(kin, T, d, st.picking, s_ik, threads).sigma_deg
        return sigma, arm_length_mm(d)

    res = run_nsga2(objectives, lower * 1e3, upper * 1e3, st.nsga2, int(rng_from(seed, STUDY, "nsga2").integers(2**31)),
                    prefetch=prefetch)
    k = choose(res.front, st.choice)
    chosen = res.front.loc[k, [f"{n}_mm" for n in DESIGN_NAMES]].to_numpy(float) * 1e-3
    result = {
        "chosen": {**design_mm(chosen), "sigma_deg": float(res.front.loc[k, "sigma_deg"]),
                   "L_mm": float(res.front.loc[k, "L_mm"])},
        "chosen_row": k, "rule": {"rule": st.choice.rule, "weight_L": st.choice.weight_L},
        "front_size": len(res.front), "n_evaluations": len(res.evaluated),
        "bounds_mm": {n: [float(lower[i] * 1e3), float(upper[i] * 1e3)] for i, n in enumerate(DESIGN_NAMES)},
        "nsga2": st.nsga2.__dict__, "runtime_s": time.perf_counter() - t0,
        # change of the best weighted objective in the last generation (the beta rule's measure)
        "last_change": _last_change(res.history),
    }
    result["reference_designs"] = {name: design_row(d, evaluate_design(kin, T, d, st.picking, s_ik, threads))
                                   for name, d in st.designs.items()}
    return res, result


def _last_change(history: pd.DataFrame) -> float | None:
    if "change" not in history or history["change"].dropna().empty:
        return None
    return float(history["change"].dropna().iloc[-1])


def chosen_design(optimum: Mapping[str, Any]) -> np.ndarray:
    """The chosen design (d1, d3, d5, d7) [m] of an optimum.json."""
    return np.array([optimum["chosen"][k] for k in DESIGN_NAMES]) * 1e-3


def designs(st: Settings, optimum: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """initial, paper_optimum and ours [m]."""
    return {**st.designs, "ours": chosen_design(optimum)}


# --------------------------------------------------------------------------- comparison
def compare_study(section: Mapping[str, Any], seed: int, table: pd.DataFrame, optimum: Mapping[str, Any],
                  threads: int = 0) -> dict:
    """Initial, paper and our design on the task poses: continuous (banded free angle) and
    discrete (Algorithm 1) search, per region; Eq. 15 from FK as a cross-check."""
    t0 = time.perf_counter()
    st = settings(section)
    kin = kinematics(st.arm)
    T, s_ik, reg = poses(table), ik_seed(seed), table.region.to_numpy()
    u = table[["u_x", "u_y", "u_z"]].to_numpy()
    out: dict[str, Any] = {}
    for name, d in designs(st, optimum).items():
        t1 = time.perf_counter()
        cont = evaluate_design(kin, T, d, st.picking, s_ik, threads)
        t2 = time.perf_counter()
        disc = evaluate_discrete(kin, T, d, st.picking, s_ik, threads=threads)
        t3 = time.perf_counter()
        phi = picking_angle_deg(kin, cont, d, u)
        ok = cont.solved
        out[name] = {"continuous": {**design_row(d, cont, reg), "runtime_s": t2 - t1,
                                    "sigma_readings": sigma_readings(cont.eps, st.picking.half_width)},
                     "discrete": {**design_row(d, disc, reg), "runtime_s": t3 - t2,
                                  "sigma_readings": sigma_readings(disc.eps, st.picking.half_width)},
                     "eq15_check_max_abs_diff_deg": float(np.max(np.abs(phi[ok] - (90.0 - np.degrees(cont.eps[ok])))))
                     if ok.any() else None}
        log.info("%s: continuous sigma %.3f deg reach %.4f (%.2f s); discrete sigma %.3f deg reach %.4f (%.2f s)",
                 name, cont.sigma_deg, cont.reachability, t2 - t1, disc.sigma_deg, disc.reachability, t3 - t2)
    return {"designs": out, "runtime_s": time.perf_counter() - t0}


# --------------------------------------------------------------------------- validation (Section 3)
def sweep_study(st: Settings, kin, T: np.ndarray, centre: np.ndarray, s_ik: int, threads: int = 0) -> pd.DataFrame:
    """Fig. 7: one length varied linearly, the other three held at ``centre`` [m]."""
    rows = []
    for i, name in enumerate(DESIGN_NAMES):
        for v in np.linspace(*st.validation.sweep[name], st.validation.sweep_points):
            d = centre.copy()
            d[i] = v
            ev = evaluate_design(kin, T, d, st.picking, s_ik, threads)
            rows.append({"variable": name, "value_mm": v * 1e3, "reachability": ev.reachability,
                         "sigma_deg": ev.sigma_deg})
        log.info("sweep of %s done (%d points)", name, st.validation.sweep_points)
    return pd.DataFrame(rows)


def sphere_points(st: Settings) -> np.ndarray:
    """Fig. 8's 12 points (positions not published; our choice): A_{4i+j}, x = -200, 0, 200 mm
    (i = 0, 1, 2) and the (y, z) corners j = 1 front-top, 2 rear-top, 3 front-bottom, 4 rear-bottom."""
    lo, hi = st.task.lo, st.task.hi
    yz = [(lo[1], hi[2]), (hi[1], hi[2]), (lo[1], lo[2]), (hi[1], lo[2])]
    xs = [lo[0], (lo[0] + hi[0]) / 2, hi[0]]
    return np.array([[x, y, z] for x in xs for (y, z) in yz])


@dataclass
class SphereData:
    """Per Fig. 8 point: peduncle directions, regions and reachability for one design."""

    points: np.ndarray
    stem: np.ndarray
    u: list[np.ndarray]
    region: list[np.ndarray]
    reachable: list[np.ndarray]


def sphere_study(st: Settings, kin, d: np.ndarray, seed: int, s_ik: int, threads: int = 0) -> tuple[pd.DataFrame, SphereData]:
    """Fig. 8: uniform peduncle vectors at 12 points (stem at ``sphere_stem_angle_deg`` in the row
    plane; only the stem-angle filter, since the points lie on the workspace faces)."""
    ts, v = st.task, st.validation
    s = stem_vector(v.sphere_stem_angle, np.pi / 2)
    P = sphere_points(st)
    rng = rng_from(seed, STUDY, "spheres")
    us, regs, Ts = [], [], []
    for A in P:
        u = uniform_directions(v.sphere_vectors, rng)
        u = u[candidate_mask(A, s, u, ts, in_box=False)]
        us.append(u), regs.append(classify(u, s)), Ts.append(_poses_at(A, s, u, ts.pick_offset))
    ev = evaluate_design(kin, np.concatenate(Ts), d, st.picking, s_ik, threads)
    splits = np.cumsum([len(u) for u in us])[:-1]
    reach = np.split(ev.reachable, splits)
    rows = []
    for k, (A, r, ok) in enumerate(zip(P, regs, reach)):
        row = {"point": f"A{k + 1}", "x_mm": A[0] * 1e3, "y_mm": A[1] * 1e3, "z_mm": A[2] * 1e3,
               "n_vectors": len(r), "reachability": float(ok.mean())}
        row.update({f"region_{REGIONS[g - 1].split()[0]}": float(ok[r == g].mean()) if np.any(r == g) else np.nan
                    for g in range(1, 5)})
        rows.append(row)
    return pd.DataFrame(rows), SphereData(P, s, us, regs, reach)


def traversal_study(st: Settings, kin, named: Mapping[str, np.ndarray], seed: int, s_ik: int,
                    threads: int = 0) -> pd.DataFrame:
    """Fig. 9 / Table 4: crossing points on a grid over the workspace, each with one bunch of
    ``region_counts`` peduncles (picking points may lie up to |AO| outside the box on its
    faces); reachability per grid point for each design."""
    ts = st.task
    G = grid_points(ts.lo, ts.hi, st.validation.traversal_step)
    rng = rng_from(seed, STUDY, "traversal")
    bunches = [sample_bunch(ts, rng, A=A, in_box=False) for A in G]
    T = np.concatenate([_poses_at(b.A, b.s, b.u, ts.pick_offset) for b in bunches])
    idx = np.repeat(np.arange(len(G)), [len(b.u) for b in bunches])
    table = pd.DataFrame({"x_mm": G[:, 0] * 1e3, "y_mm": G[:, 1] * 1e3, "z_mm": G[:, 2] * 1e3})
    for name, d in named.items():
        ev = evaluate_design(kin, T, d, st.picking, s_ik, threads)
        table[f"reachability_{name}"] = np.bincount(idx, ev.reachable) / np.bincount(idx)
        log.info("traversal %s: %d grid points, %d poses, reachability %.4f", name, len(G), len(T), ev.reachability)
    return table


def _poses_at(A: np.ndarray, s: np.ndarray, u: np.ndarray, offset: float) -> np.ndarray:
    """Ideal picking poses (N, 4, 4) [m] of peduncles ``u`` from crossing point ``A`` on stem ``s``."""
    T = np.tile(np.eye(4), (len(u), 1, 1))
    T[:, :3, :3], T[:, :3, 3] = ideal_rotation(s, u), A + offset * u
    return T


def validation_study(section: Mapping[str, Any], seed: int, table: pd.DataFrame, optimum: Mapping[str, Any],
                     threads: int = 0) -> tuple[dict, pd.DataFrame, pd.DataFrame, SphereData, pd.DataFrame]:
    """Sweeps (Fig. 7) about our design, Fig. 8 spheres and the Fig. 9 traversal."""
    t0 = time.perf_counter()
    st = settings(section)
    kin = kinematics(st.arm)
    T, s_ik = poses(table), ik_seed(seed)
    ours = chosen_design(optimum)
    sweeps = sweep_study(st, kin, T, ours, s_ik, threads)
    spheres, sdata = sphere_study(st, kin, ours, seed, s_ik, threads)
    trav = traversal_study(st, kin, designs(st, optimum), seed, s_ik, threads)
    peaks = {}
    for name, g in sweeps.groupby("variable", sort=False):
        best = g.loc[g.reachability.idxmax()]
        peaks[name] = {"best_value_mm": float(best.value_mm), "best_reachability": float(best.reachability),
                       "range_of_reachability": float(g.reachability.max() - g.reachability.min())}
    result = {
        "sweep_centre_mm": design_mm(ours), "sweep_peaks": peaks,
        "spheres": {"mean_reachability": float(spheres.reachability.mean()),
                    "by_region": {c: float(spheres[c].mean()) for c in spheres.columns if c.startswith("region_")},
                    "n_vectors_kept": int(spheres.n_vectors.sum())},
        "traversal": {"n_grid_points": len(trav), "n_poses": int(len(trav) * sum(st.task.region_counts)),
                      "reachability": {c.removeprefix("reachability_"): float(trav[c].mean())
                                       for c in trav.columns if c.startswith("reachability_")}},
        "runtime_s": time.perf_counter() - t0,
    }
    return result, sweeps, spheres, sdata, trav
