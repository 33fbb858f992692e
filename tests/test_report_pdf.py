"""The PDF report built from summaries, figures and tables made in a temporary folder."""
import json
import shutil
from pathlib import Path

import matplotlib
import pytest
from snakemake.utils import validate

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from pipeline.core.config import ROOT, ConfigError  # noqa: E402
from pipeline.workflow.precheck import load_config
from pipeline.reporting.check import (check_html_report, check_pdf_tables, check_pdf_text,  # noqa: E402
                                   parse_report_html, pdf_text)
from pipeline.reporting.pdf import (ReportError, build_report, difference, format_number,  # noqa: E402
                                 load_paper_notes, match_pattern, pattern_regex, render_rst)
from pipeline.core.summary import Headline, write_summary  # noqa: E402

pytestmark = pytest.mark.skipif(shutil.which("pdftotext") is None, reason="needs poppler-utils (bin/system-deps)")

HEADLINES = {
    "apple_pick": [Headline("cycle time per fruit", "s", 7.59, 9.123456789, "slower joints", tolerance=0.5,
                            tolerance_reason="a demo choice", primary=True, rank=1),
                   Headline("workspace x extent", "mm", 1200.0, 1187.25),
                   Headline("success rate", "%", 0.0, 0.5, "paper value zero", tolerance=1.0,
                            tolerance_reason="a demo choice"),
                   Headline("max joint speed", "rad/s", None, 1.75)],
    "fmu_check": [Headline("trajectories passed", "1", None, 12, primary=True)],
}


def _config(tmp: Path) -> dict:
    cfg = load_config(ROOT / "config" / "config.yaml", ROOT / "config" / "smoke.yaml")
    validate(cfg["report"], str(ROOT / "config" / "schema" / "report.schema.yaml"))  # as the Snakefile
    cfg["report"]["paper_notes"] = str(ROOT / "config" / "paper_notes.yaml")
    return cfg


def _figure(path: Path) -> None:
    fig, ax = plt.subplots(figsize=(4, 3))
    ax.plot([0, 1, 2], [0, 1, 4])
    ax.set_xlabel("t [s]"), ax.set_ylabel("q [rad]")
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=200, bbox_inches="tight")
    plt.close(fig)


def _project(tmp: Path) -> list[dict]:
    """Summaries, two figures of one pattern, one CSV table, captions; the FIGURES list."""
    for study, rows in HEADLINES.items():
        write_summary(tmp / "results" / study / "summary.json", study=study, config_name="smoke", seed=7,
                      runtime_s=1.5, headline=rows,
                      details={"n": 3, "nested": {"a": 0.25}},
                      assumptions=[f"assumption of {study}"], method=f"Method text of {study}.")
    for arm in ("apple6", "prrpr"):
        _figure(tmp / "results" / "apple_pick" / arm / "speed.png")
    table = tmp / "results" / "fmu_check" / "checks.csv"
    table.write_text("trajectory,max_error_rad,passed\nt1,1.5e-07,True\nt2,0.31,False\n")
    captions = tmp / "pipeline" / "reporting" / "captions"
    captions.mkdir(parents=True)
    (captions / "speed.rst").write_text(
        "Joint speed of arm ``{{ snakemake.wildcards.arm }}``, seed {{ snakemake.config['seed'] }}.\n")
    (captions / "checks.rst").write_text("FMU checks of run {{ snakemake.config.run_name }}.\n")
    bench = tmp / "results" / "benchmarks" / "fk_check"
    bench.mkdir(parents=True)
    (bench / "prrpr.tsv").write_text("s\th:m:s\tcpu_time\n2.5\t0:00:02\t1.75\n")
    return [dict(path="results/apple_pick/{arm}/speed.png", caption="pipeline/reporting/captions/speed.rst",
                 category="apple_pick", subcategory="trajectories", labels={"arm": "{arm}"}),
            dict(path="results/fmu_check/checks.csv", caption="pipeline/reporting/captions/checks.rst",
                 category="fmu_check", subcategory="co-simulation", labels={})]


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("report")
    figures = _project(tmp)
    config = _config(tmp)
    out = tmp / "results" / "report"
    context = build_report(config=config, figures=figures, root=tmp, results=tmp / "results",
                           paper_notes=config["report"]["paper_notes"], pdf=out / "report.pdf",
                           html=out / "report_pdf.html", manifest=out / "figures.json")
    summaries = {s: json.loads((tmp / "results" / s / "summary.json").read_text()) for s in HEADLINES}
    return tmp, out, context, summaries, config


