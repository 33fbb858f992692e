"""Figure helpers: one style for every figure, legible in the PDF report."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.text  # noqa: E402,F401  (Text artists for min_font_pt)
import numpy as np  # noqa: E402


# One colour per study, used by every figure of that study. None of them is the failure
# colour (FAIL): a study's own colour never reads as "this failed".
STUDY_COLOURS = {
    "arms": "#4d4d4d",
    "ik": "#7b3294",
    "tomato_harvest": "#cc79a7",
    "tomato_prune": "#238b45",
    "apple_pick": "#2171b5",
    "vine_prune": "#8c510a",
    "fmu_check": "#e69f00",
}
# Pass and fail (Okabe-Ito: told apart with every colour-vision deficiency): a failed
# trajectory, a violated limit, a "differs" verdict are drawn in FAIL, never in a study colour.
PASS = "#009e73"
FAIL = "#d55e00"
# Colour-blind-safe colour maps (viridis family) for continuous values; never red/green.
SEQUENTIAL_CMAP = "viridis"
DIVERGING_CMAP = "PuOr"
DPI = 200

plt.rcParams.update({
    "figure.dpi": 100, "savefig.dpi": DPI, "font.size": 9, "axes.titlesize": 10,
    "axes.labelsize": 9, "legend.fontsize": 8, "axes.grid": True, "grid.alpha": 0.3,
})


# PNG text key holding the smallest font size of a saved figure [pt at its own size]; the
# report scales it by the printed width (pipeline.reporting.pdf.print_font_pt) to check legibility.
MIN_FONT_KEY = "agri:min_font_pt"


def _draw(fig: plt.Figure) -> None:
    """Draw ``fig`` if anything changed since its last draw (matplotlib's ``stale`` flag, set by
    every change of an artist, a size or a layout). The checks below each need a drawn figure,
    most often the one just drawn: a save drew a figure 10-16 times, now 4-8. A figure without
    a layout engine saves the same pixels; a constrained layout, which settles a little further
    with every draw, may move a panel by a pixel or two (5 of the smoke run's 125 figures)."""
    if fig.stale:
        fig.canvas.draw()


def min_font_pt(fig: plt.Figure) -> float:
    """Smallest font size of any visible, non-empty text of ``fig`` [pt]."""
    _draw(fig)  # tick labels exist only after a draw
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


def _wrap_titles(fig: plt.Figure) -> bool:
    """Titles (axes titles, the suptitle) wider than what they title, wrapped onto more lines:
    a long title cannot shrink with the figure, and would make it print smaller. True if any
    was wrapped."""
    import textwrap

    renderer = fig.canvas.get_renderer()
    items = [(ax.title, ax.get_window_extent(renderer).width) for ax in fig.axes if ax.get_title()]
    items += [(t, ax.get_window_extent(renderer).width) for ax in fig.axes
              for t in (ax._left_title, ax._right_title) if t.get_text()]
    if fig._suptitle is not None and fig._suptitle.get_text():
        items.append((fig._suptitle, fig.bbox.width))
    wrapped = False
    for t, room in items:
        width = t.get_window_extent(renderer).width
        text = t.get_text()
        if width <= 1.05 * room or room <= 0 or "$" in text:
            continue
        lines = text.split("\n")
        longest = max(len(ln) for ln in lines)
        chars = max(12, int(longest * room / width))
        new = "\n".join(textwrap.fill(ln, chars, break_on_hyphens=False) for ln in lines)
        if new != text:
            t.set_text(new)
            wrapped = True
    if wrapped:
        _draw(fig)
    return wrapped


def fit_for_print(fig: plt.Figure) -> None:
    """Make ``fig`` print legibly: no wider (tight box) than the report's text width and no
    taller than a page's figure height, fonts kept at their size (at least
    ``MIN_PRINT_FONT_PT``), so nothing shrinks below 7 pt on paper."""
    import warnings

    for t in fig.findobj(matplotlib.text.Text):
        if t.get_fontsize() < MIN_PRINT_FONT_PT:
            t.set_fontsize(MIN_PRINT_FONT_PT)
    for _ in range(6):
        _draw(fig)
        _wrap_titles(fig)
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


def save(fig: plt.Figure, path: str | Path, repair: bool = True) -> None:
    """Save a figure at the report's resolution and close it.

    The figure is first fitted to the printed page (:func:`fit_for_print`); PNGs carry
    their smallest font size (``MIN_FONT_KEY``) so the report checks legibility at print size,
    and their layout record (``LAYOUT_KEY``, :func:`layout_record`: overlapping texts, legends
    over data, data in a sliver of its axes) so the report check fails on a colliding figure.
    With ``repair`` (the default) :func:`repair_layout` first fixes what it can.
    """
    import json

    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fit_for_print(fig)
    if repair:
        repair_layout(fig)
        fit_for_print(fig)  # a legend the repair moved out of its axes widens the figure: fit it again
        repair_layout(fig)  # and the smaller figure may crowd its ticks again
    meta = None
    if str(path).lower().endswith(".png"):
        meta = {MIN_FONT_KEY: f"{min_font_pt(fig):.2f}", LAYOUT_KEY: json.dumps(layout_record(fig))}
    fig.savefig(path, dpi=DPI, bbox_inches="tight", metadata=meta)
    plt.close(fig)


# --- layout record: what the report check fails on ---------------------------------------

# PNG text key holding the layout record of a saved figure (JSON, see layout_record).
LAYOUT_KEY = "agri:layout"
OVERLAP_SHARE = 0.15      # two texts collide when they share this much of the smaller box
LEGEND_HIDES_SHARE = 0.02  # a legend covers data when it hides this share of an artist's points
FEW_POINTS = 30           # ... or any point of an artist with at most this many (markers of events)
SLIVER_SHARE = 0.3        # data spanning less than this of its axes in every direction: near-empty


def _label(t) -> str:
    txt = " ".join(t.get_text().split())
    return txt if len(txt) <= 40 else txt[:37] + "..."


def _text_boxes(fig: plt.Figure) -> list[tuple[str, tuple, object]]:
    """(label, group, bbox) of every visible text; a legend counts as one box."""
    from matplotlib.legend import Legend

    renderer = fig.canvas.get_renderer()
    legends = [lg for lg in fig.findobj(Legend) if lg.get_visible()]
    in_legend = {id(t) for lg in legends for t in lg.findobj(matplotlib.text.Text)}
    out = []
    for lg in legends:
        out.append((f"legend ({', '.join(_label(t) for t in lg.get_texts()[:3])})", ("legend", id(lg)),
                    lg.get_window_extent(renderer)))
    ticks, hidden = {}, set()
    for ax in fig.axes:
        for name in ("xaxis", "yaxis", "zaxis"):
            axis = getattr(ax, name, None)
            if axis is None:
                continue
            for tick in _drawn_ticks(axis):
                for t in (tick.label1, tick.label2):
                    ticks[id(t)] = (name, id(ax))
                    # a tick outside the view interval is not drawn, though its label is "visible"
                    if not tick.get_visible() or not _in_view(axis, tick.get_loc()):
                        hidden.add(id(t))
    for t in fig.findobj(matplotlib.text.Text):
        if id(t) in in_legend or id(t) in hidden or not t.get_visible() or not t.get_text().strip() \
                or not _in_figure(t, fig):
            continue
        try:
            bb = t.get_window_extent(renderer)
        except (RuntimeError, ValueError):
            continue
        if bb.width <= 0 or bb.height <= 0:
            continue
        out.append((_label(t), ticks.get(id(t), ("text", id(t))), bb))
    return out


def _overlap(a, b) -> float:
    w = min(a.x1, b.x1) - max(a.x0, b.x0)
    h = min(a.y1, b.y1) - max(a.y0, b.y0)
    if w <= 0 or h <= 0:
        return 0.0
    return w * h / max(min(a.width * a.height, b.width * b.height), 1e-9)


def text_overlaps(fig: plt.Figure) -> list[str]:
    """Pairs of texts (titles, labels, tick labels, annotations, legends) whose boxes overlap.

    Tick labels of one axis of a 3-D axes are not compared with each other (their projection
    crowds them by design); every other pair is.
    """
    boxes = _text_boxes(fig)
    three_d = {id(ax) for ax in fig.axes if ax.name == "3d"}
    out = []
    for i in range(len(boxes)):
        for j in range(i + 1, len(boxes)):
            (la, ga, a), (lb, gb, b) = boxes[i], boxes[j]
            if ga == gb and (ga[0] in ("text", "legend") or ga[1] in three_d):
                continue
            if _overlap(a, b) > OVERLAP_SHARE:
                out.append(f"'{la}' overlaps '{lb}'")
    return out


def _data_points(ax) -> list[tuple[str, np.ndarray]]:
    """(label, display coordinates (n, 2)) of the lines and scatters plotted in data coordinates."""
    from matplotlib.collections import PathCollection
    from matplotlib.lines import Line2D

    out = []
    for a in ax.get_children():
        if not a.get_visible():
            continue
        if isinstance(a, Line2D) and a.get_transform() == ax.transData:
            xy = np.asarray(a.get_xydata(), dtype=float)
            if xy.size:
                out.append((a.get_label(), ax.transData.transform(xy)))
        elif isinstance(a, PathCollection) and a.get_offset_transform() == ax.transData:
            xy = np.asarray(a.get_offsets(), dtype=float)
            if xy.size:
                out.append((a.get_label(), ax.transData.transform(xy)))
    return [(lab, xy[np.isfinite(xy).all(axis=1)]) for lab, xy in out]


def legends_over_data(fig: plt.Figure) -> list[str]:
    """Legends inside a 2-D axes that hide its data: at least ``LEGEND_HIDES_SHARE`` of an
    artist's points inside the axes, or any point of an artist with few points."""
    renderer = fig.canvas.get_renderer()
    out = []
    for ax in fig.axes:
        lg = ax.get_legend()
        if lg is None or not lg.get_visible() or ax.name == "3d":
            continue
        box, frame = lg.get_window_extent(renderer), ax.get_window_extent(renderer)
        for label, xy in _data_points(ax):
            inside = ((xy[:, 0] >= frame.x0) & (xy[:, 0] <= frame.x1) & (xy[:, 1] >= frame.y0) & (xy[:, 1] <= frame.y1))
            pts = xy[inside]
            if not len(pts):
                continue
            hidden = ((pts[:, 0] > box.x0) & (pts[:, 0] < box.x1) & (pts[:, 1] > box.y0) & (pts[:, 1] < box.y1)).sum()
            if hidden and (len(pts) <= FEW_POINTS or hidden >= LEGEND_HIDES_SHARE * len(pts)):
                out.append(f"legend of '{ax.get_title() or ax.get_ylabel()}' hides {hidden} of {len(pts)} points "
                           f"of '{label}'")
    return out


def near_empty_axes(fig: plt.Figure) -> list[str]:
    """Axes whose data span less than ``SLIVER_SHARE`` of the axes in every direction (a
    cloud of targets in a corner of a box far too large for it). Axes with images, meshes or
    patches of their own are not judged."""
    from matplotlib.collections import PathCollection
    from matplotlib.lines import Line2D

    out = []
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        if ax.images or any(not isinstance(c, (PathCollection, Line2D)) for c in ax.collections):
            continue
        if ax.name == "3d":
            spans = _spans_3d(ax)
        else:
            pts = [xy for _, xy in _data_points(ax)]
            if not pts or sum(len(p) for p in pts) < 3:  # one or two points have no spread to judge
                continue
            xy = np.vstack(pts)
            frame = ax.get_window_extent()
            spans = [(np.ptp(xy[:, 0]) / frame.width) if frame.width else 1.0,
                     (np.ptp(xy[:, 1]) / frame.height) if frame.height else 1.0]
        if spans and max(spans) < SLIVER_SHARE:
            out.append(f"axes '{ax.get_title() or ax.get_xlabel()}': data span "
                       + " x ".join(f"{100 * s:.0f} %" for s in spans) + " of the axes")
    return out


def _spans_3d(ax) -> list[float]:
    pts = []
    for a in ax.get_children():
        data = getattr(a, "_verts3d", None)
        if data is not None:
            pts.append(np.column_stack([np.ravel(np.asarray(v, dtype=float)) for v in data]))
        off = getattr(a, "_offsets3d", None)
        if off is not None:
            pts.append(np.column_stack([np.ravel(np.asarray(v, dtype=float)) for v in off]))
    pts = [p[np.isfinite(p).all(axis=1)] for p in pts if p.size]
    if not pts:
        return []
    xyz = np.vstack(pts)
    lims = [ax.get_xlim3d(), ax.get_ylim3d(), ax.get_zlim3d()]
    return [float(np.ptp(xyz[:, k]) / abs(hi - lo)) if hi != lo else 1.0 for k, (lo, hi) in enumerate(lims)]


LEGEND_PLACES = ("upper right", "upper left", "lower left", "lower right", "center right", "center left",
                 "lower center", "upper center", "center")


def _hidden_points(ax, lg, renderer) -> int:
    box, frame = lg.get_window_extent(renderer), ax.get_window_extent(renderer)
    n = 0
    for _, xy in _data_points(ax):
        inside = (xy[:, 0] >= frame.x0) & (xy[:, 0] <= frame.x1) & (xy[:, 1] >= frame.y0) & (xy[:, 1] <= frame.y1)
        pts = xy[inside]
        n += int(((pts[:, 0] > box.x0) & (pts[:, 0] < box.x1) & (pts[:, 1] > box.y0) & (pts[:, 1] < box.y1)).sum())
    return n


def _place_legends(fig: plt.Figure) -> None:
    # A legend inside its axes that hides data moves to the free corner; where there is none,
    # outside the axes to the right (the tight bounding box grows to hold it).
    renderer = fig.canvas.get_renderer()
    for ax in fig.axes:
        lg = ax.get_legend()
        if lg is None or not lg.get_visible() or ax.name == "3d" or getattr(lg, "_bbox_to_anchor", None) is not None \
                and lg.get_bbox_to_anchor().bounds != ax.bbox.bounds:
            continue
        if not legends_over_data_of(ax, renderer):
            continue
        best = None
        for place in LEGEND_PLACES:
            lg.set_loc(place)
            _draw(fig)
            n = _hidden_points(ax, lg, renderer)
            if n == 0:
                best = place
                break
        if best is None:
            lg.set_loc("upper left")
            lg.set_bbox_to_anchor((1.02, 1.0), transform=ax.transAxes)
        _draw(fig)


def legends_over_data_of(ax, renderer) -> bool:
    lg = ax.get_legend()
    box, frame = lg.get_window_extent(renderer), ax.get_window_extent(renderer)
    for _, xy in _data_points(ax):
        inside = (xy[:, 0] >= frame.x0) & (xy[:, 0] <= frame.x1) & (xy[:, 1] >= frame.y0) & (xy[:, 1] <= frame.y1)
        pts = xy[inside]
        if not len(pts):
            continue
        hidden = ((pts[:, 0] > box.x0) & (pts[:, 0] < box.x1) & (pts[:, 1] > box.y0) & (pts[:, 1] < box.y1)).sum()
        if hidden and (len(pts) <= FEW_POINTS or hidden >= LEGEND_HIDES_SHARE * len(pts)):
            return True
    return False


def _in_view(axis, loc: float) -> bool:
    """Whether a tick at ``loc`` lies in the axis's view interval (relative slack: on a log axis
    an absolute one would take in every decade below 1)."""
    lo, hi = sorted(axis.get_view_interval())
    if axis.get_scale() == "log" and lo > 0:
        return lo * (1 - 1e-9) <= loc <= hi * (1 + 1e-9)
    eps = 1e-9 * max(abs(hi - lo), 1e-300)
    return lo - eps <= loc <= hi + eps


def _drawn_ticks(axis, minor: bool = True) -> list:
    """The tick objects an axis draws now: as many as its locators give (an axis keeps tick
    objects of earlier locations, with stale labels, beyond those)."""
    ticks = axis.get_major_ticks(len(axis.get_majorticklocs()))
    if minor:
        ticks = ticks + axis.get_minor_ticks(len(axis.get_minorticklocs()))
    return ticks


def _tick_label_boxes(axis, renderer) -> list:
    """Boxes of the tick labels an axis draws (those of its ticks inside the view interval: the
    tick objects the layout record judges, not ``get_ticklabels()``, which a 3-D axis positions
    differently)."""
    out = []
    for tick in _drawn_ticks(axis, minor=False):
        if not tick.get_visible() or not _in_view(axis, tick.get_loc()):
            continue
        for t in (tick.label1, tick.label2):
            if t.get_visible() and t.get_text().strip():
                out.append(t.get_window_extent(renderer))
    return out


def _pad_3d_labels(fig: plt.Figure) -> bool:
    # A 3-D axis label on its own tick labels moves out, a few points at a time (measured after
    # a draw: a 3-D axes places its labels and ticks only when drawn).
    _draw(fig)
    renderer = fig.canvas.get_renderer()
    moved = False
    for ax in fig.axes:
        if ax.name != "3d":
            continue
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            lab = axis.label
            if not lab.get_visible() or not lab.get_text().strip():
                continue
            bb = lab.get_window_extent(renderer)
            if any(_overlap(bb, t) > OVERLAP_SHARE for t in _tick_label_boxes(axis, renderer)):
                axis.labelpad = axis.labelpad + 6
                axis.stale = True  # a plain attribute: matplotlib would not redraw for it
                moved = True
    return moved


def _thin_ticks(fig: plt.Figure) -> bool:
    # Tick labels of a 2-D axis that collide with each other: fewer ticks.
    from matplotlib.ticker import MaxNLocator

    _draw(fig)
    renderer = fig.canvas.get_renderer()
    changed = False
    for ax in fig.axes:
        if ax.name == "3d":
            continue
        for axis in (ax.xaxis, ax.yaxis):
            if axis.get_scale() != "linear":
                continue
            lo, hi = sorted(axis.get_view_interval())
            boxes = [t.get_window_extent(renderer) for t in axis.get_ticklabels()
                     if t.get_visible() and t.get_text().strip()]
            if any(_overlap(a, b) > OVERLAP_SHARE for i, a in enumerate(boxes) for b in boxes[i + 1:]):
                axis.set_major_locator(MaxNLocator(nbins=max(2, len(boxes) // 2)))
                changed = True
    return changed


def _try_constrained(fig: plt.Figure) -> None:
    # A grid of 2-D subplots laid out by hand or by tight_layout whose texts collide: constrained
    # layout (titles, labels, suptitle, colorbars kept apart) where it collides less; else as it was.
    import warnings

    if fig.get_layout_engine() is not None or not fig.axes or any(ax.name == "3d" for ax in fig.axes):
        return
    before = text_overlaps(fig)
    if not before:
        return
    pos = [ax.get_position() for ax in fig.axes]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            fig.set_layout_engine("constrained")
            fig.stale = True  # a new layout engine alone does not mark the figure for a redraw
            _draw(fig)
        except (ValueError, RuntimeError):
            fig.set_layout_engine(None)
            return
    if len(text_overlaps(fig)) < len(before):
        return
    try:
        fig.set_layout_engine(None)
    except RuntimeError:  # a colorbar made under one engine refuses another: keep constrained
        return
    for ax, p in zip(fig.axes, pos):
        ax.set_position(p)
    _draw(fig)


def repair_layout(fig: plt.Figure, rounds: int = 8) -> None:
    """Fix the collisions a figure's code can leave at print size, before its layout record is
    taken: legends moved off the data, 3-D axis labels off their ticks, crowded ticks thinned,
    and the subplots laid out again (tight layout, room kept for a suptitle). What still
    collides after this is recorded and fails the report check."""
    import warnings

    _draw(fig)
    _try_constrained(fig)
    for _ in range(rounds):
        before = layout_record(fig)
        if not any(before.values()):
            return
        if before["overlaps"] and fig.get_layout_engine() is None:
            top = 0.95 if fig._suptitle is not None else 1.0
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                try:
                    fig.tight_layout(rect=(0, 0, 1, top))
                except (ValueError, RuntimeError):
                    pass
        _place_legends(fig)
        moved = _pad_3d_labels(fig)
        thinned = _thin_ticks(fig)
        _draw(fig)
        # a 3-D label moves a few points per round: its description stays the same until it is clear
        if layout_record(fig) == before and not (moved or thinned):
            return


def layout_record(fig: plt.Figure) -> dict[str, list[str]]:
    """What collides in ``fig`` (drawn first): overlapping texts, legends over data, near-empty
    axes; each a list of one-line descriptions (empty lists: a clean figure)."""
    _draw(fig)
    return {"overlaps": text_overlaps(fig), "legend_over_data": legends_over_data(fig),
            "near_empty": near_empty_axes(fig)}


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
