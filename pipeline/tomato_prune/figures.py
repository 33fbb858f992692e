"""Figures of the tomato_prune study (units on every axis)."""
from __future__ import annotations

from typing import Any, Mapping

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import BoundaryNorm, ListedColormap

from casadi_models.kinematics import kinematics
from pipeline.core.plotting import STUDY_COLOURS, draw_arm, save, set_equal_3d

from .reachability import ReachMap

C = STUDY_COLOURS["tomato_prune"]


def plot_task_space(task: Mapping[str, np.ndarray], arm: str, q: np.ndarray, p: np.ndarray, out: str) -> None:
    """Cut points in the base frame with the arm at one optimal posture; the direction set."""
    P, l = task["points"], task["directions"]
    fig = plt.figure(figsize=(10, 4.5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    ax.scatter(P[:, 0], P[:, 1], P[:, 2], s=3, color=C, alpha=0.5, label=f"{len(P)} cut points")
    frames = kinematics(arm).frames(q[None], p)[0]
    draw_arm(ax, frames, "k", "optimal posture (one form)", 0.08)
    D = frames[-1][:3, 3]
    ax.set_xlabel("x across row [m]"); ax.set_ylabel("y along row [m]"); ax.set_zlabel("z above base [m]")
    set_equal_3d(ax, np.vstack([P, frames[:, :3, 3], D + 0.1]))
    ax.legend(loc="upper left")
    ax.set_title("target pruning space (arm base frame)")
    ax2 = fig.add_subplot(1, 2, 2, projection="3d")
    ax2.quiver(0, 0, 0, l[:, 0], l[:, 1], l[:, 2], length=1.0, color=C, lw=0.6, arrow_length_ratio=0.05)
    ax2.set_xlabel("l_x [-]"); ax2.set_ylabel("l_y [-]"); ax2.set_zlabel("l_z [-]")
    ax2.set_xlim(-1, 1); ax2.set_ylim(-1, 1); ax2.set_zlim(0, 1)
    ax2.set_title(f"{len(l)} fixed branch directions")
    save(fig, out)


def plot_posture(arrays: Mapping[str, np.ndarray], result: Mapping[str, Any], band_deg: tuple[float, float],
                 out: str) -> None:
    """Distribution of alpha at the paper's design; the paper's solver against ours."""
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 3.8))
    alpha = arrays["alpha"][np.isfinite(arrays["alpha"])]
    a1.hist(alpha, bins=90, range=(0, 180), color=C)
    for b in band_deg:
        a1.axvline(b, color="k", ls="--", lw=1)
    a1.set_xlabel("alpha between tool z axis and branch [deg]"); a1.set_ylabel("branch forms [-]")
    a1.set_title(f"posture-optimal IK, {100 * result['reachable_share']:.2f} % in band")
    b = result["baseline"]
    a2.scatter(b["beta_ours_deg"], b["beta_paper_deg"], s=8, color=C)
    a2.plot([0, 90], [0, 90], "k-", lw=0.8)
    a2.axhline(90 - (90 - band_deg[0]), color="k", ls="--", lw=0.8)
    a2.set_xlabel("line angle beta, batched grid + golden section [deg]")
    a2.set_ylabel("beta, paper's penalty + golden + Powell [deg]")
    a2.set_title(f"{b['n_forms']} forms, speed-up x{b['speedup']:.0f}")
    save(fig, out)


def plot_sweeps(rm: ReachMap, opt: Mapping[str, Any], paper: Mapping[str, float], out: str) -> None:
    """Fig. 6 (d4max varied at d1max = 953.149 mm) and Fig. 7 (d1max varied at d4max = 632.320 mm)."""
    fig, (a6, a7) = plt.subplots(1, 2, figsize=(6.7, 3.8), layout="constrained")
    j = int(np.searchsorted(rm.d1, paper["d1max_mm"] * 1e-3 + 1e-12, side="right")) - 1
    a6.plot(rm.d4 * 1e3, 100 * rm.v[j], color=C, label="v (exact)")
    a6.plot(rm.d4 * 1e3, 100 * rm.v_cum[j], color=C, ls=":", label="v_cum (optimal posture at bounds)")
    a6.axhline(paper["v_pct"], color="k", ls="--", lw=1, label=f"paper plateau {paper['v_pct']} %")
    a6.axvline(paper["d4max_mm"], color="grey", lw=1)
    a6.set_xlabel(f"d4max [mm]\n(d1max = {paper['d1max_mm']} mm)"); a6.set_ylabel("reachability v [%]")
    a6.set_title("Fig. 6"); a6.legend(loc="upper center", bbox_to_anchor=(0.5, -0.32), fontsize=7)
    k = int(np.searchsorted(rm.d4, paper["d4max_mm"] * 1e-3 + 1e-12, side="right")) - 1
    a7.plot(rm.d1 * 1e3, 100 * rm.v_d4_fixed, color=C, label="v (exact)")
    a7.plot(rm.d1 * 1e3, 100 * rm.v_cum[:, k], color=C, ls=":", label="v_cum")
    a7.axhline(paper["fig7_plateau_pct"], color="k", ls="--", lw=1, label=f"paper plateau {paper['fig7_plateau_pct']} %")
    a7.axvspan(paper["fig7_plateau_from_mm"], paper["fig7_plateau_to_mm"], color="grey", alpha=0.2)
    a7.set_xlabel(f"d1max [mm]\n(d4max = {paper['d4max_mm']} mm)"); a7.set_ylabel("reachability v [%]")
    a7.set_title("Fig. 7"); a7.legend(loc="upper center", bbox_to_anchor=(0.5, -0.32), fontsize=7)
    save(fig, out)


