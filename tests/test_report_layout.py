"""Layout rules the report check enforces: every rule has a fixture made to break it.

Figures: overlapping texts, a legend over data, data in a sliver of its axes (the layout record
pipeline.core.plotting.save stores in each PNG). Pages: a table wider than the text block (the
weasyprint layout record and pdftotext's word boxes), Python reprs. Tables: split tables repeat
their key columns, a "passed" beside a failure reason is not printed as a pass.
"""
import json
import shutil

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from pipeline.core.plotting import save  # noqa: E402
from pipeline.reporting.check import (check_figure_layout, check_pdf_width, python_reprs,  # noqa: E402
                                      words_past_margin)
from pipeline.reporting.pdf import TEMPLATES, figure_layout, read_table, write_pdf  # noqa: E402

needs_poppler = pytest.mark.skipif(shutil.which("pdftotext") is None, reason="needs poppler-utils")


def _manifest(tmp_path, pngs):
    figs = [{"path": str(p), "kind": "image", "layout": figure_layout(p)} for p in pngs]
    m = tmp_path / "figures.json"
    m.write_text(json.dumps({"figures": figs}))
    return m


def _clean(path):
    fig, ax = plt.subplots(figsize=(4, 3))
    t = np.linspace(0, 1, 50)
    ax.plot(t, t ** 2, label="q1")
    ax.legend(loc="upper left")
    ax.set_xlabel("t [s]"), ax.set_ylabel("q [rad]"), ax.set_title("a clean figure")
    save(fig, path)


def test_a_clean_figure_passes(tmp_path):
    _clean(tmp_path / "ok.png")
    assert check_figure_layout(_manifest(tmp_path, [tmp_path / "ok.png"])) == []


def test_overlapping_texts_fail(tmp_path):
    fig, ax = plt.subplots(figsize=(4, 3))
    ax.plot([0, 1], [0, 1])
    ax.set_title("joint speed of the orchard sequence")
    ax.text(0.5, 1.03, "a second title on top of the first", transform=ax.transAxes, ha="center")
    save(fig, tmp_path / "clash.png")  # a text the code put there: no repair moves it
    problems = check_figure_layout(_manifest(tmp_path, [tmp_path / "clash.png"]))
    assert len(problems) == 1 and "texts overlap" in problems[0] and "joint speed" in problems[0]


def _legend_over_event():
    fig, ax = plt.subplots(figsize=(4, 3))
    ax.plot(np.linspace(0, 1, 40), np.full(40, 0.5), label="speed")
    ax.scatter([0.08], [0.95], color="#d55e00", label="limit exceeded")  # one event, under the legend
    ax.set_ylim(0, 1)
    ax.legend(loc="upper left")
    return fig


def test_a_legend_over_data_fails(tmp_path):
    save(_legend_over_event(), tmp_path / "legend.png", repair=False)
    problems = check_figure_layout(_manifest(tmp_path, [tmp_path / "legend.png"]))
    assert any("legend covers data" in p and "limit exceeded" in p for p in problems), problems


def test_save_moves_a_legend_off_the_data(tmp_path):
    save(_legend_over_event(), tmp_path / "moved.png")
    assert check_figure_layout(_manifest(tmp_path, [tmp_path / "moved.png"])) == []


def test_data_in_a_sliver_of_the_axes_fail(tmp_path):
    rng = np.random.default_rng(1)
    fig = plt.figure(figsize=(4, 4))
    ax = fig.add_subplot(projection="3d")
    ax.scatter(*(0.2 * rng.random((3, 30))))
    ax.set_xlim(-2, 2), ax.set_ylim(-2, 2), ax.set_zlim(-2, 2)  # targets in a corner of a ±2 m box
    save(fig, tmp_path / "sliver.png")
    fig, ax = plt.subplots(figsize=(4, 3))
    ax.scatter(0.05 * rng.random(20), 0.05 * rng.random(20))
    ax.set_xlim(-1, 1), ax.set_ylim(-1, 1)
    save(fig, tmp_path / "sliver2.png")
    problems = check_figure_layout(_manifest(tmp_path, [tmp_path / "sliver.png", tmp_path / "sliver2.png"]))
    assert len(problems) == 2 and all("near-empty figure" in p for p in problems)


def test_a_png_without_a_layout_record_fails(tmp_path):
    fig, ax = plt.subplots()
    ax.plot([0, 1])
    fig.savefig(tmp_path / "raw.png")
    plt.close(fig)
    assert "no layout record" in check_figure_layout(_manifest(tmp_path, [tmp_path / "raw.png"]))[0]


def _page(body: str) -> str:
    return f"<!DOCTYPE html><html><head><meta charset='utf-8'></head><body>{body}</body></html>"


@needs_poppler
def test_a_table_wider_than_the_text_block_fails(tmp_path):
    wide = "<table class='wide' style='table-layout: auto; width: auto'><tr><th>trajectory</th>" + "".join(
        f"<th>column_{i}_without_breaks</th>" for i in range(12)) + "</tr></table>"
    layout = write_pdf(_page(wide), tmp_path / "wide.pdf")
    assert layout["overflow"] and layout["overflow"][0]["page"] == 1
    m = tmp_path / "figures.json"
    m.write_text(json.dumps({"figures": [], "pdf_layout": layout}))
    problems = check_pdf_width(m, tmp_path / "wide.pdf")
    assert any("wider than the text block" in p for p in problems)
    assert words_past_margin(tmp_path / "wide.pdf")


