"""Figures of study apple_pick (units on every axis; legible in the PDF report)."""
from __future__ import annotations

from itertools import product
from pathlib import Path

import numpy as np

from pipeline.core.plotting import STUDY_COLOURS, draw_arm, plt, save, set_equal_3d

from .analytic_ik import BRANCH_NAMES
from .workspace import AXES

C = STUDY_COLOURS["apple_pick"]


def _box_edges(ax, lo, hi, colour: str, label: str | None = None, two_d: tuple[int, int] | None = None) -> None:
    """Wireframe of the box [lo, hi] on a 3-D axes, or its rectangle on the 2-D plane ``two_d``."""
    lo, hi = np.asarray(lo), np.asarray(hi)
    if two_d:
        i, j = two_d
        ax.add_patch(plt.Rectangle((lo[i], lo[j]), hi[i] - lo[i], hi[j] - lo[j], fill=False, ec=colour, lw=1.5,
                                   label=label))
        return
    corners = np.array(list(product(*zip(lo, hi))))
    first = True
    for a, b in product(range(8), range(8)):
        if a < b and np.sum(corners[a] != corners[b]) == 1:
            ax.plot(*zip(corners[a], corners[b]), color=colour, lw=1, label=label if first else None)
            first = False


def plot_workspace(data, ext: dict, out: str | Path, paper_span: dict | None = None) -> None:
    """Fig. 5: Monte Carlo tool points in three 2-D views and in 3-D (base frame), colour = z on
    a colour bar; our extents (solid box) beside the paper's spans (dashed box of the published
    X, Y, Z spans, centred on ours: the paper gives spans, not positions)."""
    P = data.points
    zlim = (float(P[:, 2].min()), float(P[:, 2].max()))
    fig = plt.figure(figsize=(6.5, 6.6), layout="constrained")
    views = [(0, 1, "top view (x-y)"), (0, 2, "side view (x-z)"), (1, 2, "front view (y-z)")]
    lo = np.array([ext[a]["min"] for a in AXES]); hi = np.array([ext[a]["max"] for a in AXES])
    mid = (lo + hi) / 2
    sp = None if paper_span is None else np.array([paper_span[a] for a in AXES])
    allp = np.vstack([lo, hi] + ([] if sp is None else [mid - sp / 2, mid + sp / 2]))
    for k, (i, j, title) in enumerate(views):
        ax = fig.add_subplot(2, 2, k + 1)
        sc = ax.scatter(P[:, i], P[:, j], s=0.5, c=P[:, 2], cmap="viridis", vmin=zlim[0], vmax=zlim[1],
                        alpha=0.6, lw=0, rasterized=True)
        _box_edges(ax, lo, hi, "k", "our extents (min to max)", two_d=(i, j))
        if sp is not None:
            ax.add_patch(plt.Rectangle((mid[i] - sp[i] / 2, mid[j] - sp[j] / 2), sp[i], sp[j], fill=False,
                                       ec="#d7301f", ls="--", lw=1.5, label="paper's spans (centred on ours)"))
        pad = 0.05 * np.ptp(allp, axis=0)
        ax.set_xlim(allp[:, i].min() - pad[i], allp[:, i].max() + pad[i])
        ax.set_ylim(allp[:, j].min() - pad[j], allp[:, j].max() + pad[j])
        ax.set_xlabel(f"{AXES[i]} [m]"); ax.set_ylabel(f"{AXES[j]} [m]"); ax.set_aspect("equal")
        pij = "" if sp is None else f"\n(paper {sp[i]:.1f} x {sp[j]:.1f} m)"
        ax.set_title(f"{title}: {ext[AXES[i]]['span']:.2f} x {ext[AXES[j]]['span']:.2f} m{pij}", fontsize=8)
    h, lab = ax.get_legend_handles_labels()
    ax = fig.add_subplot(2, 2, 4, projection="3d")
    ax.scatter(P[:, 0], P[:, 1], P[:, 2], s=0.3, c=P[:, 2], cmap="viridis", vmin=zlim[0], vmax=zlim[1], alpha=0.4,
               rasterized=True)
    set_equal_3d(ax, P)
    ax.set_xlabel("x [m]"); ax.set_ylabel("y [m]"); ax.set_zlabel("z [m]")
    for a in (ax.xaxis, ax.yaxis, ax.zaxis):
        a.set_major_locator(plt.MaxNLocator(3))  # few ticks: no colliding labels at print size
    ax.set_title("3-D view", fontsize=8)
    fig.colorbar(sc, ax=fig.axes, label="colour: tool point height z [m]", location="bottom", shrink=0.55,
                 aspect=40, pad=0.01)
    fig.legend(h, lab, loc="outside lower center", ncol=2, fontsize=7, frameon=False)
    fig.suptitle(f"apple6 reachable workspace, Monte Carlo ({len(P):,} samples drawn), base frame", fontsize=9)
    save(fig, out)


