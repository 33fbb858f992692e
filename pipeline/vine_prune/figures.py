"""Figures of the vine_prune study (every axis labelled with units)."""
from __future__ import annotations

from typing import Mapping

import matplotlib.pyplot as plt
import numpy as np

from pipeline.core.plotting import STUDY_COLOURS, save

from . import indices as ix

C = STUDY_COLOURS["vine_prune"]


def plot_indices(result: Mapping, table: Mapping[str, np.ndarray], path) -> None:
    """Eq. 15 surface (ours vs printed a, b) and Eq. 16: global isotropy against l3/l2."""
    fit, paper = result["eq15_fit"], result["paper"]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(6.7, 4.6), layout="constrained")
    l3 = np.linspace(0.1, 1.3, 200)
    for l2, ls in ((0.4, ":"), (0.7, "-"), (1.0, "--")):
        a1.plot(l3, ix.eq15(fit["a"], fit["b"], l2, l3), ls, color=C, label=f"ours, l2 = {l2} m")
        a1.plot(l3, ix.eq15(paper["a"], paper["b"], l2, l3), ls, color="grey", label=f"paper Eq. 15, l2 = {l2} m")
    pts = np.array(fit["points"])
    a1.plot(pts[:, 1], pts[:, 2], "k.", ms=4, label="quadrature points of the fit")
    a1.set_yscale("log"); a1.set_xlabel("l3 [m]"); a1.set_ylabel("w'_T,Global [m^6]")
    a1.set_title(f"Eq. 15: a = {fit['a']:.4f} (paper {paper['a']:.4f}),\nb = {fit['b']:.4f} (paper {paper['b']:.4f})",
                 fontsize=8)
    a1.legend(fontsize=7, ncol=1, loc="upper center", bbox_to_anchor=(0.5, -0.18))  # below: the curves fill the axes
    r = table["ratio"]
    a2.plot(r, table["iso_volume"], color=C, label="volume-weighted (Eq. 12-14)")
    a2.plot(r, table["iso_uniform"], color=C, ls="--", label="joint-box mean")
    chk = result["eq16_check"]
    a2.plot([chk["ratio"]] * len(chk["scales"]), chk["iso_volume"], "ko", mfc="none",
            label=f"l2 scaled by {chk['scales']}")
    a2.set_xscale("log"); a2.set_xlabel("l3 / l2 [-]"); a2.set_ylabel("Delta'_T,Global [-]")
    a2.set_title("Eq. 16: global isotropy\ndepends on l3/l2 only", fontsize=8)
    a2.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.18))
    save(fig, path)


def plot_feasible(data: Mapping, result: Mapping, path, path_zoom, n_plot: int) -> None:
    """Fig. 5 (feasible objective space) and Fig. 6 (its Pareto section) with the NSGA-II front."""
    F = data["feasible_F"]
    idx = np.random.default_rng(0).permutation(len(F))[:n_plot]  # display subsample only
    for out, zoom in ((path, False), (path_zoom, True)):
        fig, ax = plt.subplots(figsize=(6.4, 5.0), layout="constrained")
        ax.scatter(F[idx, 0], F[idx, 1], s=1, color="#bdbdbd", rasterized=True,
                   label=f"{len(F):,} feasible random (l2, l3) ({len(idx):,} drawn)")
        ax.scatter(data["front_F"][:, 0], data["front_F"][:, 1], s=8, color=C, label="NSGA-II Pareto front")
        if zoom:
            f = data["front_F"]
            pad = 0.15 * np.ptp(f, axis=0) + 1e-4
            ax.set_xlim(f[:, 0].min() - pad[0], f[:, 0].max() + pad[0])
            ax.set_ylim(f[:, 1].min() - pad[1], f[:, 1].max() + pad[1])
        ax.set_xlabel("Objective 1 = exp(-w'_T,Global) [-]"); ax.set_ylabel("Objective 2 = -Delta'_T,Global [-]")
        ax.set_title("Fig. 6: section with the Pareto front" if zoom else "Fig. 5: design feasible space")
        fig.legend(loc="outside lower center", markerscale=3, ncol=2, fontsize=8)  # below: the cloud fills the axes
        save(fig, out)