def test_pdf_has_one_section_per_study(built):
    tmp, out, context, summaries, _ = built
    assert (out / "report.pdf").read_bytes()[:5] == b"%PDF-"
    assert parse_report_html(out / "report_pdf.html").sections == ["apple_pick", "fmu_check"]
    text = pdf_text(out / "report.pdf")
    assert "Apple picking arm" in text and "FMU co-simulation check" in text
    assert "Method text of apple_pick." in text and "assumption of fmu_check" in text
    assert json.loads((out / "figures.json").read_text())["studies"] == ["apple_pick", "fmu_check"]


def test_every_number_in_the_tables_equals_the_summary(built):
    tmp, out, context, summaries, config = built
    digits = config["report"]["significant_digits"]
    assert check_pdf_tables(out / "report_pdf.html", summaries, digits) == []
    assert check_pdf_text(out / "report.pdf", out / "figures.json", summaries, digits) == []
    text = pdf_text(out / "report.pdf")
    # the paper's precision (7.59: two places), never fewer than 3 significant digits
    assert "9.12" in text and "−13 (−1.1 %)" in text  # 1187.25 - 1200 at the paper's precision
    assert "+0.500 pp" in text  # percentages differ in percentage points, not relative


def test_table_check_catches_a_changed_number(built):
    tmp, out, context, summaries, config = built
    changed = json.loads(json.dumps(summaries))
    changed["apple_pick"]["headline"][1]["ours"] = 1187.3
    problems = check_pdf_tables(out / "report_pdf.html", changed, config["report"]["significant_digits"])
    assert any("apple_pick headline[1].ours" in p for p in problems)
    assert any("headline[1].diff" in p for p in problems)


def test_figures_and_tables_with_rendered_captions(built):
    tmp, out, context, summaries, _ = built
    html = (out / "report_pdf.html").read_text()
    text = pdf_text(out / "report.pdf")
    for arm in ("apple6", "prrpr"):
        assert f"results/apple_pick/{arm}/speed.png" in html
        assert f"Joint speed of arm {arm}, seed 7." in text
    assert "FMU checks of run smoke." in text
    assert '<td class="fail">False</td>' in html and '<td class="pass">True</td>' in html
    assert "1.5e-07" in text  # table cells printed like the headline numbers


def test_title_page_facts(built):
    tmp, out, context, summaries, _ = built
    pages = pdf_text(out / "report.pdf").split("\f")
    assert "smoke" in pages[0] and "git revision" in pages[0]
    assert "2.5 s wall-clock over 1 jobs" in pages[0] and "Contents" in pages[0]
    tail = "\f".join(pages[next(i for i, p in enumerate(pages) if "Appendix D: run facts" in p):])
    assert "3 s reported" in tail and "Package versions" in tail
    assert "weasyprint" in tail and "casadi" in tail


def test_executive_summary_on_page_2_counts_primary_rows(built):
    tmp, out, context, summaries, _ = built
    pages = pdf_text(out / "report.pdf").split("\f")
    page = pages[1]
    assert "Executive summary" in page and "Executive summary" not in pages[2]
    ex = context["executive"]
    assert [line["name"] for line in ex["lines"]] == ["apple_pick", "fmu_check"]
    apple = ex["lines"][0]
    # one primary row (the cycle time, differs): its numbers and the first clause of its note
    assert apple["counts"]["differs"] == 1 and apple["n_primary"] == 1 and apple["n_rows"] == 4
    assert apple["keys"][0]["paper"] == "7.59" and apple["keys"][0]["ours"] in page
    assert apple["reason"] == "slower joints" and "slower joints" in page