def plot_extents(rows: list[dict], paper: dict, out: str | Path) -> None:
    """Workspace spans per hypothesis beside the paper's, as a table and bars."""
    fig, (ax, axt) = plt.subplots(2, 1, figsize=(9, 6.5), gridspec_kw={"height_ratios": [2, 1.2]})
    w = 0.8 / (len(rows) + 1)
    x = np.arange(3)
    ax.bar(x, [paper[a] for a in AXES], w, color="k", label="paper (Guo et al. 2023, Fig. 5)")
    for k, r in enumerate(rows):
        ax.bar(x + (k + 1) * w, [r[f"{a}_span_m"] for a in AXES], w, label=r["hypothesis"],
               color=plt.cm.Blues(0.35 + 0.6 * k / max(len(rows) - 1, 1)))
    ax.set_xticks(x + w * len(rows) / 2, [f"{a.upper()} span" for a in AXES]); ax.set_ylabel("span [m]")
    ax.set_ylim(0, 1.45 * max(max(paper.values()), *(r[f"{a}_span_m"] for r in rows for a in AXES)))
    ax.legend(fontsize=7, loc="upper center", ncol=2); ax.set_title("Workspace extents: ours under each reading vs the paper")
    axt.axis("off")
    cells = [["paper", *(f"{paper[a]:.2f}" for a in AXES), ""]]
    cells += [[r["hypothesis"], *(f"{r[f'{a}_span_m']:.3f}" for a in AXES), f"{100 * r['max_abs_rel_diff']:.1f} %"]
              for r in rows]
    t = axt.table(cellText=cells, colLabels=["reading", "X [m]", "Y [m]", "Z [m]", "max |rel. diff|"], loc="center",
                  colWidths=[0.44, 0.12, 0.12, 0.12, 0.16], cellLoc="center")
    t.auto_set_font_size(False); t.set_fontsize(8); t.scale(1, 1.3)
    save(fig, out)


def plot_dexterous(data, res: dict, base_height: float, out: str | Path) -> None:
    """Fig. 6: dexterous cells (world frame) with the orchard target volume and the crown."""
    lift = np.array([0.0, 0.0, base_height])
    dex = data.grid[data.counts >= data.k] + lift
    fig = plt.figure(figsize=(6.7, 7.2))  # one above the other at the printed width
    gs = fig.add_gridspec(2, 1, height_ratios=[1.3, 1.0], hspace=0.75)  # the 3-D labels need room
    ax = fig.add_subplot(gs[0, 0], projection="3d")
    ax.scatter(dex[:, 0], dex[:, 1], dex[:, 2], s=2, color=C, alpha=0.5, label="dexterous cells")
    _box_edges(ax, data.target_lo + lift, data.target_hi + lift, "#d7301f", "orchard target volume")
    _box_edges(ax, data.canopy_lo + lift, data.canopy_hi + lift, "#238b45", "crown (one sample)")
    ax.scatter([0], [0], [base_height], marker="^", s=40, color="k", label="arm base")
    set_equal_3d(ax, np.vstack([dex, data.target_lo + lift, data.target_hi + lift]) if len(dex) else
                 np.vstack([data.target_lo, data.target_hi]) + lift)
    ax.set_xlabel("x along row [m]"); ax.set_ylabel("y across row [m]"); ax.set_zlabel("height [m]")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.3, 1.0))  # right of the z label
    d = res["dexterous"]
    ax.set_title(f"dexterous volume {d['volume_m3']:.3f} m$^3$\n(>= {d['min_directions']} of {d['n_directions']} directions)")
    ax2 = fig.add_subplot(gs[1, 0])
    y_mid = (data.target_lo[1] + data.target_hi[1]) / 2
    ys = np.unique(data.grid[:, 1])
    y0 = ys[np.argmin(np.abs(ys - y_mid))]
    sl = np.isclose(data.grid[:, 1], y0)
    g = data.grid[sl]
    sc = ax2.scatter(g[:, 0], g[:, 2] + base_height, c=data.counts[sl], cmap="Blues", s=12, marker="s",
                     vmin=0, vmax=d["n_directions"])
    fig.colorbar(sc, ax=ax2, label="reachable approach directions [-]")
    _box_edges(ax2, data.target_lo + lift, data.target_hi + lift, "#d7301f", "orchard target volume", two_d=(0, 2))
    ax2.set_xlabel("x along row [m]"); ax2.set_ylabel("height above ground [m]"); ax2.set_aspect("equal")
    ax2.set_title(f"slice y = {y0:.2f} m (mid fruit depth)\ntarget volume "
                  f"{100 * d['target_fraction_dexterous']:.1f} % dexterous")
    ax2.legend(fontsize=7, loc="lower left")
    save(fig, out)