@needs_poppler
def test_a_wide_registered_table_is_set_within_the_text_block(tmp_path):
    csv = tmp_path / "wide.csv"
    header = ["study", "trajectory"] + [f"max_joint_{i}_tracking_error_rad" for i in range(12)]
    rows = [["apple_pick", f"orchard_segment_{k}_with_a_long_name"] + [f"{0.1 * k + i:.17g}" for i in range(12)]
            for k in range(12)]
    csv.write_text("\n".join(",".join(r) for r in [header] + rows) + "\n")
    t = read_table(csv, digits=4, max_rows=40, max_columns=8)
    # split by columns, each block repeats both key columns
    assert len(t["blocks"]) == 2 and all(b["columns"][:2] == ["study", "trajectory"] for b in t["blocks"])
    html = "".join("<table class='data'><thead><tr>" + "".join(f"<th>{c}</th>" for c in b["columns"])
                   + "</tr></thead><tbody>" + "".join("<tr>" + "".join(f"<td class='{c['cls']}'>{c['text']}</td>"
                                                                    for c in r) + "</tr>" for r in b["rows"])
                   + "</tbody></table>" for b in t["blocks"])
    layout = write_pdf(_page(html), tmp_path / "ok.pdf", TEMPLATES)
    assert layout["overflow"] == [] and words_past_margin(tmp_path / "ok.pdf") == []
    assert "0.30000000000000004" not in html and "0.3" in html


def test_python_reprs_are_found():
    assert python_reprs("cycle 55.50000000000001 s") and python_reprs("limits {'q1': [0, 1]}")
    assert python_reprs("np.float64(3.2)")
    assert python_reprs("cycle 55.5 s, limits q1: 0, 1; 1.0000005 rad") == []


def test_passed_beside_a_failure_reason_is_not_a_pass(tmp_path):
    csv = tmp_path / "t.csv"
    csv.write_text("trajectory,passed,reason\nt1,True,ok\nt2,True,motor speed beyond maximum\nt3,False,collision\n")
    rows = read_table(csv)["blocks"][0]["rows"]
    assert [r[1]["cls"] for r in rows] == ["pass", "fail", "fail"]
    assert rows[1][1]["text"] != "True"


def test_rule_parameters_printed_as_settings():
    from pipeline.reporting.html_params import readable, readable_params

    text = "section={'workspace': {'n_samples': 20000, 'span': [1.4, 1.8]}, 'note': \"joint 2's twist\"}, seed=7, " \
           "source_digest=7e12a3, limit=inf"
    out = readable(text)
    assert out == ("section.workspace.n_samples = 20000; section.workspace.span = 1.4, 1.8; "
                   "section.note = joint 2's twist; seed = 7; source_digest = 7e12a3; limit = inf")
    html = '{"a": {"params": "seed=7, section={\'x\': [1, 2]}", "x": 1}}'
    new, n = readable_params(html)
    assert n == 1 and '"params": "seed = 7; section.x = 1, 2"' in new
    assert python_reprs(readable("d={'a': 0.30000000000000004}")) == []


@needs_poppler
def test_an_executive_summary_off_page_2_or_over_two_pages_fails(tmp_path):
    from pipeline.reporting.check import check_executive_page

    brk = "<div style='page-break-after: always'></div>"
    exec_page = "<p>Executive summary</p><p>one line per study</p>"
    good = write_pdf(_page("<p>Title page</p>" + brk + exec_page + brk + "<p>Tomato harvesting</p>"),
                     tmp_path / "good.pdf")
    assert good is not None and check_executive_page(tmp_path / "good.pdf") == []
    write_pdf(_page("<p>Title page</p>" + brk + "<p>Contents, continued</p>" + brk + exec_page + brk + exec_page),
              tmp_path / "bad.pdf")
    problems = check_executive_page(tmp_path / "bad.pdf")
    assert len(problems) == 2 and "starts on page 3" in problems[0] and "over 2 pages" in problems[1]


def test_save_moves_3d_axis_labels_off_their_tick_labels(tmp_path):
    """A 3-D axes at print size whose y label sits on a tick label: save() pads it clear (the
    labels and ticks of a 3-D axes are placed only when it is drawn)."""
    from PIL import Image

    fig = plt.figure(figsize=(3.2, 3.2))
    ax = fig.add_subplot(projection="3d")
    ax.plot([-0.8, 0.0], [-0.4, 0.4], [0.0, 0.6])
    ax.set_xlabel("x [m]"), ax.set_ylabel("y [m]"), ax.set_zlabel("z [m]")
    ax.yaxis.labelpad = -6  # on its tick labels
    save(fig, tmp_path / "arm3d.png")
    record = json.loads(Image.open(tmp_path / "arm3d.png").info["agri:layout"])
    assert record["overlaps"] == []
