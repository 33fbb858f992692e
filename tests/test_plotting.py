"""Figures print legibly: pipeline.core.plotting.save fits every figure to the report's page
and records its smallest font; the report check measures size x font of each figure."""
import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from pipeline.core.plotting import MIN_PRINT_FONT_PT, save  # noqa: E402
from pipeline.reporting.check import check_figure_fonts  # noqa: E402
from pipeline.reporting.pdf import TEXT_WIDTH_MM, image_width_mm, print_font_pt  # noqa: E402


def _wide(path, legend_pt=6):
    fig, axs = plt.subplots(1, 4, figsize=(16, 4))
    for a in axs:
        a.plot([0, 1], [0, 1], label="q1"); a.legend(fontsize=legend_pt); a.set_xlabel("t [s]")
    save(fig, path)


def test_a_wide_figure_is_fitted_to_the_text_width_with_legible_fonts(tmp_path):
    png = tmp_path / "wide.png"
    _wide(png)
    width = image_width_mm(png)
    assert width <= TEXT_WIDTH_MM + 1e-6
    # 16 in would have printed the 6 pt legend at 2.4 pt; fitted, nothing is under 7 pt
    assert print_font_pt(png, width) >= MIN_PRINT_FONT_PT - 1e-6


def test_font_check_flags_small_print_and_missing_records(tmp_path):
    ok, raw = tmp_path / "ok.png", tmp_path / "raw.png"
    _wide(ok)
    fig, ax = plt.subplots(figsize=(16, 4))
    ax.plot([0, 1]); ax.set_xlabel("x [m]")
    fig.savefig(raw, dpi=200)  # not through save(): no font record
    plt.close(fig)
    figs = [{"path": str(ok), "kind": "image", "width_mm": image_width_mm(ok), "font_pt": print_font_pt(ok, image_width_mm(ok))},
            {"path": str(raw), "kind": "image", "width_mm": 170.0, "font_pt": None},
            {"path": "small.png", "kind": "image", "width_mm": 170.0, "font_pt": 4.2}]
    manifest = tmp_path / "figures.json"
    manifest.write_text(json.dumps({"figures": figs}))
    problems = check_figure_fonts(manifest)
    assert len(problems) == 2
    assert "no font record" in problems[0] and "4.2 pt" in problems[1]