def test_every_row_in_the_appendix_grouped_by_study(built):
    tmp, out, context, summaries, _ = built
    pages = pdf_text(out / "report.pdf").split("\f")
    overview = next(p for p in pages[1:] if "Appendix: every headline row" in p)
    assert "✗ differs" in overview and "✓ agrees" in overview and "○ beyond" in overview
    assert "? no tolerance" in overview  # a published value without a stated tolerance
    assert [g["name"] for g in context["grouped"]] == ["apple_pick", "fmu_check"]
    rows = [r for s in summaries.values() for r in s["headline"]]
    assert context["overview"]["counts"] == {"agrees": 1, "differs": 1, "beyond": 2, "no tolerance": 1}
    assert len(context["overview"]["rows"]) == len(rows)


def test_assumptions_and_details_printed_once_in_the_appendix(built):
    tmp, out, context, summaries, _ = built
    text = " ".join(pdf_text(out / "report.pdf", layout=False).split())
    assert text.count("assumption of apple_pick") == 1
    assert text.count("nested.a") == 2  # once per study, in Appendix C


def test_closing_table_lists_paper_notes_and_assumptions(built):
    tmp, out, context, summaries, config = built
    notes = load_paper_notes(config["report"]["paper_notes"])["notes"]
    text = " ".join(pdf_text(out / "report.pdf", layout=False).split())
    assert "assumption of apple_pick" in text
    # the notes of the studies this report shows (every one in a full run), not of studies left out
    shown = {s["name"].split("/")[0] for s in context["studies"]}
    assert context["notes"] == [n for n in notes if n["study"] in shown] != []
    assert " ".join(context["notes"][0]["issue"].split()[:6]) in text
    assert "tomato_harvest" not in shown and "left-handed frame" not in text  # a tomato_harvest note


def test_repository_paper_notes_cover_every_paper():
    data = load_paper_notes(ROOT / "config" / "paper_notes.yaml")
    studies = {n["study"] for n in data["notes"]}
    assert {"tomato_harvest", "tomato_prune", "apple_pick", "vine_prune"} <= studies
    assert all(s in data["studies"] for s in studies)


def test_bad_paper_notes_name_file_and_field(tmp_path):
    bad = tmp_path / "notes.yaml"
    bad.write_text("notes:\n  - {study: x, issue: y}\n")
    with pytest.raises(ReportError, match=r"notes.yaml: field 'notes\[0\]'"):
        load_paper_notes(bad)


def test_caption_with_unknown_fields_is_an_error():
    with pytest.raises(ReportError, match="pipeline/reporting/captions/x.rst"):
        render_rst("{{ snakemake.params.n }}", "pipeline/reporting/captions/x.rst", {"seed": 1})


def test_report_config_is_validated(tmp_path):
    override = tmp_path / "bad.yaml"
    override.write_text("report:\n  significant_digits: 2\n")
    with pytest.raises(ConfigError, match=r"report.significant_digits.*>= 3"):
        load_config(ROOT / "config" / "config.yaml", override)


def test_path_patterns_match_like_snakemake(tmp_path):
    for rel in ("results/a/x/f.png", "results/a/y/f.png", "results/a/x/sub/f.png", "results/a/x/g.png"):
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text("")
    hits = match_pattern("results/a/{arm}/f.png", tmp_path)
    assert hits == [("results/a/x/f.png", {"arm": "x"}), ("results/a/y/f.png", {"arm": "y"})]
    assert match_pattern("results/a/{arm,y}/f.png", tmp_path) == [("results/a/y/f.png", {"arm": "y"})]
    assert pattern_regex("r/{a}/{a}.png").match("r/x/x.png") and not pattern_regex("r/{a}/{a}.png").match("r/x/y.png")
    assert match_pattern("results/a/x/g.png", tmp_path) == [("results/a/x/g.png", {})]