def plot_ik_branches(arm_kin, ex: dict, out: str | Path) -> None:
    """The arm in every closed-form branch of one pose; admissible branches solid."""
    kin = arm_kin
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    pts = []
    for b in np.flatnonzero(ex["exists"]):
        F = kin.frames(ex["S"][b])
        pts.append(F[:, :3, 3])
        colour = C if ex["ok"][b] else "#bdbdbd"
        draw_arm(ax, F, colour, f"{BRANCH_NAMES[b]}{'' if ex['ok'][b] else ' (out of range)'}", 0.05)
    set_equal_3d(ax, np.vstack(pts))
    ax.set_xlabel("x [m]"); ax.set_ylabel("y [m]"); ax.set_zlabel("z [m]")
    ax.set_title(f"closed-form IK of one pose: {int(ex['exists'].sum())} branches, {int(ex['ok'].sum())} within ranges")
    ax.legend(fontsize=6, loc="upper left")
    save(fig, out)


def plot_ik_check(res: dict, out: str | Path) -> None:
    """Branch-count histograms and numeric-vs-analytic distances."""
    fig, axs = plt.subplots(2, 1, figsize=(6.7, 6.4), layout="constrained")
    rt = res["round_trip"]
    k = np.arange(9)
    axs[0].bar(k - 0.2, rt["existing_branches_histogram"], 0.4, label="branches that exist", color="#9ecae1")
    axs[0].bar(k + 0.2, rt["admissible_branches_histogram"], 0.4, label="within Table 2 ranges", color=C)
    axs[0].set_xlabel("closed-form solutions per pose [-]"); axs[0].set_ylabel("poses [-]"); axs[0].legend()
    axs[0].set_title(f"{rt['n_poses']} random reachable poses; max FK error {rt['max_position_error_m']:.1e} m",
                     fontsize=9)
    nm = res["numeric"]
    d = np.maximum(np.asarray(nm["distances_rad"]), 1e-16)
    axs[1].hist(np.log10(d), bins=30, color=C)
    axs[1].axvline(np.log10(nm["match_tolerance_rad"]), color="k", ls="--", label="match tolerance")
    axs[1].set_xlabel("log10 distance numeric IK to nearest admissible branch [rad]"); axs[1].set_ylabel("targets [-]")
    axs[1].set_title(f"numeric IK: {nm['n_matching_branch']}/{nm['n_success']} successes match a branch", fontsize=9)
    axs[1].legend()
    save(fig, out)


def _qplots(axs, df, events: list[dict] | None = None, segments: list[dict] | None = None,
            legend_below: bool = False) -> None:
    from pipeline.toolkit.trajectory import joint_arrays

    t, q, qd, qdd = joint_arrays(df)
    for ax, arr, lab in zip(axs, (q, qd, qdd), ("q [rad]", "qd [rad/s]", "qdd [rad/s$^2$]")):
        for j in range(arr.shape[1]):
            ax.plot(t, arr[:, j], label=f"joint {j + 1}")
        ax.set_ylabel(lab)
        for s in segments or []:
            ax.axvline(s["t1"], color="0.7", lw=0.6)
        for e in events or []:
            ax.axvline(e["t"], color="#d7301f", lw=1, ls="--")
    axs[-1].set_xlabel("t [s]")
    if legend_below:  # under the last plot: above the first one sits the figure's own drawing
        axs[-1].legend(ncol=6, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.45))
    else:
        axs[0].legend(ncol=6, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, 1.35))


