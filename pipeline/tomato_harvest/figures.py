"""Figures of study tomato_harvest (units on every axis; legible in the PDF report)."""
from __future__ import annotations

from pathlib import Path
from typing import Mapping

import numpy as np
import pandas as pd

from pipeline.core.plotting import FAIL, PASS, STUDY_COLOURS, plt, save

from .settings import DESIGN_NAMES, REGIONS, TaskSpace
from .summary import PAPER_SWEEP_PEAKS
from .task_space import candidate_mask, classify, uniform_directions

C = STUDY_COLOURS["tomato_harvest"]
REGION_COLOURS = ("#969696", "#f768a1", "#4292c6", "#ef3b2c")  # Fig. 6: gray, pink, blue, light red
PAPER_OPT = {"d1": 122.3, "d3": 363.3, "d5": 600.0, "d7": 287.0, "sigma_deg": 6.275}


def plot_bunch(table: pd.DataFrame, ts: TaskSpace, seed_rng: np.random.Generator, out: str | Path) -> None:
    """Fig. 6: one bunch (candidate endpoints by region, the selected peduncles, picking points,
    ideal tool frames) and all picking points of the table in the workspace."""
    b = table[table.model == 0]
    A, s = b[["A_x", "A_y", "A_z"]].to_numpy()[0], b[["s_x", "s_y", "s_z"]].to_numpy()[0]
    u_all = uniform_directions(ts.n_endpoints, seed_rng)
    u_all = u_all[candidate_mask(A, s, u_all, ts)]
    reg = classify(u_all, s)
    mm = 1e3
    # one above the other at the printed width: side by side, the 3-D view and its legend crowd
    fig = plt.figure(figsize=(6.7, 7.2))
    ax = fig.add_subplot(2, 1, 1, projection="3d")
    r_end = ts.pick_offset + ts.peduncle_len
    for g in range(1, 5):
        P = (A + r_end * u_all[reg == g]) * mm
        ax.scatter(*P.T, s=3, color=REGION_COLOURS[g - 1], alpha=0.35, label=f"candidates {REGIONS[g - 1]}")
    ax.quiver(*(A * mm), *(s * ts.stem_len * mm), color="r", lw=2, arrow_length_ratio=0.15, label="main stem AB")
    U = b[["u_x", "u_y", "u_z"]].to_numpy()
    O = b[["O_x", "O_y", "O_z"]].to_numpy() * mm
    ax.quiver(*np.repeat(A[None] * mm, len(U), 0).T, *(U * r_end * mm).T, color="g", lw=1, arrow_length_ratio=0.12,
              label="selected peduncles")
    ax.scatter(*O.T, color="gold", s=25, edgecolor="k", label="picking points O")
    Z = b[["R13", "R23", "R33"]].to_numpy()
    ax.quiver(*O.T, *(Z * 8).T, color="b", lw=0.8, arrow_length_ratio=0.2, label="ideal tool Z (8 mm)")
    ax.scatter(*(A * mm), color="r", s=40)
    ax.set_xlabel("x [mm]"); ax.set_ylabel("y [mm]"); ax.set_zlabel("z [mm]")
    ax.set_title(f"bunch 1: stem {b.stem_angle_deg.iloc[0]:.1f} deg to +X, {len(U)} peduncles")
    ax.legend(fontsize=7, loc="upper left")
    ax = fig.add_subplot(2, 1, 2)
    for g in range(1, 5):
        t = table[table.region == g]
        ax.scatter(t.O_x * mm, t.O_z * mm, s=5, color=REGION_COLOURS[g - 1], label=f"{REGIONS[g - 1]} ({len(t)})")
    ax.add_patch(plt.Rectangle((ts.lo[0] * mm, ts.lo[2] * mm), (ts.hi[0] - ts.lo[0]) * mm, (ts.hi[2] - ts.lo[2]) * mm,
                               fill=False, ec="k", lw=1, label="workspace"))
    ax.set_xlabel("x [mm]"); ax.set_ylabel("z [mm] (base frame)")
    ax.set_title(f"all {len(table)} picking points ({table.model.nunique()} bunches), side view;\n"
                 "z + 653 mm = height above the ground")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    fig.subplots_adjust(hspace=0.3)
    save(fig, out)