def plot_front(data: Mapping, result: Mapping, path) -> None:
    """Fig. 7: the Pareto front in objective and design space, extremes beside the paper's."""
    X, F = data["front_X"], data["front_F"]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(6.7, 5.2), layout="constrained")
    a1.scatter(F[:, 0], F[:, 1], s=10, color=C)
    a1.set_xlabel("Objective 1 = exp(-w'_T,Global) [-]"); a1.set_ylabel("Objective 2 = -Delta'_T,Global [-]")
    a1.set_title(f"Fig. 7: Pareto front ({len(X)} feasible non-dominated of {result['n_population']})")
    a2.scatter(X[:, 0], X[:, 1], s=10, color=C, label="front (ours)")
    for (name, r), mk in zip(result.get("readings", {}).items(), "xd+v"):
        RX = np.asarray(r["front_X"]).reshape(-1, 2)
        a2.scatter(RX[:, 0], RX[:, 1], s=8, marker=mk, alpha=0.6, label=f"front, reading {name}")
    e = result["extremes"]
    for k, m in (("point1", "s"), ("point2", "^")):
        a2.plot(*e[k], m, color="k", ms=8, mfc="none", label=f"ours {k}: ({e[k][0]:.3f}, {e[k][1]:.3f}) m")
        pp = result[f"paper_{k}_m"]
        a2.plot(*pp, m, color="red", ms=8, label=f"paper {k}: ({pp[0]:.4f}, {pp[1]:.4f}) m")
    s = np.linspace(0.1, 1.3, 2)
    ds = result["design_space"]
    for v in (ds["reach_lower_m"], ds["reach_upper_m"]):
        a2.plot(s, v - s, "k:", lw=0.8)
    d = result["chosen_design"]
    tol = result["near_tolerance_m"]
    a2.add_patch(plt.Rectangle((d["l2_m"] - tol, d["l3_m"] - tol), 2 * tol, 2 * tol, fill=False, ec="b",
                               label=f"within {tol} m of (0.7, 0.7): {result['n_near_design']} members"))
    a2.set_xlim(0.45, 0.95); a2.set_ylim(0.45, 0.95)
    a2.set_xlabel("l2 [m]"); a2.set_ylabel("l3 [m]"); a2.set_title("front in design space (dotted: Eq. 19)")
    a2.legend(fontsize=7, loc="upper right", bbox_to_anchor=(1.0, -0.15), ncol=1)  # below both: many markers
    save(fig, path)


def _vine_segments(A: float, B: float, lean_deg: float) -> list[tuple[np.ndarray, str, float, str]]:
    """The vine model of Section 4 as 3-D segments (2, 3) [m] with colour, width and label."""
    seg = [(np.array([[0, 0, 0], [0, 0, A]]), "#543005", 2.5, "trunk"),
           (np.array([[-B, 0, A], [B, 0, A]]), "k", 1.0, "wire 1")]
    for s in (-1, 1):
        t = np.radians(s * lean_deg)
        seg.append((np.array([[0, 0, A], [B * np.sin(t), 0, A + B * np.cos(t)]]), "#1b7837", 1.2,
                    "kept canes (max lean)" if s < 0 else None))
    return seg