def plot_segment(df, entry: dict, out: str | Path) -> None:
    """Fig. 8: q, qd and qdd of one quintic segment."""
    fig, axs = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    _qplots(axs, df)
    fig.suptitle(f"one jtraj segment {entry['segments'][0]['from']} -> {entry['segments'][0]['to']}", y=1.0)
    save(fig, out)


def _scene3d(ax, scene, kin, via_q: list, P: np.ndarray) -> None:
    base = scene.orchard.base_offset
    _box_edges(ax, scene.canopy.lo, scene.canopy.hi, "#238b45", "crown")
    ax.plot(P[:, 0], P[:, 1], P[:, 2], color="0.3", lw=1, label="tool path")
    n = len(via_q)
    for k, (label, q) in enumerate(via_q):
        F = kin.frames(q)
        F[:, :3, 3] += base
        if n > 4:   # many poses: the legend names the first and the last, the shade gives the order
            label = (f"arm at {label} (first of {n}, light)" if k == 0 else f"arm at {label} (last, dark)"
                     if k == n - 1 else "_nolegend_")
        draw_arm(ax, F, plt.cm.Blues(0.4 + 0.6 * k / max(n - 1, 1)), label, 0.05)
    set_equal_3d(ax, np.vstack([P, scene.canopy.lo, scene.canopy.hi, base[None, :]]))
    ax.set_xlabel("x along row [m]"); ax.set_ylabel("y across row [m]"); ax.set_zlabel("height [m]")


def plot_sequence(df, entry: dict, scene, kin, P: np.ndarray, apples, out: str | Path, title: str,
                  draw_labels: tuple[str, ...] | None = None) -> None:
    """Fig. 9 style: joint curves beside the arm drawn at key via points in the orchard scene."""
    # the scene on top, the joint curves below it, at the printed width
    fig = plt.figure(figsize=(6.7, 7.2))
    gs = fig.add_gridspec(4, 1, height_ratios=[2.2, 1, 1, 1], hspace=0.35)
    axs = [fig.add_subplot(gs[k + 1, 0]) for k in range(3)]
    _qplots(axs, df, entry["events"], entry["segments"], legend_below=True)
    ax = fig.add_subplot(gs[0, 0], projection="3d")
    vias = [(v["label"], np.asarray(v["q"])) for v in entry["via_points"]]
    if draw_labels is not None:
        vias = [v for v in vias if v[0] in draw_labels]
    _scene3d(ax, scene, kin, vias, P)
    A = np.array([a.position for a in apples])
    ax.scatter(A[:, 0], A[:, 1], A[:, 2], color="#d7301f", s=30, label="apples")
    ax.legend(fontsize=7, loc="upper left")
    fig.suptitle(title, fontsize=9)
    save(fig, out)


def plot_checks(per: dict, limits: dict, motion: dict, out: str | Path) -> None:
    """Peak joint speed and acceleration against the limits; keep-out depth over time."""
    fig, axs = plt.subplots(3, 1, figsize=(6.7, 7.2), layout="constrained")  # stacked at the printed width
    j = np.arange(1, 7)
    w = 0.8 / len(per)
    for k, (name, p) in enumerate(per.items()):
        axs[0].bar(j + k * w, p["qd_peak_rad_s"], w, label=name)
        axs[1].bar(j + k * w, p["qdd_peak_rad_s2"], w, label=name)
    for ax, key in ((axs[0], "max_joint_speed_rad_s"), (axs[1], "max_joint_accel_rad_s2")):
        ax.hlines(limits[key], j - 0.1, j + 0.9, color="k", label="limit")
        ax.set_xticks(j + 0.4, [str(k) for k in j])
    axs[0].set_ylabel("peak |qd| [rad/s]"); axs[1].set_ylabel("peak |qdd| [rad/s$^2$]")
    for ax in axs[:2]:
        ax.set_xlabel("joint [-]"); ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    m = motion["orchard"]
    axs[2].plot(m["t"], -m["depth"], color=C, lw=1, label="distance outside keep-out box")
    axs[2].fill_between(m["t"], 0, 1, where=m["transfer"], transform=axs[2].get_xaxis_transform(),
                        color="0.9", label="transfer segments (Pr <-> H)")
    axs[2].axhline(0, color="#d7301f", lw=1)
    axs[2].set_xlabel("t [s]"); axs[2].set_ylabel("tool clearance to\nkeep-out box [m]\n(< 0 inside)")
    axs[2].set_title("orchard sequence"); axs[2].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    save(fig, out)