def _designs(optimum: Mapping) -> list[tuple[float, float, dict, str]]:
    """(L [mm], sigma [deg], marker style, label) of the chosen, the paper's and the initial design."""
    ch, ref = optimum["chosen"], optimum["reference_designs"]
    return [
        (ch["L_mm"], ch["sigma_deg"], dict(marker="*", color="gold", mec="k", ms=15, zorder=6), "chosen (ours)"),
        (ref["paper_optimum"]["L_mm"], ref["paper_optimum"]["sigma_deg"],
         dict(marker="s", color="b", mec="w", ms=8, zorder=5), "paper optimum, our model"),
        (sum(PAPER_OPT[k] for k in DESIGN_NAMES), PAPER_OPT["sigma_deg"],
         dict(marker="D", mfc="none", mec="b", mew=1.5, ms=9, zorder=5),
         f"paper optimum, published sigma {PAPER_OPT['sigma_deg']}"),
        (ref["initial"]["L_mm"], ref["initial"]["sigma_deg"], dict(marker="^", color="k", ms=8, zorder=5),
         "initial design (our model; d7 outside Eq. 14)"),
    ]


def plot_pareto(evaluated: pd.DataFrame, front: pd.DataFrame, history: pd.DataFrame, optimum: Mapping,
                out: str | Path) -> None:
    """Pareto front (sigma vs L) with the chosen, the paper's and the initial design, a zoom around
    the designs (they overlap at full scale) and the progress per generation."""
    from matplotlib.colors import ListedColormap

    fig, axd = plt.subplot_mosaic([["front", "zoom"], ["progress", "progress"]], figsize=(6.5, 6.4),
                                  layout="constrained", gridspec_kw={"height_ratios": [2.1, 1]})
    ax, axz, ax2 = axd["front"], axd["zoom"], axd["progress"]
    gens = plt.cm.viridis(np.linspace(0.0, 0.9, 256))  # every generation visible on white (no white end)
    cmap = ListedColormap(gens)
    designs = _designs(optimum)
    for a in (ax, axz):
        sc = a.scatter(evaluated.L_mm, evaluated.sigma_deg, s=7, c=evaluated.generation, cmap=cmap, alpha=0.75,
                       lw=0, label="evaluated designs (colour = generation)", zorder=2)
        a.plot(front.L_mm, front.sigma_deg, "o-", color=C, ms=3, lw=1.2, label=f"Pareto front ({len(front)})",
               zorder=3)
        for L, sg, style, label in designs:
            a.plot(L, sg, ls="none", label=label, **style)
        a.set_xlabel("L = d1 + d3 + d5 + d7 [mm] (Eq. 12)")
    ax.set_ylabel("sigma [deg] (Eq. 11)")
    ax.set_title("NSGA-II: sigma vs arm length", fontsize=8)
    # zoom window: the designs (and the front between them) with a margin
    pts = np.array([(L, sg) for L, sg, _, _ in designs])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = np.maximum(0.15 * (hi - lo), (15.0, 0.8))
    axz.set_xlim(lo[0] - pad[0], hi[0] + pad[0]); axz.set_ylim(lo[1] - pad[1], hi[1] + pad[1])
    axz.set_ylabel("sigma [deg]")
    axz.set_title("zoom around the designs", fontsize=8)
    ax.indicate_inset_zoom(axz, edgecolor="k", alpha=0.6)
    cb = fig.colorbar(sc, ax=[ax, axz], label="generation [-]", pad=0.02, shrink=0.9)
    cb.locator = plt.MaxNLocator(integer=True); cb.update_ticks()
    ax2.plot(history.generation, history.best_sigma_deg, "o-", color=C, ms=3, label="best sigma on the front")
    ax2.set_xlabel("generation [-]"); ax2.set_ylabel("best sigma [deg]", color=C)
    ax2.xaxis.set_major_locator(plt.MaxNLocator(integer=True))
    ax3 = ax2.twinx()
    ax3.plot(history.generation, history.front_size, "s--", color="k", ms=3, label="front size")
    ax3.set_ylabel("front size [designs]"); ax3.grid(False)
    ax2.set_title("progress per generation (solid: best sigma, dashed: front size)", fontsize=8)
    h, lab = ax.get_legend_handles_labels()
    h[0] = plt.Line2D([], [], ls="none", marker="o", ms=4, color=gens[128], alpha=0.75)  # a visible swatch
    fig.legend(h, lab, loc="outside lower center", ncol=2, fontsize=7, frameon=False)
    save(fig, out)


