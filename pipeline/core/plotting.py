"""Figure helpers: one style for every figure, legible in the PDF report."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.text  # noqa: E402,F401  (Text artists for min_font_pt)
import numpy as np  # noqa: E402


# One colour per study, used by every figure of that study.
STUDY_COLOURS = {
    "arms": "#4d4d4d",
    "ik": "#7b3294",
    "tomato_harvest": "#d7301f",
    "tomato_prune": "#238b45",
    "apple_pick": "#2171b5",
    "vine_prune": "#8c510a",
    "fmu_check": "#e6550d",
}
DPI = 200

plt.rcParams.update({
    "figure.dpi": 100, "savefig.dpi": DPI, "font.size": 9, "axes.titlesize": 10,
    "axes.labelsize": 9, "legend.fontsize": 8, "axes.grid": True, "grid.alpha": 0.3,
})


# PNG text key holding the smallest font size of a saved figure [pt at its own size]; the
# report scales it by the printed width (pipeline.reporting.pdf.print_font_pt) to check legibility.
MIN_FONT_KEY = "agri:min_font_pt"


def min_font_pt(fig: plt.Figure) -> float:
    """Smallest font size of any visible, non-empty text of ``fig`` [pt]."""
    fig.canvas.draw()  # tick labels exist only after a draw
    sizes = [t.get_fontsize() for t in fig.findobj(matplotlib.text.Text)
             if t.get_visible() and t.get_text().strip() and _in_figure(t, fig)]
    return float(min(sizes)) if sizes else float(plt.rcParams["font.size"])


def _in_figure(t, fig: plt.Figure) -> bool:
    # Hidden tick labels beyond the axis limits are still Text objects; skip those outside.
    try:
        bb = t.get_window_extent()
    except (RuntimeError, ValueError):
        return True
    W, H = fig.bbox.width, fig.bbox.height
    return bb.x1 >= 0 and bb.y1 >= 0 and bb.x0 <= W and bb.y0 <= H


# Print size of the PDF report (pipeline/reporting/templates/report.css): text width and the
# largest figure height; figures are drawn at most this size so their fonts print as set.
PRINT_WIDTH_IN = 170.0 / 25.4
PRINT_HEIGHT_IN = 205.0 / 25.4
MIN_PRINT_FONT_PT = 7.0


def fit_for_print(fig: plt.Figure) -> None:
    """Make ``fig`` print legibly: no wider (tight box) than the report's text width and no
    taller than a page's figure height, fonts kept at their size (at least
    ``MIN_PRINT_FONT_PT``), so nothing shrinks below 7 pt on paper."""
    import warnings

    for t in fig.findobj(matplotlib.text.Text):
        if t.get_fontsize() < MIN_PRINT_FONT_PT:
            t.set_fontsize(MIN_PRINT_FONT_PT)
    for _ in range(6):
        fig.canvas.draw()
        box = fig.get_tightbbox(fig.canvas.get_renderer())
        pad = 2 * plt.rcParams["savefig.pad_inches"] + 0.08  # bbox_inches="tight" adds the pad
        k = min((PRINT_WIDTH_IN - pad) / box.width, (PRINT_HEIGHT_IN - pad) / box.height)
        if k >= 1.0:
            return
        w, h = fig.get_size_inches()
        fig.set_size_inches(w * k * 0.99, h * k * 0.99)
        if fig.get_layout_engine() is None:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                try:
                    fig.tight_layout()
                except (ValueError, RuntimeError):
                    pass


def save(fig: plt.Figure, path: str | Path) -> None:
    """Save a figure at the report's resolution and close it.

    The figure is first fitted to the printed page (:func:`fit_for_print`); PNGs carry
    their smallest font size (``MIN_FONT_KEY``) so the report checks legibility at print size.
    """
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fit_for_print(fig)
    meta = {MIN_FONT_KEY: f"{min_font_pt(fig):.2f}"} if str(path).lower().endswith(".png") else None
    fig.savefig(path, dpi=DPI, bbox_inches="tight", metadata=meta)
    plt.close(fig)


def set_equal_3d(ax, pts: np.ndarray) -> None:
    """Equal axis scaling for a 3-D axes around the points ``pts`` (k, 3)."""
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    c, r = (lo + hi) / 2, max(float((hi - lo).max()) / 2, 1e-3)
    ax.set_xlim(c[0] - r, c[0] + r); ax.set_ylim(c[1] - r, c[1] + r); ax.set_zlim(c[2] - r, c[2] + r)


def draw_arm(ax, frames: np.ndarray, colour: str, label: str, axis_len: float) -> None:
    """Draw the link chain of one posture (frames (k, 4, 4), metres) with its tool axes."""
    o = frames[:, :3, 3]
    ax.plot(o[:, 0], o[:, 1], o[:, 2], "-o", color=colour, lw=2, ms=3, label=label)
    T = frames[-1]
    for k, c in enumerate(("r", "g", "b")):
        tip = T[:3, 3] + axis_len * T[:3, k]
        ax.plot([T[0, 3], tip[0]], [T[1, 3], tip[1]], [T[2, 3], tip[2]], color=c, lw=1)