def plot_direction_map(reach: np.ndarray, opening: np.ndarray, azimuth: np.ndarray, out: str) -> None:
    """Fig. 8: share of cut points reached, per branch direction, at the paper's design."""
    go, ga = np.unique(opening), np.unique(azimuth)
    grid = reach.reshape(go.size, ga.size)
    fig, ax = plt.subplots(figsize=(8, 3.6))
    im = ax.pcolormesh(np.degrees(ga), 90 - np.degrees(go), 100 * grid, shading="nearest", cmap="Greens",
                       vmin=0, vmax=100)
    fig.colorbar(im, ax=ax, label="cut points reached [%]")
    ax.set_xlabel("branch yaw (azimuth, 0 = away from the arm) [deg]")
    ax.set_ylabel("branch pitch above horizontal [deg]")
    ax.set_title("reachability per branch direction (Fig. 8)")
    save(fig, out)


def plot_optimisation(rm: ReachMap, opt: Mapping[str, Any], paper: Mapping[str, float], out: str) -> None:
    """The map v(d1max, d4max) (filled contours read on the colour bar) with the front that keeps
    the target and both designs; the legend sits below the axes so it hides no data."""
    fig, ax = plt.subplots(figsize=(6.5, 5.0), layout="constrained")
    V = 100 * rm.v.T
    top = float(np.nanmax(V))
    levels = np.unique(np.r_[[L for L in (0, 20, 40, 60, 80, 90, 95, 98) if L < top], top])
    if levels.size < 2:
        levels = np.array([0.0, max(top, 1e-6)])
    light = ListedColormap(plt.cm.YlOrBr(np.linspace(0.03, 0.55, 256)))  # light, so the front shows
    cf = ax.contourf(rm.d1 * 1e3, rm.d4 * 1e3, V, levels=levels, cmap=light,
                     norm=BoundaryNorm(levels, light.N))  # one distinct shade per band
    ax.contour(rm.d1 * 1e3, rm.d4 * 1e3, V, levels=levels, colors="#525252", linewidths=0.5)
    cb = fig.colorbar(cf, ax=ax, label="reachability v [%]", pad=0.02)
    cb.set_ticks(levels, labels=[f"{L:.1f}" if L == top else f"{L:.0f}" for L in levels])
    ax.plot(np.array(opt["front_d1_m"]) * 1e3, np.array(opt["front_d4_m"]) * 1e3, color=C, lw=2,
            label=f"front: smallest d4max keeping v >= {100 * opt['v_target']:.2f} %")
    d1, d4 = opt["design_m"]
    ax.plot(d1 * 1e3, d4 * 1e3, "o", color=C, mec="w", mew=1, ms=9,
            label=f"ours: d1max {d1 * 1e3:.0f} mm, d4max {d4 * 1e3:.0f} mm")
    ax.plot(paper["d1max_mm"], paper["d4max_mm"], "*", color="k", mec="w", mew=0.8, ms=13,
            label=f"paper: d1max {paper['d1max_mm']} mm, d4max {paper['d4max_mm']} mm")
    ax.set_xlabel("d1max, slide travel [mm]"); ax.set_ylabel("d4max, telescope extension [mm]")
    ax.set_title("reachability v(d1max, d4max) over the design bounds", fontsize=9)
    fig.legend(loc="outside lower center", ncol=1, fontsize=7, frameon=False)
    save(fig, out)