def plot_comparison(compare: Mapping, validation: Mapping, out: str | Path) -> None:
    """Reachability and sigma of the initial, paper and our design (continuous vs discrete search)."""
    names = ["initial", "paper_optimum", "ours"]
    D = compare["designs"]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 4.5))
    x, w = np.arange(3), 0.25
    a1.bar(x - w, [100 * D[n]["continuous"]["reachability"] for n in names], w, color=C, label="task poses, continuous")
    a1.bar(x, [100 * D[n]["discrete"]["reachability"] for n in names], w, color="#fc9272", label="task poses, discrete (Alg. 1)")
    a1.bar(x + w, [100 * validation["traversal"]["reachability"][n] for n in names], w, color="#636363",
           label="workspace traversal")
    a1.axhline(92.88, color="b", ls="--", label="paper: 92.88 % (Table 4, optimum)")
    a1.set_xticks(x, ["initial", "paper optimum", "ours"]); a1.set_ylabel("picking reachability [%] (Eq. 15)")
    a1.set_ylim(0, 105); a1.legend(fontsize=7, loc="lower right"); a1.set_title("reachability, 60-120 deg band")
    a2.bar(x - w / 2, [D[n]["continuous"]["sigma_deg"] for n in names], w, color=C, label="continuous")
    a2.bar(x + w / 2, [D[n]["discrete"]["sigma_deg"] for n in names], w, color="#fc9272", label="discrete (Alg. 1)")
    a2.axhline(6.275, color="b", ls="--", label="paper: sigma = 6.275 (optimum)")
    a2.set_xticks(x, ["initial", "paper optimum", "ours"]); a2.set_ylabel("sigma [deg] (Eq. 11)")
    a2.legend(fontsize=7); a2.set_title("picking-angle objective")
    save(fig, out)




def plot_sweeps(sweeps: pd.DataFrame, centre_mm: Mapping, out: str | Path) -> None:
    """Fig. 7: reachability with one length varied, the others at our design; the paper's sweep
    peak and, where it differs (d5), the paper's optimum, both from ``PAPER_SWEEP_PEAKS``."""
    fig, axes = plt.subplots(2, 2, figsize=(6.5, 5.6), layout="constrained")
    for ax, name in zip(axes.flat, DESIGN_NAMES):
        g = sweeps[sweeps.variable == name]
        ax.plot(g.value_mm, 100 * g.reachability, "o-", color=C, ms=3, label="ours")
        ax.axvline(centre_mm[name], color=C, ls=":", label="our chosen design")
        pk = PAPER_SWEEP_PEAKS[name]
        ax.plot(pk.peak_mm, pk.peak_pct, "D", color="b", ms=6, label="paper's sweep peak (Fig. 7 text)")
        title = f"{name}: paper's peak {pk.peak_pct} % at {pk.peak_mm:g} mm"
        if (pk.optimum_mm, pk.optimum_pct) != (pk.peak_mm, pk.peak_pct):
            ax.plot(pk.optimum_mm, pk.optimum_pct, "o", mfc="none", mec="b", mew=1.5, ms=8,
                    label="paper's optimum (Eq. 14 bound), where it differs")
            ax.axvline(pk.optimum_mm, color="b", ls="--", lw=0.8)
            title += f";\noptimum {pk.optimum_pct} % at the {pk.optimum_mm:g} mm bound"
        ax.set_title(f"{title}\n(ours at {centre_mm[name]:.1f} mm)", fontsize=8)
        ax.set_xlabel(f"{name} [mm]"); ax.set_ylabel("picking reachability [%]")
    handles = {}
    for ax in axes.flat:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(lab, h)
    fig.legend(handles.values(), handles.keys(), loc="outside lower center", ncol=2, fontsize=7, frameon=False)
    fig.suptitle("Single-parameter sweeps (Fig. 7): other three lengths at our chosen design", fontsize=9)
    save(fig, out)


