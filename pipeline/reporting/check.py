"""Checks that the two reports show what the workflow computed.

- every figure registered with ``figure()`` (listed in ``results/report/figures.json`` by
  the report_pdf rule) is in Snakemake's HTML report, and nothing else is;
- the PDF has one section per study that ran, and every number of its paper-versus-ours
  tables equals the one in ``results/<study>/summary.json``;
- every design sweep's atlas table equals its cases' summaries (:mod:`pipeline.reporting.atlas`).

Run after ``snakemake --report``:  ``python -m pipeline.reporting.check [results]``
(exit 1 and one line per problem when a check fails).
"""
from __future__ import annotations

import json
import re
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path
from typing import Any, Iterable, Mapping

from pipeline.reporting.atlas import check_run_atlases
from pipeline.reporting.pdf import difference, load_summaries
from pipeline.core.io import read_json

# Snakemake's HTML report keeps its results as JSON: "<path>": {"name": ..., "filename": ...
_HTML_RESULT = re.compile(r'"([^"{}]+)": \{"name": "[^"]*", "filename": ')


def html_report_files(html: str | Path) -> set[str]:
    """Paths of the results embedded in a Snakemake HTML report."""
    return set(_HTML_RESULT.findall(Path(html).read_text(errors="replace")))


def check_html_report(html: str | Path, manifest: str | Path) -> list[str]:
    """Problems: registered figures missing from the HTML report, or extra files in it."""
    m = read_json(manifest)
    # tables are in the HTML report as their HTML page (pipeline/rules/tables.smk)
    registered = {f["path"] + (".html" if f.get("kind") == "table" else "") for f in m["figures"]}
    found = html_report_files(html)
    problems = [f"{html}: registered figure {p} is missing" for p in sorted(registered - found)]
    problems += [f"{html}: {p} is in the HTML report but not registered with figure() "
                 "(so not in the PDF)" for p in sorted(found - registered)]
    problems += [f"{manifest}: registered pattern {p['path']} matched no file"
                 for p in m.get("patterns", []) if p["n_files"] == 0]
    return problems


class _Tables(HTMLParser):
    # Collects the study sections and the numeric cells of their headline tables.
    def __init__(self) -> None:
        super().__init__()
        self.sections: list[str] = []
        self.cells: dict[str, list[list[dict[str, str]]]] = {}
        self._table: str | None = None
        self._cell: dict[str, str] | None = None

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = {k: v or "" for k, v in attrs}
        if tag == "section" and "study" in a.get("class", "").split():
            self.sections.append(a["data-study"])
        elif tag == "table" and "headline" in a.get("class", "").split():
            self._table = a["data-study"]
            self.cells[self._table] = []
        elif tag == "tr" and self._table is not None:
            self.cells[self._table].append([])
        elif tag == "td" and self._table is not None and "data-field" in a:
            self._cell = {"field": a["data-field"], "value": a["data-value"], "text": ""}

    def handle_data(self, data: str) -> None:
        if self._cell is not None:
            self._cell["text"] += data

    def handle_endtag(self, tag: str) -> None:
        if tag == "td" and self._cell is not None and self._table is not None:
            self.cells[self._table][-1].append(self._cell)
            self._cell = None
        elif tag == "table":
            self._table = None


def parse_report_html(html: str | Path) -> _Tables:
    """Study sections and headline cells of the PDF's HTML source."""
    p = _Tables()
    p.feed(Path(html).read_text())
    return p


def expected_cells(summary: Mapping[str, Any]) -> list[dict[str, Any]]:
    """paper, ours and difference of each headline row from the JSON, with their print."""
    from pipeline.reporting.overview import row_view

    out = []
    for h in summary["headline"]:
        d, _ = difference(h["paper"], h["ours"])
        view = row_view(h)
        out.append({"paper": (h["paper"], view["paper"]), "ours": (h["ours"], view["ours"]),
                    "diff": (d, view["diff"])})
    return out


