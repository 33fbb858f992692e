"""The figures redrawn for print (issue 14, item 4) show what they claim, legibly at print size:
each is drawn from small synthetic inputs, its figure captured before saving and checked."""
from types import SimpleNamespace

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402
from matplotlib.collections import PathCollection  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

import pipeline.core.plotting as plotting  # noqa: E402
from pipeline.core.plotting import MIN_PRINT_FONT_PT  # noqa: E402
from pipeline.reporting.pdf import image_width_mm, print_font_pt  # noqa: E402


@pytest.fixture
def captured(monkeypatch):
    """Run ``draw()`` (a plot function of ``module``); return (its figure, the saved PNG's
    smallest font at print size [pt]); ``fig.tick_boxes``: per axes, the x tick label boxes
    at print size."""
    def run(module, draw):
        saved = []

        def keep(fig, path):
            plotting.fit_for_print(fig)
            fig.canvas.draw()
            fig.tick_boxes = [[t.get_window_extent() for t in a.get_xticklabels() if t.get_text()]
                              for a in fig.axes]
            saved.append((fig, path))
            plotting.save(fig, path)

        monkeypatch.setattr(module, "save", keep)
        draw()
        fig, png = saved[0]
        return fig, print_font_pt(png, image_width_mm(png))
    return run


def _labels(fig):
    return [t.get_text() for leg in fig.legends + [a.get_legend() for a in fig.axes if a.get_legend()]
            for t in leg.get_texts()]


def test_vine_workspace_2d_views_failed_cut_points_on_top_with_counts(captured, tmp_path):
    from pipeline.vine_prune import figures as vf

    rng = np.random.default_rng(1)
    ok = np.ones(20, bool); ok[[2, 7]] = False
    data = {"workspace": rng.uniform(-1, 2, (500, 3)), "cut_points": rng.uniform(0, 1, (20, 3)), "success": ok,
            "T_base": np.eye(4)}
    result = {"n_workspace": 500, "success_pct": 90.0, "n_cut_points": 20}
    section = {"task_space": {"A_m": 1.0, "B_m": 1.0}, "evaluation": {"cane_lean_deg": 30.0}}
    fig, pt = captured(vf, lambda: vf.plot_workspace(data, result, section, tmp_path / "w.png", 500))
    assert pt >= MIN_PRINT_FONT_PT - 1e-6
    assert all(a.name == "rectilinear" for a in fig.axes)          # true 2-D projections
    labels = _labels(fig)
    assert "cut-point failed (2)" in labels and "cut-point reached (18)" in labels
    for ax in fig.axes:
        sc = [c for c in ax.collections if isinstance(c, PathCollection)]
        cloud, failed = sc[0], next(c for c in sc if len(c.get_offsets()) == 2)
        assert failed.get_zorder() > max(c.get_zorder() for c in sc if c is not failed) > cloud.get_zorder()


def test_apple_workspace_has_a_colour_bar_and_the_papers_spans(captured, tmp_path):
    from pipeline.apple_pick import figures as af

    P = np.random.default_rng(2).uniform(-0.9, 0.9, (400, 3))
    ext = {a: {"min": float(P[:, i].min()), "max": float(P[:, i].max()), "span": float(np.ptp(P[:, i]))}
           for i, a in enumerate("xyz")}
    span = {"x": 1.4, "y": 1.8, "z": 2.0}
    fig, pt = captured(af, lambda: af.plot_workspace(SimpleNamespace(points=P), ext, tmp_path / "a.png", span))
    assert pt >= MIN_PRINT_FONT_PT - 1e-6
    assert any(a.get_xlabel() == "colour: tool point height z [m]" for a in fig.axes)   # the colour bar
    dashed = {(round(r.get_width(), 6), round(r.get_height(), 6)) for a in fig.axes for r in a.patches
              if isinstance(r, Rectangle) and r.get_label().startswith("paper's spans")}
    assert dashed == {(1.4, 1.8), (1.4, 2.0), (1.8, 2.0)}


def test_tomato_prune_optimisation_reads_on_a_colour_bar_legend_off_the_axes(captured, tmp_path):
    from pipeline.tomato_prune import figures as tf

    d1, d4 = np.linspace(0, 1.2, 25), np.linspace(0, 1.0, 21)
    v = np.clip(np.add.outer(d1 / 1.2, d4) / 2, 0, 0.99)
    opt = {"front_d1_m": [1.0, 1.2], "front_d4_m": [0.8, 0.75], "v_target": 0.98, "design_m": [1.08, 0.79]}
    paper = {"d1max_mm": 953.149, "d4max_mm": 632.32}
    fig, pt = captured(tf, lambda: tf.plot_optimisation(SimpleNamespace(d1=d1, d4=d4, v=v), opt, paper,
                                                           tmp_path / "o.png"))
    assert pt >= MIN_PRINT_FONT_PT - 1e-6
    assert any(a.get_ylabel() == "reachability v [%]" for a in fig.axes)
    assert fig.legends and not fig.axes[0].get_legend()                   # legend outside the data