def plot_workspace(data: Mapping, result: Mapping, section: Mapping, path, n_plot: int) -> None:
    """Fig. 9-10: Monte Carlo workspace of Prubot around the vine model with the cut-points,
    as two true 2-D projections (side view y-z along the row, front view x-z of the trellis).
    The cloud is drawn light and first; the cut-points on top, the failed ones prominent."""
    X = data["workspace"][:n_plot]
    P, ok = data["cut_points"], np.asarray(data["success"], bool)
    ts = section["task_space"]
    b = data["T_base"][:3, 3]
    n_ok, n_fail = int(ok.sum()), int((~ok).sum())
    fig, axes = plt.subplots(1, 2, figsize=(6.5, 4.0), sharey=True, layout="constrained")
    views = ((1, 2, "side view (y-z, looking along the row; Fig. 9)", "y, across the row [m]"),
             (0, 2, "front view (x-z, the trellis plane)", "x, along the row [m]"))
    pts = np.vstack([X, P, b[None]])
    for ax, (i, j, title, xlabel) in zip(axes, views):
        ax.scatter(X[:, i], X[:, j], s=1.5, color=C, alpha=0.2, lw=0, rasterized=True, zorder=1,
                   label=f"workspace, tool points ({len(X):,} of {result['n_workspace']:,} drawn)")
        for seg, colour, lw, label in _vine_segments(ts["A_m"], ts["B_m"], section["evaluation"]["cane_lean_deg"]):
            ax.plot(seg[:, i], seg[:, j], color=colour, lw=lw, zorder=2, label=label, solid_capstyle="round")
        ax.scatter(P[ok, i], P[ok, j], s=7, color="#1a9850", edgecolor="k", lw=0.2, zorder=3,
                   label=f"cut-point reached ({n_ok})")
        ax.scatter(P[~ok, i], P[~ok, j], s=45, color="#d7191c", marker="X", edgecolor="k", lw=0.5, zorder=5,
                   label=f"cut-point failed ({n_fail})")
        ax.plot(b[i], b[j], "s", color="k", mfc="none", mew=1.5, ms=7, zorder=2.5, label="arm base on the platform wall")
        ax.set_xlim(pts[:, i].min() - 0.1, pts[:, i].max() + 0.1)
        ax.set_ylim(pts[:, 2].min() - 0.1, pts[:, 2].max() + 0.1)
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel(xlabel); ax.set_title(title, fontsize=8)
    axes[0].set_ylabel("z, height above the ground [m]")
    h, l = axes[0].get_legend_handles_labels()
    leg = fig.legend(h, l, loc="outside lower center", ncol=2, fontsize=7, markerscale=1.5, frameon=False)
    for lh in leg.legend_handles[:1]:
        lh.set_alpha(0.6); lh.set_sizes([15])
    fig.suptitle(f"Prubot workspace around the vine: {result['success_pct']:.1f} % of "
                 f"{result['n_cut_points']} cut-points reached", fontsize=9)
    save(fig, path)


def plot_planning(table: list, rows: list, result: Mapping, path) -> None:
    """Figs. 14-16: Test 1 and Test 2 success per planner beside the paper's; Test 2 validity checks
    (the ranking's effort measure) and native planner wall time per query."""
    rk = result["ranking"]
    order = rk["order"]
    t = {r["planner"]: r for r in table}
    names = [f"{n} #{rk['rank'][n]}" for n in order]
    x = np.arange(len(order))
    fig, axes = plt.subplots(2, 2, figsize=(6.6, 7.0))  # one column of the printed page
    axes = axes.ravel()
    for ax, key, title in ((axes[0], "test1", "Fig. 14: Test 1 (consecutive cuts)"),
                           (axes[1], "test2", "Fig. 15: Test 2 (start outside)")):
        ours = [t[n][f"{key}_success_pct"] for n in order]
        paper = [np.nan if t[n][f"paper_{key}_success_pct"] is None else t[n][f"paper_{key}_success_pct"] for n in order]
        ax.bar(x - 0.2, ours, 0.4, color=C, label=f"ours (OMPL {result['ompl_version']}, C++)")
        ax.bar(x + 0.2, paper, 0.4, color="grey", label="paper (text)")
        ax.set_xticks(x, names, rotation=90, ha="center", fontsize=7); ax.set_ylim(0, 105)
        ax.set_ylabel("success rate [%]"); ax.set_title(title, fontsize=8); ax.legend(fontsize=7, loc="lower left")
    term = result["termination"]
    for ax, key, label, title in (
            (axes[2], "checks", "validity checks per query [-]", f"Test 2 effort (budget {term['max_checks']:,})"),
            (axes[3], "wall_time_s", "phase-1 planner time [s]", "Fig. 16: Test 2 planner time")):
        data = [[q[key] for q in rows if q["planner"] == n and q["test"] == 2] for n in order]
        ax.boxplot(data, positions=x, widths=0.5)
        ax.set_xticks(x, names, rotation=90, ha="center", fontsize=7); ax.set_yscale("log")
        ax.set_ylabel(label); ax.set_title(title, fontsize=8)
    axes[3].axhline(5, color="grey", ls="--", lw=0.8)
    axes[3].axhline(15, color="grey", ls=":", lw=0.8)
    axes[3].text(x[-1], 5, "paper: LazyRRT <= 5 s", fontsize=7, ha="right", va="bottom")
    axes[3].text(x[-1], 15, "paper: KPIECE >= 15 s", fontsize=7, ha="right", va="bottom")
    fig.suptitle(f"Planners ranked (#) by success, then validity checks\nours: best {rk['best']}, worst {rk['worst']}; "
                 f"paper: best {result['paper']['best']}, worst {result['paper']['worst']}", fontsize=9)
    fig.tight_layout()
    save(fig, path)