def test_numbers_and_differences():
    assert difference(7.59, 9.0) == pytest.approx((1.41, 100 * 1.41 / 7.59))
    assert difference(0.0, 0.5) == (0.5, None)
    assert difference(None, 3.0) == (None, None)
    assert format_number(None) == "–" and format_number(12) == "12"
    assert format_number(9.123456789, 6) == "9.12346"


def test_html_report_check_finds_missing_and_extra_files(tmp_path):
    manifest = tmp_path / "figures.json"
    manifest.write_text(json.dumps({"studies": [], "patterns": [{"path": "r/{x}.png", "n_files": 1}],
                                    "figures": [{"path": "r/a.png"}, {"path": "r/b.png"}]}))
    html = tmp_path / "report.html"
    html.write_text('{"r/a.png": {"name": "a.png", "filename": "a.png"}, '
                    '"r/c.png": {"name": "c.png", "filename": "c.png"}}')
    problems = check_html_report(html, manifest)
    assert len(problems) == 2 and "r/b.png is missing" in problems[0] and "r/c.png" in problems[1]


def test_summary_of_another_run_is_flagged(built):
    tmp, out, context, summaries, config = built
    from pipeline.reporting.pdf import build_context
    other = {"apple_pick": dict(summaries["apple_pick"], config="full")}
    ctx = build_context(config=config, figures=[], summaries=other, notes={"studies": {}, "notes": []},
                        runtime={"total_s": 0.0, "n_jobs": 0, "per_rule": {}, "cpu_total_s": 0.0,
                                 "cpu_per_rule": {}}, revision="x", workflow_html="")
    assert [s["stale"] for s in ctx["studies"]] == [True]
    assert [s["stale"] for s in context["studies"]] == [False, False]


def test_wide_tables_fit_the_page(tmp_path):
    from pipeline.reporting.pdf import read_table
    wide = tmp_path / "wide.csv"
    header = ",".join(f"c{j}" for j in range(12))
    wide.write_text(header + "\n" + "\n".join(",".join(str(i * 100 + j) for j in range(12)) for i in range(3)))
    t = read_table(wide, max_columns=8)
    (block,) = t["blocks"]  # 3 records: transposed, one column per record
    assert block["columns"] == ["column", "row 1", "row 2", "row 3"]
    assert [c["text"] for c in block["rows"][5]] == ["c5", "5", "105", "205"]
    long = tmp_path / "long.csv"
    long.write_text(header + "\n" + "\n".join(",".join(str(i * 100 + j) for j in range(12)) for i in range(50)))
    t = read_table(long, max_rows=40, max_columns=8)
    assert [b["columns"][0] for b in t["blocks"]] == ["c0", "c0"]  # first column repeated per group
    assert sum(len(b["columns"]) - 1 for b in t["blocks"]) == 11 and max(len(b["columns"]) for b in t["blocks"]) <= 8
    assert t["n_rows"] == 50 and t["n_shown"] == 40 and all(len(b["rows"]) == 40 for b in t["blocks"])


def test_run_facts_give_wall_and_cpu_time_per_rule(built, tmp_path):
    from pipeline.reporting.pdf import benchmark_runtime
    tmp, out, context, summaries, config = built
    assert context["runtime"]["cpu_per_rule"] == {"fk_check": 1.75}
    text = " ".join(pdf_text(out / "report.pdf").split())
    assert "fk_check 2.5 s (CPU 1.75 s)" in text and "CPU time 1.75 s over all jobs" in text
    b = tmp_path / "benchmarks" / "r"
    b.mkdir(parents=True)
    (b / "a.tsv").write_text("s\tcpu_time\n3.0\t2.0\n")
    (b / "b.tsv").write_text("s\tcpu_time\n1.0\tNA\n")       # a job Snakemake measured no CPU time of
    rt = benchmark_runtime(tmp_path / "benchmarks")
    assert rt["per_rule"] == {"r": 4.0} and rt["cpu_per_rule"] == {"r": 2.0} and rt["cpu_total_s"] == 2.0