def plot_casadi(arrays: Mapping[str, np.ndarray], result: Mapping[str, Any], opt: Mapping[str, Any],
                paper: Mapping[str, float], out: str, max_points: int = 20000) -> None:
    """Issue 15: the posture NLP against the closed form; the minimax designs beside the paper's."""
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6.7, 6.4), layout="constrained")  # stacked at the printed width
    bc, bn = arrays["beta_closed_form"], arrays["beta_nlp"]
    step = max(1, len(bc) // max_points)
    a1.scatter(bc[::step], bn[::step], s=3, color=C, alpha=0.4)
    a1.plot([0, 90], [0, 90], "k-", lw=0.8)
    a = result["agreement"]
    a1.set_xlabel("line angle beta, closed form (slide grid + golden) [deg]")
    solver = {"sqp": "batched SQP", "ipopt": "IPOPT"}[a.get("method", "ipopt")]
    a1.set_ylabel(f"beta, CasADi NLP ({solver}, arm file FK) [deg]")
    a1.set_title(f"{a['n_forms']} forms: same verdict {100 * a['same_verdict']:.2f} %, "
                 f"{a['forms_per_s_nlp']:.0f} forms/s", fontsize=9)
    m = result["minimax"]
    mk = {"paper_design": "s", "search_bounds": "^"}
    for key, lab in (("paper_design", "forms reached at the paper's design"),
                     ("search_bounds", "forms reached at the search bounds")):
        c, e = np.array(m[key]["casadi_m"]) * 1e3, np.array(m[key]["closed_form_m"]) * 1e3
        a2.plot(*c, mk[key], color=C, ms=8, label=f"CasADi minimax, {lab}")
        a2.plot(*e, mk[key], mfc="none", color="k", ms=10, label=f"closed-form brute force, {lab}")
        if "local_from_optimal_postures_m" in m[key]:
            lo_ = np.array(m[key]["local_from_optimal_postures_m"]) * 1e3
            a2.plot(*lo_, mk[key], color="grey", ms=6, label=f"CasADi minimax from the optimal postures (local), {lab}")
    fx = np.array(m["fixed_postures"]["casadi_m"]) * 1e3
    a2.plot(*fx, "x", color=C, ms=8, label="CasADi LP, postures fixed (paper's procedure)")
    d = np.array(opt["design_m"]) * 1e3
    a2.plot(*d, "o", color="grey", ms=8, label=f"map design (loss {opt['loss_pct']} pp)")
    a2.plot(paper["d1max_mm"], paper["d4max_mm"], "k*", ms=11, label="paper")
    a2.set_xlabel("d1max, slide travel [mm]"); a2.set_ylabel("d4max, telescope extension [mm]")
    a2.set_title(f"minimax over {m['n_forms']} seeded forms", fontsize=9)
    a2.legend(fontsize=7, loc="upper left", bbox_to_anchor=(0.0, -0.25), ncol=1)  # below the x label: nine markers
    save(fig, out)


def plot_sensitivity(rows: list[Mapping[str, Any]], paper: Mapping[str, float], out: str) -> None:
    """Issue 13 item 5: v at the paper's design and the designed lengths under each reading."""
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(6.7, 0.22 * len(rows) + 2.4), layout="constrained")
    y = np.arange(len(rows))[::-1]
    names = [r["reading"] for r in rows]
    a1.barh(y, [100 * r["v_paper_design"] for r in rows], color=C, alpha=0.7, label="exact map (closed form)")
    a1.plot([100 * r["v_paper_solver_subsample"] for r in rows], y, "kx", label="paper's solver (subsample)")
    a1.axvline(paper["v_pct"], color="k", ls="--", lw=1, label=f"paper {paper['v_pct']} %")
    a1.set_yticks(y, names, fontsize=7)
    a1.set_xlabel("reachability v at the\npaper's design [%]"); a1.set_xlim(0, 100)
    a1.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.25 if len(rows) < 8 else -0.12), ncol=1)
    # the designed lengths on the same rows as the bars: no point labels to read (close designs
    # of a scatter plot need labels that sit on each other), the paper's lengths as lines
    d1 = np.array([1e3 * r["design_d1max_m"] for r in rows], float)
    d4 = np.array([1e3 * r["design_d4max_m"] for r in rows], float)
    a2.plot(d1, y, "o", color=C, ms=5, label="d1max, slide travel")
    a2.plot(d4, y, "s", color="#6a51a3", ms=5, label="d4max, telescope extension")
    a2.axvline(paper["d1max_mm"], color=C, ls="--", lw=1, label=f"paper d1max {paper['d1max_mm']:g} mm")
    a2.axvline(paper["d4max_mm"], color="#6a51a3", ls=":", lw=1.2, label=f"paper d4max {paper['d4max_mm']:g} mm")
    for yy in y[~(np.isfinite(d1) & np.isfinite(d4))]:
        a2.text(0.02, yy, "no design (reaches nothing)", transform=a2.get_yaxis_transform(), fontsize=7, va="center")
    a2.set_yticks(y, [""] * len(y))
    a2.set_ylim(a1.get_ylim())
    a2.set_xlabel("designed length [mm]")
    a2.set_title("designed lengths per reading", fontsize=9)
    a2.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.25 if len(rows) < 8 else -0.12), ncol=1)
    save(fig, out)