def check_pdf_tables(report_html: str | Path, summaries: Mapping[str, Mapping[str, Any]],
                     digits: int) -> list[str]:
    """Problems: headline tables whose numbers differ from the summaries (value and print)."""
    parsed = parse_report_html(report_html)
    problems = [f"{report_html}: no section for study {s}" for s in summaries if s not in parsed.sections]
    for study, summary in summaries.items():
        rows = [r for r in parsed.cells.get(study, []) if r]
        want = expected_cells(summary)
        if len(rows) != len(want):
            problems.append(f"{report_html}: {study}: {len(rows)} headline rows, summary.json has {len(want)}")
            continue
        for i, (row, exp) in enumerate(zip(rows, want)):
            for cell in row:
                v, shown = exp[cell["field"]]
                if json.loads(cell["value"]) != v or cell["text"].strip() != shown:
                    problems.append(f"{report_html}: {study} headline[{i}].{cell['field']}: table shows "
                                    f"{cell['text'].strip()} ({cell['value']}), summary gives {v} ({shown})")
    return problems


def pdf_text(pdf: str | Path, layout: bool = True) -> str:
    """Text of a PDF (pdftotext from poppler-utils).

    With ``layout`` table cells keep their columns (numbers stay whole words); without it
    the text comes in reading order, so a phrase wrapped inside a table cell stays together.
    """
    args = ["pdftotext"] + (["-layout"] if layout else []) + [str(pdf), "-"]
    return subprocess.run(args, capture_output=True, text=True, check=True, timeout=120).stdout


def check_pdf_text(pdf: str | Path, manifest: str | Path, summaries: Mapping[str, Mapping[str, Any]],
                   digits: int) -> list[str]:
    """Problems: studies or headline numbers that the printed PDF does not show."""
    text = pdf_text(pdf)
    words = set(text.split())
    studies = read_json(manifest)["studies"]
    problems = [f"{pdf}: no section for study {s}" for s in studies if s not in words]
    for study, summary in summaries.items():
        for i, exp in enumerate(expected_cells(summary)):
            for k in ("paper", "ours"):
                v, shown = exp[k]
                if v is not None and shown not in words:
                    problems.append(f"{pdf}: {study} headline[{i}].{k} = {shown} not printed")
    return problems


MIN_FONT_PT = 7.0  # smallest legible text of a printed figure
MIN_INK_FRACTION = 0.10  # a page whose content spans less of the text area is near-empty


def check_figure_fonts(manifest: str | Path, min_pt: float = MIN_FONT_PT) -> list[str]:
    """Problems: printed figures whose smallest text is below ``min_pt`` at print size."""
    problems = []
    for f in read_json(manifest)["figures"]:
        if f.get("kind") != "image" or not f["path"].lower().endswith(".png"):
            continue
        pt = f.get("font_pt")
        if pt is None:
            problems.append(f"{f['path']}: no font record (save figures with pipeline.core.plotting.save)")
        elif pt < min_pt - 0.01:  # the font record has two decimals
            problems.append(f"{f['path']}: smallest text prints at {pt:.1f} pt (printed {f['width_mm']:.0f} mm wide); "
                            f"at least {min_pt:g} pt needed: a smaller figure size or larger fonts")
    return problems


def page_ink(pdf: str | Path, dpi: int = 20) -> list[float]:
    """Per page, the share of the text area's height spanned by its content (0-1): from
    the first to the last row that holds any ink.

    Pages are rendered with pdftoppm; the running header and footer bands are left out.
    """
    import tempfile

    import numpy as np
    from PIL import Image

    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run(["pdftoppm", "-gray", "-r", str(dpi), str(pdf), f"{tmp}/p"], check=True, timeout=300)
        shares = []
        for png in sorted(Path(tmp).glob("p-*.pgm"), key=lambda q: int(q.stem.split("-")[-1])):
            a = np.asarray(Image.open(png), dtype=float)
            band = int(round(a.shape[0] * 16 / 297))  # 16 mm of an A4 page: header and footer
            body = a[band:-band, :]
            rows = np.flatnonzero((body < 200).any(axis=1))
            shares.append(float(rows[-1] - rows[0] + 1) / body.shape[0] if rows.size else 0.0)
        return shares