def test_a_count_prints_as_a_whole_number():
    from pipeline.reporting.overview import row_view

    assert row_view({"quantity": "trajectories passed", "unit": "count", "paper": None, "ours": 14.0})["ours"] == "14"
    assert row_view({"quantity": "mean error", "unit": "m", "paper": None, "ours": 14.0})["ours"] == "14.00"


def test_sweep_cases_go_to_their_appendix_with_their_fmu_figures(tmp_path):
    """A design sweep's cases (details.sweep) are printed in full in an appendix after the paper
    notes, each with its own FMU-check figures; the main body keeps the other studies."""
    for name, sweep in (("codesign/sweet_pepper", None), ("codesign/pep__z_800", {"name": "pep", "values": {"z": 800}})):
        write_summary(tmp_path / "results" / name / "summary.json", study=name, config_name="smoke", seed=7,
                      runtime_s=1.0, headline=[Headline("targets", "-", None, 12, primary=True)],
                      details={"sweep": sweep} if sweep else {}, assumptions=[], method=f"Method of {name}.")
    for case in ("codesign_sweet_pepper", "codesign_pep__z_800"):
        _figure(tmp_path / "results" / "fmu_check" / case / "joints.png")
    captions = tmp_path / "pipeline" / "reporting" / "captions"
    captions.mkdir(parents=True)
    (captions / "joints.rst").write_text("Joints of {{ snakemake.wildcards.study }}.\n")
    figures = [dict(path="results/fmu_check/{study}/joints.png", caption="pipeline/reporting/captions/joints.rst",
                    category="fmu_check", subcategory="joint angles", labels={"study": "{study}"})]
    config = _config(tmp_path)
    out = tmp_path / "results" / "report"
    ctx = build_report(config=config, figures=figures, root=tmp_path, results=tmp_path / "results",
                       paper_notes=config["report"]["paper_notes"], pdf=out / "report.pdf",
                       html=out / "report_pdf.html", manifest=out / "figures.json")
    assert [s["name"] for s in ctx["sweep_cases"]] == ["codesign/pep__z_800"]
    assert "codesign/pep__z_800" not in [s["name"] for s in ctx["studies"]]
    fmu = next(s for s in ctx["studies"] if s["name"] == "fmu_check")
    assert [f["wildcards"]["study"] for _, figs in fmu["steps"] for f in figs] == ["codesign_sweet_pepper"]
    case = ctx["sweep_cases"][0]
    assert [(step, f["wildcards"]["study"]) for step, figs in case["steps"] for f in figs] == \
        [("FMU check: joint angles", "codesign_pep__z_800")]
    text = pdf_text(out / "report.pdf")
    # no paper study in this run: no paper-inconsistencies section; the appendix after the main body
    assert "Paper inconsistencies and how we handled them" not in text
    main = text.find("Method of codesign/sweet_pepper.")
    appendix = text.find("Appendix: design-sweep cases", main)    # the heading (the contents list it first)
    assert 0 < main < appendix < text.find("Method of codesign/pep__z_800.")
    layout = json.loads((out / "figures.json").read_text())["pdf_layout"]["sections"]
    first = {s["id"]: s["first_page"] for s in layout}
    assert first["study-codesign-pep__z_800"] == first["appendix-sweeps"]  # the first case on the heading's page
    manifest = json.loads((out / "figures.json").read_text())
    assert "codesign/pep__z_800" in manifest["studies"] and "codesign/pep__z_800" in manifest["summaries"]
    assert parse_report_html(out / "report_pdf.html").sections[-1] == "codesign/pep__z_800"