def plot_spheres(spheres: pd.DataFrame, sdata, out: str | Path) -> None:
    """Fig. 8: reachable/unreachable peduncle directions at the worst point, and a table per point."""
    k = int(spheres.reachability.idxmin())
    fig = plt.figure(figsize=(12, 5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    u, ok = sdata.u[k], sdata.reachable[k]
    ax.scatter(*u[ok].T, s=3, color=PASS, label=f"reachable ({ok.sum()})")
    ax.scatter(*u[~ok].T, s=3, color=FAIL, label=f"inaccessible ({(~ok).sum()})")
    ax.quiver(0, 0, 0, *(1.3 * sdata.stem), color="r", lw=2, label="main stem")
    ax.set_xlabel("x [-]"); ax.set_ylabel("y [-]"); ax.set_zlabel("z [-]")
    ax.set_title(f"{spheres.point[k]} at ({spheres.x_mm[k]:.0f}, {spheres.y_mm[k]:.0f}, {spheres.z_mm[k]:.0f}) mm: "
                 f"{100 * spheres.reachability[k]:.1f} %")
    ax.legend(fontsize=7)
    ax = fig.add_subplot(1, 2, 2)
    cols = ["reachability"] + [c for c in spheres.columns if c.startswith("region_")]
    M = 100 * spheres[cols].to_numpy(float)
    im = ax.imshow(M, cmap="viridis", vmin=0, vmax=100, aspect="auto")
    for (i, j), v in np.ndenumerate(M):
        ax.text(j, i, "-" if np.isnan(v) else f"{v:.0f}", ha="center", va="center", fontsize=7,
                color="white" if np.isnan(v) or v < 55 else "black")  # legible on viridis
    ax.set_xticks(range(len(cols)), ["all"] + [c.removeprefix("region_") for c in cols[1:]])
    ax.set_yticks(range(len(spheres)), [f"{p} ({x:.0f},{y:.0f},{z:.0f})" for p, x, y, z in
                                        zip(spheres.point, spheres.x_mm, spheres.y_mm, spheres.z_mm)], fontsize=7)
    fig.colorbar(im, ax=ax, label="picking reachability [%]")
    ax.set_title("reachability per point [mm] and peduncle region"); ax.grid(False)
    fig.subplots_adjust(wspace=0.45)
    save(fig, out)


def plot_traversal(trav: pd.DataFrame, out: str | Path) -> None:
    """Fig. 9: reachability per grid point (our design) and its trends along x, y, z."""
    # the 3-D view on top, the three trends in a row below it, at the printed width
    fig = plt.figure(figsize=(6.7, 7.4))
    gs = fig.add_gridspec(2, 3, height_ratios=[1.6, 1.0], hspace=0.35, wspace=0.45)
    ax = fig.add_subplot(gs[0, :], projection="3d")
    sc = ax.scatter(trav.x_mm, trav.y_mm, trav.z_mm, c=100 * trav.reachability_ours, cmap="viridis", vmin=0, vmax=100, s=12)
    fig.colorbar(sc, ax=ax, label="reachability [%]\n(our design)", shrink=0.7, pad=0.12)
    ax.set_xlabel("x [mm]"); ax.set_ylabel("y [mm]"); ax.set_zlabel("z [mm]")
    ax.set_title(f"workspace traversal: {len(trav)} crossing points")
    for i, a in enumerate(("x", "y", "z")):
        axm = fig.add_subplot(gs[1, i])
        for c, colour in (("reachability_ours", C), ("reachability_paper_optimum", "b"), ("reachability_initial", "k")):
            g = trav.groupby(f"{a}_mm")[c].mean()
            axm.plot(g.index, 100 * g.values, "o-", ms=3, color=colour, label=c.removeprefix("reachability_"))
        axm.set_xlabel(f"{a} [mm]"); axm.set_ylabel(f"mean over {a} = const [%]" if i == 0 else "")
        axm.set_ylim(-5, 105)
    handles, labels = axm.get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=7, bbox_to_anchor=(0.5, -0.02))
    save(fig, out)
