"""Both reports from a real Snakemake run: the workflow's set-up, common.smk and
report.smk, copied into a temporary folder with one small demo study."""
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from pipeline.core.config import ROOT
from pipeline.reporting.browser import browser_available, walk_report
from pipeline.reporting.check import check_reports, html_report_files, parse_report_html

pytestmark = pytest.mark.skipif(shutil.which("pdftotext") is None, reason="needs poppler-utils (bin/system-deps)")

SNAKEMAKE = [sys.executable, "-m", "snakemake"]

DEMO = '''
rule demo_plot:
    output:
        figure=figure("results/smoke/demo/{arm}/plot.png", "demo.rst", category="demo",
                      subcategory="plots", arm="{arm}"),
    run:
        import matplotlib; matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(3, 2))
        ax.plot([0, 1], [0, len(wildcards.arm)]); ax.set_xlabel("t [s]"); ax.set_ylabel("q [rad]")
        from pipeline.core.plotting import save
        save(fig, output.figure)


rule demo_table:
    output:
        table=figure("results/smoke/demo/table.csv", "demo_table.rst", category="demo", subcategory="tables",
                     arm="all"),
    run:
        Path(output.table).write_text("arm,reach_m,passed\\nprrpr,1.25,True\\napple6,0.875,False\\n")


rule demo_summary:
    input:
        expand("results/smoke/demo/{arm}/plot.png", arm=["prrpr", "apple6"]),
        "results/smoke/demo/table.csv",
    output:
        "results/smoke/demo/summary.json",
    run:
        from pipeline.core.summary import Headline, write_summary
        write_summary(output[0], study="demo", config_name=config["run_name"], seed=config["seed"],
                      runtime_s=0.25, headline=[Headline("plots", "1", 3.0, float(len(input)), "one arm less", primary=True)],
                      details={}, assumptions=["none really"], method="Two plots of a straight line.")


TARGETS += ["results/smoke/demo/summary.json"]
'''


