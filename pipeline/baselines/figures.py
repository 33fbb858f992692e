"""Figures of study baselines: per task, reachability of each arm beside the paper's arm."""
from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from pipeline.core.plotting import STUDY_COLOURS, save  # noqa: E402

from .summary import PAPER_VALUES  # noqa: E402

PAPER_ARMS = {"tomato7", "apple6", "prubot7"}
COMMERCIAL = "#636363"


def _label(row: Mapping[str, Any]) -> str:
    return f"{row['arm']}\n{row['design']}"


def _bars(ax, rows: Sequence[Mapping[str, Any]], key: str, colour: str, ylabel: str, fmt: str = "%.1f",
          inside: bool = False) -> None:
    """Bars per arm row, values printed on top (or just inside the top, clear of a reference line)."""
    vals = [np.nan if r.get(key) is None else r[key] for r in rows]
    cols = [colour if r["arm"] in PAPER_ARMS else COMMERCIAL for r in rows]
    b = ax.bar(range(len(rows)), vals, color=cols)
    if inside:
        ax.bar_label(b, fmt=fmt, fontsize=7, padding=-11, color="w")
    else:
        ax.bar_label(b, fmt=fmt, fontsize=7)
    ax.set_xticks(range(len(rows)), [_label(r) for r in rows], fontsize=7)
    ax.set_ylabel(ylabel)
    ax.grid(axis="y", alpha=0.3)


# Peng et al. 2024, Table 4: picking reachability of the paper's optimum (tomato7) [%], the summary's value.
PAPER_TOMATO_REACH_PCT = PAPER_VALUES[("tomato_harvest", "tomato7", "paper optimum")]


def plot_tomato(result: Mapping[str, Any], path: str | Path) -> None:
    """Reachability [%] and sigma (Eq. 11) [deg] of tomato7 and the commercial arms, stacked with one
    shared row of arm labels; the paper's 92.88 % for its optimum as a dashed line."""
    rows, colour = result["rows"], STUDY_COLOURS["tomato_harvest"]
    fig, (a, b) = plt.subplots(2, 1, figsize=(6.5, 5.6), sharex=True, layout="constrained")
    _bars(a, rows, "reachability_pct", colour, "reachability [%]\n(tool Z at 60-120 deg to peduncle)",
          inside=True)
    a.axhline(PAPER_TOMATO_REACH_PCT, color="b", ls="--", lw=1,
              label=f"paper: {PAPER_TOMATO_REACH_PCT} % (tomato7 at its optimum, Table 4)")
    a.set_ylim(0, 112)
    a.legend(loc="upper right", fontsize=7, framealpha=0.9)
    _bars(b, rows, "sigma_deg", colour, "sigma = mean |90 deg - alpha|\n(Eq. 11) [deg]")
    b.set_ylim(0, 1.2 * max(r["sigma_deg"] for r in rows if r.get("sigma_deg") is not None))
    a.tick_params(labelbottom=False)
    fig.suptitle(f"tomato_harvest task: {result['n_poses']} picking poses\n"
                 f"({result['end_effector_mm']:g} mm end-effector on commercial flanges)", fontsize=9)
    save(fig, path)


def plot_apple(result: Mapping[str, Any], data: Mapping[str, Any], path: str | Path) -> None:
    """Reachable share [%] per arm and the apples (x, z) each arm reaches."""
    rows, colour = result["rows"], STUDY_COLOURS["apple_pick"]
    arms = list(data["reachable"])
    # a grid two wide at the printed width: the bars, then one scatter per arm
    ncol = 2
    nrow = (len(arms) + 2) // ncol
    fig, grid = plt.subplots(nrow, ncol, figsize=(6.7, min(3.0 * nrow + 0.6, 7.2)), squeeze=False, layout="constrained")
    axs = list(grid.ravel())
    for ax in axs[1 + len(arms):]:
        ax.set_visible(False)
    _bars(axs[0], rows, "reachability_pct", colour, "apples reachable (pick + pre-pick) [%]")
    axs[0].set_ylim(0, 105)
    P = data["apples"]
    for ax, arm in zip(axs[1:], arms):
        ok = data["reachable"][arm]
        ax.scatter(P[~ok, 0], P[~ok, 2], s=6, c="#bdbdbd", label="not reachable")
        ax.scatter(P[ok, 0], P[ok, 2], s=6, c=colour if arm in PAPER_ARMS else COMMERCIAL, label="reachable")
        ax.plot(data["base"][0], data["base"][2], "k^", ms=8, label="arm base")
        ax.set_xlabel("x along the row [m]")
        ax.set_ylabel("height above ground z [m]")
        ax.set_title(f"{arm}: {100 * ok.mean():.1f} % of {ok.size} apples", fontsize=9)
        ax.set_aspect("equal")
    handles, labels = axs[1].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=7, ncol=3, loc="outside lower center")  # the same three in every scatter
    save(fig, path)


def plot_vine(result: Mapping[str, Any], path: str | Path) -> None:
    """Cut-points reached [%] per arm and kind, and the arm-section isotropy."""
    rows, colour = result["rows"], STUDY_COLOURS["vine_prune"]
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    kinds = ["trunk_pct", "head_pct", "cane_pct", "reachability_pct"]
    w = 0.2
    for k, key in enumerate(kinds):
        vals = [r[key] if r[key] is not None else np.nan for r in rows]
        a.bar(np.arange(len(rows)) + (k - 1.5) * w, vals, w, label=key.removesuffix("_pct").replace("reachability", "all"),
              alpha=0.4 + 0.2 * k, color=colour)
    a.set_xticks(range(len(rows)), [_label(r) for r in rows], fontsize=7)
    a.set_ylabel("cut-points reached [%]")
    a.set_ylim(0, 105)
    a.legend(fontsize=7, ncol=4, loc="lower center")
    _bars(b, rows, "iso_volume", colour, "global isotropy of the arm section [-]", fmt="%.3f")
    fig.suptitle(f"vine_prune task: {result['n_cut_points']} cut-points "
                 f"({result['end_effector_mm']:g} mm shears on commercial flanges)")
    fig.tight_layout()
    save(fig, path)