def check_pdf_pages(pdf: str | Path, min_ink: float = MIN_INK_FRACTION) -> list[str]:
    """Problems: near-empty pages (content over less than ``min_ink`` of the text area)."""
    return [f"{pdf}: page {i + 1} is near-empty ({100 * s:.0f} % of the text area holds content)"
            for i, s in enumerate(page_ink(pdf)) if s < min_ink]


EXEC_TITLE = "Executive summary"


def check_executive_page(pdf: str | Path) -> list[str]:
    """Problems: the executive summary not on page 2, or running over more than that page (the
    pages whose running header names it; pdftotext, one page at a time)."""
    text = pdf_text(pdf)
    pages = text.split("\f")
    heads = [next((ln.strip() for ln in page.splitlines() if ln.strip()), "") for page in pages]
    on = [i + 1 for i, h in enumerate(heads) if h == EXEC_TITLE]
    if not on:
        return [f"{pdf}: no page headed '{EXEC_TITLE}'"]
    problems = []
    if on[0] != 2:
        problems.append(f"{pdf}: the executive summary starts on page {on[0]}, not page 2 (the title page runs over)")
    if len(on) > 1:
        problems.append(f"{pdf}: the executive summary runs over {len(on)} pages ({on[0]}-{on[-1]}); it must fit one")
    return problems


def check_figure_layout(manifest: str | Path) -> list[str]:
    """Problems: printed figures whose texts overlap, whose legend hides data, or whose data
    fill a sliver of the axes (the layout record pipeline.core.plotting.save stores in the PNG)."""
    problems = []
    for f in read_json(manifest)["figures"]:
        if f.get("kind") != "image" or not f["path"].lower().endswith(".png"):
            continue
        rec = f.get("layout")
        if rec is None:
            problems.append(f"{f['path']}: no layout record (save figures with pipeline.core.plotting.save)")
            continue
        problems += [f"{f['path']}: texts overlap: {o}" for o in rec.get("overlaps", [])]
        problems += [f"{f['path']}: legend covers data: {o}" for o in rec.get("legend_over_data", [])]
        problems += [f"{f['path']}: near-empty figure: {o}" for o in rec.get("near_empty", [])]
    return problems


def check_pdf_width(manifest: str | Path, pdf: str | Path | None = None) -> list[str]:
    """Problems: tables and images wider than the text block (the PDF's layout record written
    when weasyprint laid it out), and printed words that pass the right margin (pdftotext)."""
    layout = read_json(manifest).get("pdf_layout")
    if layout is None:
        return [f"{manifest}: no pdf_layout record (built by pipeline.reporting.pdf.build_report)"]
    problems = [f"page {o['page']}: {o['what']} is {o['over_mm']:g} mm wider than the text block"
                for o in layout.get("overflow", [])]
    if pdf is not None:
        problems += [f"{pdf}: {w}" for w in words_past_margin(pdf)]
    return problems


RIGHT_MARGIN_PT = 20 / 25.4 * 72  # report.css @page margin
MARGIN_SLACK_PT = 2.0


def words_past_margin(pdf: str | Path) -> list[str]:
    """Words of the PDF that end right of the text block (pdftotext -bbox): one line per page."""
    import xml.etree.ElementTree as ET

    out = subprocess.run(["pdftotext", "-bbox", str(pdf), "-"], capture_output=True, text=True, check=True,
                         timeout=300).stdout
    out = re.sub(r"<!DOCTYPE[^>]*>", "", out)
    root = ET.fromstring(re.sub(r'\sxmlns="[^"]+"', "", out, count=1))
    found = []
    for n, page in enumerate(root.iter("page"), 1):
        edge = float(page.get("width")) - RIGHT_MARGIN_PT + MARGIN_SLACK_PT
        words = [w.text or "" for w in page.iter("word") if float(w.get("xMax")) > edge]
        if words:
            found.append(f"page {n}: {len(words)} words pass the right margin ({' '.join(words[:4])[:80]})")
    return found