@pytest.fixture(scope="module")
def workflow(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("workflow")
    shutil.copy(ROOT / "Snakefile", tmp)
    shutil.copytree(ROOT / "config", tmp / "config")
    shutil.copytree(ROOT / "pipeline" / "reporting", tmp / "pipeline" / "reporting")
    shutil.copytree(ROOT / "pipeline" / "envs", tmp / "pipeline" / "envs")
    (tmp / "pipeline" / "rules").mkdir()
    (tmp / "pipeline" / "scripts").mkdir()
    for f in ("rules/common.smk", "rules/report.smk", "rules/report_designs.smk", "rules/tables.smk", "scripts/report_pdf.py",
              "scripts/report_overview.py", "scripts/table_html.py", "scripts/speed_record.py"):
        shutil.copy(ROOT / "pipeline" / f, tmp / "pipeline" / f)
    (tmp / "pipeline" / "rules" / "demo.smk").write_text(DEMO)
    (tmp / "pipeline" / "reporting" / "captions" / "demo_table.rst").write_text("Reach of two arms (a demo table).\n")
    (tmp / "pipeline" / "reporting" / "captions" / "demo.rst").write_text(
        "Demo plot of ``{{ snakemake.wildcards.arm }}`` (run {{ snakemake.config['run_name'] }}).\n")
    args = ["--cores", "2", "--configfile", "config/smoke.yaml"]
    run = subprocess.run(SNAKEMAKE + args, cwd=tmp, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr[-3000:]
    rep = subprocess.run(SNAKEMAKE + args + ["--report", "results/smoke/report/report.html"],
                         cwd=tmp, capture_output=True, text=True)
    assert rep.returncode == 0, rep.stderr[-3000:]
    # as bin/run: the rule parameters as settings (pipeline.reporting.html_params)
    par = subprocess.run([sys.executable, "-m", "pipeline.reporting.html_params", "results/smoke/report/report.html"],
                         cwd=tmp, capture_output=True, text=True)
    assert par.returncode == 0, par.stderr
    return tmp


def test_default_target_builds_the_pdf_after_the_studies(workflow):
    assert (workflow / "results" / "smoke" / "report" / "report.pdf").stat().st_size > 10_000
    # the run's speed record (in report.study_order), then the demo study (not in it; the smoke config selects studies that measure rates;
    # in this demo workflow none ran, so the record says it has no rate)
    assert parse_report_html(workflow / "results" / "smoke" / "report" / "report_pdf.html").sections == ["speed", "demo"]


def test_both_reports_pass_their_checks(workflow):
    assert check_reports(workflow / "results" / "smoke") == []


def test_every_registered_figure_is_in_the_html_report(workflow):
    found = html_report_files(workflow / "results" / "smoke" / "report" / "report.html")
    assert found == {"results/smoke/demo/prrpr/plot.png", "results/smoke/demo/apple6/plot.png",
                     "results/smoke/demo/table.csv.html",  # the table as a page that displays
                     "results/smoke/speed/speed.png", "results/smoke/speed/speed.csv.html"}
    html = (workflow / "results" / "smoke" / "report" / "report.html").read_text()
    assert "rulegraph_spec" in html and "runtimes_spec" in html  # Snakemake's own statistics


def test_check_fails_when_a_figure_is_missing_from_the_html_report(workflow, tmp_path):
    shutil.copytree(workflow / "results" / "smoke", tmp_path / "results" / "smoke")
    html = tmp_path / "results" / "smoke" / "report" / "report.html"
    html.write_text(html.read_text().replace('"results/smoke/demo/prrpr/plot.png": {"name"', '"x": {"name"'))
    problems = check_reports(tmp_path / "results" / "smoke")
    assert any("results/smoke/demo/prrpr/plot.png is missing" in p for p in problems)


def test_front_page_shows_the_executive_summary_and_the_text(workflow):
    html = (workflow / "results" / "smoke" / "report" / "report.html").read_text()
    assert "Executive summary" in html and "Every headline row, by study" in html
    assert "one arm less" in html  # the notes are on the front page too, as a table
    assert "Assumptions stated by the studies" in html and "none really" in html
    assert "Paper inconsistencies" in html
    assert "? no tolerance" in html  # the demo row has a published value and no tolerance


needs_browser = pytest.mark.skipif(not browser_available(), reason="needs chromium, chromium-driver and selenium")
# The two walks of a good report below are `slow` (nightly, --run-slow): .ci/run walks the smoke
# run's own HTML report in the same browser right after the tests (python -m
# pipeline.reporting.browser: walk_report and front_page_problems, CI fails on any problem).
# The tests that the walks catch a broken report stay in every run.


@needs_browser
@pytest.mark.slow
def test_every_item_opens_in_a_real_browser(workflow):
    walk = walk_report(workflow / "results" / "smoke" / "report" / "report.html")
    assert walk.problems == []
    assert len(walk.opened) == 5 and walk.categories == ["demo", "speed"]  # the demo and the speed record


@needs_browser
@pytest.mark.slow
def test_front_page_title_on_screen_at_both_window_sizes(workflow):
    from pipeline.reporting.browser import front_page_problems

    assert front_page_problems(workflow / "results" / "smoke" / "report" / "report.html") == []


@needs_browser
def test_a_vertically_centred_front_page_fails(workflow, tmp_path):
    # the report as Snakemake draws it without the fragment's style: the top cut off
    from pipeline.reporting.browser import WINDOW_SIZES, front_page_problems

    html = tmp_path / "report.html"
    text = (workflow / "results" / "smoke" / "report" / "report.html").read_text()
    html.write_text(text.replace("align-items: flex-start !important", "align-items: center")
                    .replace("Executive summary", "Executive summary" + "<p>padding</p>" * 400, 1))
    problems = front_page_problems(html, sizes=WINDOW_SIZES[:1])  # one browser: the larger window
    assert any("not on screen" in p for p in problems), problems


@needs_browser
def test_a_3d_view_plays_without_console_errors(tmp_path):
    import numpy as np

    from pipeline.arms.designs import viewer_data, viewer_html
    from pipeline.reporting.browser import viewer_problems

    t = np.linspace(0, 2, 100)
    q = np.column_stack([np.sin(t + k) for k in range(7)])
    data = viewer_data("tomato7", [0.1223, 0.3633, 0.6, 0.287], t, q, np.random.default_rng(0).random((10, 3)),
                       ghost=[0.1, 0.3, 0.5, 0.4])
    good, bad = tmp_path / "good.html", tmp_path / "bad.html"
    good.write_text(viewer_html(data, "demo", "a demo motion"))
    bad.write_text(viewer_html(data, "demo", "a demo motion").replace("JSON.parse(", "JSON.parse('{' + "))
    still = tmp_path / "still.html"   # a design without a motion: one frame, nothing to play, not a problem
    still.write_text(viewer_html(viewer_data("tomato7", [0.1223, 0.3633, 0.6, 0.287], t[:1], q[:1],
                                             np.random.default_rng(0).random((10, 3))), "demo", "no motion"))
    # one browser for the three (every problem names its page; the bad one last, so that its
    # console errors cannot be read with another page's)
    problems = viewer_problems([good, still, bad])
    assert [p for p in problems if not p.startswith(f"{bad}: ")] == [], problems
    assert any("did not draw" in p for p in problems) and any("console" in p for p in problems)


@needs_browser
def test_browser_walk_reports_console_errors(workflow, tmp_path):
    html = tmp_path / "report.html"
    text = (workflow / "results" / "smoke" / "report" / "report.html").read_text()
    head, _, tail = text.rpartition("</body>")  # the page's own end tag (libraries quote others)
    html.write_text(head + "<script>console.error('broken report')</script></body>" + tail)
    walk = walk_report(html)
    assert any("broken report" in p for p in walk.problems)