def test_baselines_tomato_line_at_the_papers_value(captured, tmp_path):
    from pipeline.baselines import figures as bf

    rows = [{"arm": a, "design": d, "reachability_pct": r, "sigma_deg": s} for a, d, r, s in
            (("tomato7", "paper optimum", 91.9, 8.7), ("tomato7", "our optimum", 81.2, 16.7),
             ("iiwa14", "same base frame", 89.4, 8.8), ("panda", "best base offset", 89.4, 7.3))]
    fig, pt = captured(bf, lambda: bf.plot_tomato({"rows": rows, "n_poses": 160, "end_effector_mm": 175},
                                                     tmp_path / "b.png"))
    assert pt >= MIN_PRINT_FONT_PT - 1e-6
    top = fig.axes[0]
    assert any(np.allclose(line.get_ydata(), 92.88) for line in top.get_lines())
    boxes = fig.tick_boxes[1]
    assert not any(a.overlaps(b) for i, a in enumerate(boxes) for b in boxes[i + 1:])   # x labels apart


def test_tomato_harvest_sweep_peaks_one_table_for_figure_and_summary(captured, tmp_path):
    from pipeline.tomato_harvest import figures as hf
    from pipeline.tomato_harvest.summary import PAPER, PAPER_SWEEP_PEAKS

    for name, pk in PAPER_SWEEP_PEAKS.items():
        assert pk.optimum_mm == PAPER[name]              # the optimum of Section 2.3.2
    d5 = PAPER_SWEEP_PEAKS["d5"]
    assert (d5.peak_mm, d5.peak_pct, d5.optimum_pct) == (623.2, 95.23, PAPER["reach"])
    sweeps = pd.DataFrame([{"variable": n, "value_mm": x, "reachability": 0.8} for n in ("d1", "d3", "d5", "d7")
                           for x in (100.0, 300.0, 700.0)])
    centre = {"d1": 120.0, "d3": 400.0, "d5": 400.0, "d7": 280.0}
    fig, pt = captured(hf, lambda: hf.plot_sweeps(sweeps, centre, tmp_path / "s.png"))
    assert pt >= MIN_PRINT_FONT_PT - 1e-6
    pts = {(float(x), float(y)) for line in fig.axes[2].get_lines()
           for x, y in zip(np.atleast_1d(line.get_xdata()), np.atleast_1d(line.get_ydata()))}
    assert (623.2, 95.23) in pts and (600.0, 92.88) in pts       # peak and optimum, both marked


def test_tomato_harvest_pareto_zoom_and_visible_evaluated_designs(captured, tmp_path):
    from pipeline.tomato_harvest import figures as hf

    rng = np.random.default_rng(3)
    ev = pd.DataFrame({"generation": np.repeat([1, 2, 3], 10), "L_mm": rng.uniform(900, 1600, 30),
                       "sigma_deg": rng.uniform(5, 80, 30)})
    front = pd.DataFrame({"L_mm": [900.0, 1200.0, 1400.0], "sigma_deg": [80.0, 15.0, 8.0]})
    hist = pd.DataFrame({"generation": [1, 2, 3], "best_sigma_deg": [9.0, 8.7, 8.7], "front_size": [4, 7, 12]})
    opt = {"chosen": {"L_mm": 1213.0, "sigma_deg": 16.6},
           "reference_designs": {"paper_optimum": {"L_mm": 1372.6, "sigma_deg": 8.65},
                                 "initial": {"L_mm": 1501.8, "sigma_deg": 13.9}}}
    fig, pt = captured(hf, lambda: hf.plot_pareto(ev, front, hist, opt, tmp_path / "p.png"))
    assert pt >= MIN_PRINT_FONT_PT - 1e-6
    zoom = next(a for a in fig.axes if a.get_title() == "zoom around the designs")
    (x0, x1), (y0, y1) = zoom.get_xlim(), zoom.get_ylim()
    assert x0 < 1213.0 and x1 > 1501.8 and y0 < 6.275 and y1 > 16.6 and x1 - x0 < 700
    sc = next(c for c in fig.axes[0].collections if isinstance(c, PathCollection))
    rgb = sc.get_facecolors()[:, :3]
    assert rgb.sum(axis=1).max() < 2.7                            # no generation drawn (near) white
    plt.close("all")