# Python reprs that must never reach a page: float noise, dicts, numpy scalars and arrays.
FLOAT_NOISE_DIGITS = 16  # significant digits of a float's repr noise (55.50000000000001: 16)
REPR_PATTERNS = {
    # a float printed with its binary noise: 16-17 significant digits with a run of 0s or 9s
    # (a number deliberately printed to 15 digits, 0.500000000000001, is not noise)
    "float noise": re.compile(r"(?<![\d.])(?=(?:0\.0*)?[1-9](?:\.?\d){15})\d+\.\d*?(?:0{6,}[1-9]|9{6,}\d)\d?\b"),
    "dict": re.compile(r"\{\s*'[^'\n]{1,60}'\s*:"),
    "numpy": re.compile(r"\b(?:np\.\w+\(|array\(\[|float64\()"),
}


def python_reprs(text: str) -> list[str]:
    """Python reprs in printed text: one line per hit (kind and the text around it)."""
    out = []
    for kind, rx in REPR_PATTERNS.items():
        for m in rx.finditer(text):
            ctx = " ".join(text[max(0, m.start() - 30):m.end() + 30].split())
            out.append(f"{kind}: ...{ctx}...")
    return out


def check_no_repr(pdf: str | Path, html_pages: Iterable[str | Path] = ()) -> list[str]:
    """Problems: Python reprs in the PDF's text or in the HTML pages' visible text."""
    problems = [f"{pdf}: Python repr printed: {h}" for h in python_reprs(pdf_text(pdf, layout=False))]
    for page in html_pages:
        problems += [f"{page}: Python repr shown: {h}" for h in python_reprs(_visible_text(Path(page).read_text()))]
    return problems


def check_html_params(html: str | Path) -> list[str]:
    """Problems: rule parameters of Snakemake's HTML report shown as Python reprs (bin/run
    rewrites them with pipeline.reporting.html_params)."""
    from pipeline.reporting.html_params import _PARAMS

    text = Path(html).read_text(errors="replace")
    bad = [json.loads(m.group(1)) for m in _PARAMS.finditer(text)]
    bad = [b for b in bad if python_reprs(b) or re.search(r"[{\[]\s*'", b)]
    return [f"{html}: {len(bad)} results show their rule parameters as Python reprs "
            f"(run python -m pipeline.reporting.html_params): {bad[0][:80]}"] if bad else []


def _visible_text(html: str) -> str:
    html = re.sub(r"(?is)<(script|style)[^>]*>.*?</\1>", " ", html)
    return re.sub(r"<[^>]+>", " ", html)


def check_reports(results: str | Path = "results", digits: int | None = None) -> list[str]:
    """All checks on ``<run folder>/report/``; the digits come from the manifest by default."""
    rep = Path(results) / "report"
    manifest = rep / "figures.json"
    digits = digits or read_json(manifest)["significant_digits"]
    # the summaries the report was built from (a run of some studies: config `studies`)
    only = read_json(manifest).get("summaries")
    summaries = load_summaries(results, only=only)
    return (check_html_report(rep / "report.html", manifest)
            + check_pdf_tables(rep / "report_pdf.html", summaries, digits)
            + check_pdf_text(rep / "report.pdf", manifest, summaries, digits)
            + check_figure_fonts(manifest)
            + check_figure_layout(manifest)
            + check_pdf_width(manifest, rep / "report.pdf")
            + check_no_repr(rep / "report.pdf", [p for p in (rep / "overview_table.html",) if p.exists()])
            + check_html_params(rep / "report.html")
            + check_pdf_pages(rep / "report.pdf")
            + check_executive_page(rep / "report.pdf")
            + check_run_atlases(results))  # each design sweep's atlas against its cases' summaries


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    problems = check_reports(args[0] if args else "results")
    for p in problems:
        print(p)
    print(f"[report_check] {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
