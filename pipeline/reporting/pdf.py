"""The PDF report: every study's summary, figures and captions on printable pages.

Built generically from what the workflow registered and wrote, so a new study appears
without touching this module:

- the figures and tables registered with ``figure()`` (``FIGURES`` in
  pipeline/rules/common.smk; path patterns may hold wildcards, matched here against
  the files on disk),
- every ``results/<study>/summary.json`` (shape: pipeline/core/summary.py),
- ``config/paper_notes.yaml`` (the papers and the inconsistencies found in them),
- the benchmark files of every job (``results/benchmarks/**/*.tsv``) for the runtime.

The page content is an HTML document rendered from a Jinja2 template
(pipeline/reporting/templates/) and printed to PDF with weasyprint.
"""
from __future__ import annotations

import csv
import datetime as dt
import json
import logging
import math
import platform
import re
import subprocess
import warnings
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Any, Iterable, Mapping

import jinja2

from pipeline.core.summary import PACKAGES
from pipeline.core.yamlio import YamlFileError, load_yaml
from pipeline.core.io import read_json

log = logging.getLogger("pipeline.reporting.pdf")

TEMPLATES = Path(__file__).resolve().parent / "templates"
REPORT_PACKAGES = PACKAGES + ("weasyprint", "jinja2", "docutils", "pyyaml")
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".svg")
TABLE_SUFFIXES = (".csv", ".tsv")
TEXT_WIDTH_MM = 170.0  # A4 minus the margins of report.css
DEFAULT_DPI = 200.0  # pipeline.core.plotting.save


class ReportError(ValueError):
    """Invalid report input; the message names the file and the field."""


# --- numbers ---------------------------------------------------------------------------


def format_number(x: Any, digits: int = 6) -> str:
    """A number as printed in the report: ``digits`` significant digits, '–' for none."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    if isinstance(x, bool):
        return str(x)
    if isinstance(x, int):
        return str(x)
    return f"{float(x):.{digits}g}"


def difference(paper: float | None, ours: float | None) -> tuple[float | None, float | None]:
    """Ours minus the paper's value (same unit) and relative to |paper| in percent."""
    if paper is None or ours is None:
        return None, None
    d = float(ours) - float(paper)
    return d, (100.0 * d / abs(float(paper)) if paper != 0 else None)


def headline_rows(summary: Mapping[str, Any], digits: int = 6) -> list[dict[str, Any]]:
    """Rows of the paper-versus-ours table of one summary: values and printed strings.

    Printed as in the overview (pipeline.reporting.overview.row_view): the paper's precision,
    percentage points for percentages, the verdict as a mark.
    """
    from pipeline.reporting.overview import row_view

    rows, reasons = [], tolerance_notes(summary)
    for h in summary.get("headline", []):
        d, _ = difference(h.get("paper"), h.get("ours"))
        view = row_view(h)
        reason = h.get("tolerance_reason", "")
        rows.append({"quantity": h.get("quantity", ""), "unit": h.get("unit", ""),
                     "note": h.get("note", ""), "values": {"paper": h.get("paper"), "ours": h.get("ours"), "diff": d},
                     "text": {k: view[k] for k in ("paper", "ours", "diff")},
                     "mark": view["mark"], "verdict": view["verdict"], "cls": view["cls"],
                     "primary": bool(h.get("primary")),
                     "tolerance": view.get("tolerance", ""), "tolerance_reason": reason,
                     "tolerance_ref": reasons.index(reason) + 1 if reason in reasons else None})
    return rows


def tolerance_notes(summary: Mapping[str, Any]) -> list[str]:
    """The distinct tolerance reasons of a summary's rows, in order of first use: printed once
    below the study's table, each row refers to its number."""
    out: list[str] = []
    for h in summary.get("headline", []):
        r = h.get("tolerance_reason", "")
        if r and r not in out:
            out.append(r)
    return out


# --- summaries -------------------------------------------------------------------------


def load_summaries(results: str | Path, only: Iterable[str | Path] | None = None) -> dict[str, dict[str, Any]]:
    """Every ``<study>/summary.json`` of a run folder, keyed by study folder name, and
    every case of a study with cases (``codesign/<case>/summary.json``, key "codesign/<case>").

    ``only``: the summary files of what the run builds (paths, or keys as above), so that a
    summary left by an earlier run of another selection (config ``studies``) is not read.
    """
    out = {}
    found = list(Path(results).glob("*/summary.json"))
    found += [f for f in Path(results).glob("*/*/summary.json")
              if f.parents[1].name not in ("logs", "benchmarks", "report", "_build")]
    if only is not None:
        keep = {Path(str(k)).parent.as_posix() if str(k).endswith("summary.json") else str(k) for k in only}
        keep = {k[len(str(results)) + 1:] if k.startswith(f"{Path(results).as_posix()}/") else k for k in keep}
        found = [f for f in found if f.parent.relative_to(results).as_posix() in keep]
    for f in sorted(found):
        try:
            data = read_json(f)
        except ValueError as exc:
            raise ReportError(f"{f}: not valid JSON ({exc})") from None
        if not isinstance(data, dict) or not isinstance(data.get("headline", []), list):
            raise ReportError(f"{f}: field 'headline' must be a list of rows (see pipeline/core/summary.py)")
        out[f.parent.relative_to(results).as_posix()] = data
    return out


def detail_rows(details: Mapping[str, Any], digits: int = 6, limit: int = 40) -> list[tuple[str, str]]:
    """Scalar entries of ``details`` (nested keys joined by '.'), printed; 'method' and
    'alerts' left out. Short lists of scalars print as one comma-separated cell."""
    from pipeline.reporting.overview import format_sig

    rows: list[tuple[str, str]] = []

    def text(v: Any) -> str:
        if isinstance(v, bool) or v is None or isinstance(v, int):
            return "–" if v is None else str(v)
        return format_sig(float(v), min(digits, 4)) if isinstance(v, float) else str(v)

    def walk(prefix: str, value: Any) -> None:
        if isinstance(value, Mapping):
            for k, v in value.items():
                walk(f"{prefix}.{k}" if prefix else str(k), v)
        elif isinstance(value, (int, float, bool)) or value is None:
            rows.append((prefix, text(value)))
        elif isinstance(value, str) and len(value) <= 120:
            rows.append((prefix, value))
        elif isinstance(value, list) and 0 < len(value) <= 8 and all(
                isinstance(v, (int, float, str, bool)) or v is None for v in value):
            rows.append((prefix, ", ".join(text(v) for v in value)))

    walk("", {k: v for k, v in details.items() if k not in ("method", "alerts")})
    return rows[:limit]


# --- figures ---------------------------------------------------------------------------


_WILDCARD = re.compile(r"\{\s*(\w+)\s*(?:,\s*((?:[^{}]|\{[^{}]*\})*))?\}")


def pattern_regex(pattern: str) -> re.Pattern[str]:
    """Regex of a Snakemake path pattern; ``{name}`` matches like Snakemake's default."""
    out, pos, seen = [], 0, set()
    for m in _WILDCARD.finditer(pattern):
        out.append(re.escape(pattern[pos:m.start()]))
        name, constraint = m.group(1), m.group(2)
        out.append(f"(?P={name})" if name in seen else f"(?P<{name}>{constraint or '[^/]+'})")
        seen.add(name)
        pos = m.end()
    out.append(re.escape(pattern[pos:]))
    return re.compile("".join(out) + r"\Z")


def match_pattern(pattern: str, root: str | Path) -> list[tuple[str, dict[str, str]]]:
    """Files under ``root`` matching a path pattern: (relative path, wildcard values)."""
    root = Path(root)
    prefix = pattern.split("{", 1)[0]
    if prefix == pattern:
        return [(pattern, {})] if (root / pattern).is_file() else []
    base = root / prefix.rsplit("/", 1)[0] if "/" in prefix else root
    rx = pattern_regex(pattern)
    hits = []
    for f in sorted(base.rglob("*")) if base.is_dir() else []:
        rel = f.relative_to(root).as_posix()
        m = rx.match(rel)
        if m and f.is_file():
            hits.append((rel, m.groupdict()))
    return hits


class Wildcards(dict):
    """Wildcard values with attribute access, like ``snakemake.wildcards``."""

    def __getattr__(self, name: str) -> str:
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None


@dataclass(frozen=True)
class _Snakemake:
    config: Mapping[str, Any]
    wildcards: Wildcards = field(default_factory=Wildcards)


def render_rst(text: str, source: str, config: Mapping[str, Any],
               wildcards: Mapping[str, str] | None = None, whole: bool = False) -> str:
    """A caption: Jinja2 (``snakemake.config``, ``snakemake.wildcards``), then RST to HTML.

    As Snakemake's own report does it, so one caption file serves both reports.
    """
    from docutils.core import publish_parts

    try:
        text = jinja2.Template(text, undefined=jinja2.StrictUndefined).render(
            snakemake=_Snakemake(config, Wildcards(wildcards or {})))
    except jinja2.TemplateError as exc:
        raise ReportError(f"{source}: caption template fails for the PDF "
                          f"(only snakemake.config and snakemake.wildcards exist there): {exc}") from None
    with warnings.catch_warnings():  # writer_name, as Snakemake's report uses it
        warnings.simplefilter("ignore", PendingDeprecationWarning)
        # No file insertion: the HTML report's front page pulls the overview fragment in
        # with ``.. raw:: html :file:``; the PDF prints its own overview section instead.
        parts = publish_parts(text, writer_name="html",
                              settings_overrides={"report_level": 5, "halt_level": 5,
                                                  "file_insertion_enabled": False})
    return parts["html_body" if whole else "body"]


MAX_IMAGE_HEIGHT_MM = 205.0  # figure img max-height in report.css


def png_text(path: str | Path) -> dict[str, str]:
    """The text chunks (tEXt, zTXt, iTXt) of a PNG, read from its chunk list without decoding
    the image (Pillow's ``Image.text`` decodes every pixel first: the report read its 130
    figures' records at two decodes each)."""
    import struct
    import zlib

    out: dict[str, str] = {}
    with open(path, "rb") as fh:
        if fh.read(8) != b"\x89PNG\r\n\x1a\n":
            return out
        while True:
            head = fh.read(8)
            if len(head) < 8:
                return out
            n, kind = struct.unpack(">I4s", head)
            if kind == b"IDAT" or kind == b"IEND":
                fh.seek(n + 4, 1)
                if kind == b"IEND":
                    return out
                continue
            data = fh.read(n)
            fh.seek(4, 1)  # CRC
            try:
                if kind == b"tEXt":
                    key, _, value = data.partition(b"\0")
                    out[key.decode("latin-1")] = value.decode("latin-1")
                elif kind == b"zTXt":
                    key, _, rest = data.partition(b"\0")
                    out[key.decode("latin-1")] = zlib.decompress(rest[1:]).decode("latin-1")
                elif kind == b"iTXt":
                    key, _, rest = data.partition(b"\0")
                    compressed, rest = rest[0], rest[2:]
                    _lang, _, rest = rest.partition(b"\0")
                    _tkey, _, value = rest.partition(b"\0")
                    out[key.decode("latin-1")] = (zlib.decompress(value) if compressed else value).decode("utf-8")
            except (zlib.error, UnicodeDecodeError, IndexError):
                continue  # a damaged chunk is not a record


def image_size_mm(path: str | Path) -> tuple[float, float]:
    """Native width and height of an image at its own resolution [mm]."""
    from PIL import Image

    with Image.open(path) as im:  # reads the header only
        dpi = float((im.info.get("dpi") or (DEFAULT_DPI,))[0]) or DEFAULT_DPI
        return im.size[0] / dpi * 25.4, im.size[1] / dpi * 25.4


def image_width_mm(path: str | Path, max_width_mm: float = TEXT_WIDTH_MM) -> float:
    """Printed width of an image: its own size, shrunk to fit the text width and the
    page height [mm]."""
    if Path(path).suffix.lower() == ".svg":
        return max_width_mm
    w, h = image_size_mm(path)
    return min(w, max_width_mm, w * MAX_IMAGE_HEIGHT_MM / h)


def print_font_pt(path: str | Path, printed_width_mm: float) -> float | None:
    """Smallest font of a PNG saved by pipeline.core.plotting.save at its printed width [pt];
    None when the file carries no font record."""
    from pipeline.core.plotting import MIN_FONT_KEY

    if Path(path).suffix.lower() != ".png":
        return None
    native = png_text(path).get(MIN_FONT_KEY)
    if native is None:
        return None
    return float(native) * printed_width_mm / image_size_mm(path)[0]


def figure_layout(path: str | Path) -> dict[str, list[str]] | None:
    """The layout record a PNG saved by pipeline.core.plotting.save carries (overlapping texts,
    legends over data, near-empty axes); None without one."""
    from pipeline.core.plotting import LAYOUT_KEY

    if Path(path).suffix.lower() != ".png":
        return None
    raw = png_text(path).get(LAYOUT_KEY)
    return None if raw is None else json.loads(raw)


def read_table(path: str | Path, digits: int = 6, max_rows: int = 40, max_columns: int = 8) -> dict[str, Any]:
    """A CSV/TSV table, cells printed like the headline numbers, cut at ``max_rows``.

    Returned as ``blocks`` that fit the page width: a table wider than ``max_columns``
    is printed transposed (one column per record) when it has few records, otherwise
    in column groups that each repeat its key columns (:func:`key_columns`), so that the
    rows of every group can be told apart.
    """
    path = Path(path)
    with path.open(newline="") as fh:
        rows = list(csv.reader(fh, delimiter="\t" if path.suffix == ".tsv" else ","))
    if not rows:
        return {"blocks": [], "n_rows": 0, "n_shown": 0}
    head = [{"text": c, "cls": ""} for c in rows[0]]
    body = [[_cell(c, digits) for c in r] for r in rows[1:max_rows + 1]]
    body = [r + [{"text": "", "cls": ""}] * (len(head) - len(r)) for r in body]
    _mark_contradictions(rows[0], body)
    out = {"n_rows": len(rows) - 1, "n_shown": len(body)}
    if len(head) <= max_columns:
        return out | {"blocks": [{"columns": rows[0], "rows": body, "keys": 1}]}
    if len(body) < max_columns:
        cols = ["column"] + [f"row {i + 1}" for i in range(len(body))]
        return out | {"blocks": [{"columns": cols, "transposed": True, "keys": 1,
                                  "rows": [[h] + [r[j] for r in body] for j, h in enumerate(head)]}]}
    keys = key_columns(rows[0], body)
    rest = [j for j in range(len(head)) if j not in keys]
    step = max(1, max_columns - len(keys))
    blocks = [{"columns": [rows[0][k] for k in keys] + [rows[0][j] for j in rest[i:i + step]],
               "rows": [[r[k] for k in keys] + [r[j] for j in rest[i:i + step]] for r in body], "keys": len(keys)}
              for i in range(0, len(rest), step)]
    return out | {"blocks": blocks}


MAX_KEY_COLUMNS = 3


def key_columns(header: list[str], body: list[list[dict[str, str]]]) -> list[int]:
    """Columns that name a row: the leading columns whose cells are text (not numbers or
    pass/fail marks), at most ``MAX_KEY_COLUMNS``; at least the first column."""
    keys = []
    for j in range(min(len(header), MAX_KEY_COLUMNS)):
        cells = [r[j] for r in body if j < len(r) and r[j]["text"]]
        if cells and all(c["cls"] == "" for c in cells):
            keys.append(j)
        else:
            break
    return keys or [0]


FAILURE_WORDS = re.compile(r"\b(fail\w*|beyond|exceed\w*|violat\w*|above the|over the limit|not met|collision)\b", re.I)
REASON_COLUMNS = ("reason", "reasons", "why", "note", "status", "trajectory_reason")
VERDICT_COLUMNS = ("passed", "trajectory_passed", "ok", "pass")  # the verdict a reason explains


def _mark_contradictions(header: list[str], body: list[list[dict[str, str]]]) -> None:
    # A row whose pass mark says passed while its reason column names a failure: the mark is
    # printed as "passed?" in the failure colour, never as a plain "passed" beside the reason.
    reasons = [j for j, h in enumerate(header) if h.strip().lower() in REASON_COLUMNS]
    verdicts = [j for j, h in enumerate(header) if h.strip().lower() in VERDICT_COLUMNS]
    for r in body:
        why = " ".join(r[j]["text"] for j in reasons if j < len(r))
        if why and FAILURE_WORDS.search(why) and not re.search(r"\b(ok|none)\b", why, re.I):
            for j in verdicts:
                if j < len(r) and r[j]["cls"] == "pass":
                    r[j]["cls"], r[j]["text"] = "fail", f"{r[j]['text']} (but: see reason)"


def _cell(text: str, digits: int) -> dict[str, str]:
    low = text.strip().lower()
    status = {"true": "pass", "pass": "pass", "passed": "pass", "ok": "pass",
              "false": "fail", "fail": "fail", "failed": "fail"}.get(low, "")
    try:
        value = int(text) if re.fullmatch(r"[+-]?\d+", text.strip()) else float(text)
    except ValueError:
        return {"text": literal_text(text, digits), "cls": status}
    if not math.isfinite(value) and low in ("nan", "inf", "-inf"):
        return {"text": "–", "cls": "num"}
    return {"text": format_number(value, digits), "cls": "num"}


def literal_text(text: str, digits: int = 4) -> str:
    """A cell that holds a Python or JSON list or dict (``[0.1, 0.30000000000000004]``,
    ``{'a': 1}``) printed as plain text with rounded numbers; other text unchanged."""
    import ast

    t = text.strip()
    if not t or t[0] not in "[({" or t[-1] not in "])}":
        return text
    try:
        value = ast.literal_eval(t)
    except (ValueError, SyntaxError, MemoryError, RecursionError):
        try:
            value = json.loads(t)
        except ValueError:
            return text

    def show(v: Any) -> str:
        if isinstance(v, bool) or v is None:
            return {True: "yes", False: "no", None: "–"}[v]
        if isinstance(v, (int, float)):
            return format_number(v, digits)
        if isinstance(v, Mapping):
            return "; ".join(f"{k}: {show(x)}" for k, x in v.items())
        if isinstance(v, (list, tuple)):
            return ", ".join(show(x) for x in v)
        return str(v)

    return show(value)


GRID_WIDTH_MM = 80.0  # figures of the appendix grid (report.appendix_categories)


def resolve_figures(figures: Iterable[Mapping[str, Any]], root: str | Path, config: Mapping[str, Any],
                    digits: int = 6, max_rows: int = 40) -> list[dict[str, Any]]:
    """Registered figures matched to files on disk, captions rendered, tables read, and
    each image's printed width and smallest printed font."""
    root = Path(root)
    grid_categories = set(config.get("report", {}).get("appendix_categories", []))
    out = []
    for fig in figures:
        caption_file = root / fig["caption"]
        try:
            caption = caption_file.read_text()
        except OSError as exc:
            raise ReportError(f"caption file {fig['caption']} of {fig['path']}: {exc}") from None
        only = fig.get("only") or {}  # wildcard -> the values this run produces (pipeline.workflow.selection)
        for rel, wc in match_pattern(fig["path"], root):
            if any(wc.get(k) not in set(v) for k, v in only.items()):
                continue
            labels = {k: _fill(str(v), wc) for k, v in (fig.get("labels") or {}).items()}
            entry = {"path": rel, "pattern": fig["path"], "category": _fill(fig["category"], wc),
                     "subcategory": _fill(fig["subcategory"], wc),
                     "labels": labels, "wildcards": wc, "kind": _kind(rel),
                     "caption": render_rst(caption, fig["caption"], config, wc)}
            if entry["kind"] == "image":
                entry["src"] = (root / rel).resolve().as_uri()
                width = GRID_WIDTH_MM if fig["category"] in grid_categories else TEXT_WIDTH_MM
                printed = image_width_mm(root / rel, width)
                entry["width_mm"] = round(printed, 1)
                entry["font_pt"] = print_font_pt(root / rel, printed)
                entry["layout"] = figure_layout(root / rel)
            elif entry["kind"] == "table":
                entry["table"] = read_table(root / rel, digits, max_rows)
            out.append(entry)
    return out


def _fill(label: str, wildcards: Mapping[str, str]) -> str:
    return _WILDCARD.sub(lambda m: wildcards.get(m.group(1), m.group(0)), label)


def _kind(path: str) -> str:
    suffix = Path(path).suffix.lower()
    return "image" if suffix in IMAGE_SUFFIXES else "table" if suffix in TABLE_SUFFIXES else "file"


# --- paper notes, run facts ------------------------------------------------------------


NOTE_FIELDS = {"study", "issue", "handling"}
STUDY_FIELDS = {"title", "paper", "lead"}  # lead: the text of a section that has figures and no summary


def load_paper_notes(path: str | Path) -> dict[str, Any]:
    """``config/paper_notes.yaml``: papers per study and inconsistencies, checked."""
    path = Path(path)
    try:
        data = load_yaml(path)
    except YamlFileError as exc:
        raise ReportError(str(exc)) from None
    if set(data) - {"studies", "notes"}:
        raise ReportError(f"{path}: top level must be a mapping with fields 'studies' and 'notes'")
    studies = data.get("studies") or {}
    for name, s in studies.items():
        if not isinstance(s, dict) or set(s) - STUDY_FIELDS:
            raise ReportError(f"{path}: field 'studies.{name}': allowed fields {sorted(STUDY_FIELDS)}")
    notes = data.get("notes") or []
    for i, n in enumerate(notes):
        if not isinstance(n, dict) or set(n) != NOTE_FIELDS or not all(isinstance(v, str) for v in n.values()):
            raise ReportError(f"{path}: field 'notes[{i}]': needs exactly the text fields {sorted(NOTE_FIELDS)}")
    return {"studies": studies, "notes": notes}


def benchmark_runtime(benchmarks: str | Path, exclude: Iterable[str] = ("report_pdf",)) -> dict[str, Any]:
    """Wall-clock and CPU time of every job from its Snakemake benchmark file [s], per rule
    (columns ``s`` and ``cpu_time``; a job without a CPU time, "NA", counts 0 CPU seconds)."""
    per_rule: dict[str, float] = {}
    cpu_rule: dict[str, float] = {}
    n_jobs = 0
    for f in sorted(Path(benchmarks).rglob("*.tsv")):
        rule = f.relative_to(benchmarks).parts[0]
        if rule in exclude:
            continue
        with f.open(newline="") as fh:
            for row in csv.DictReader(fh, delimiter="\t"):
                per_rule[rule] = per_rule.get(rule, 0.0) + float(row["s"])
                cpu_rule[rule] = cpu_rule.get(rule, 0.0) + _seconds(row.get("cpu_time"))
                n_jobs += 1
    return {"total_s": sum(per_rule.values()), "n_jobs": n_jobs, "per_rule": per_rule,
            "cpu_total_s": sum(cpu_rule.values()), "cpu_per_rule": cpu_rule}


def _seconds(value: str | None) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        return 0.0


def git_revision(root: str | Path) -> str:
    """``git describe --always --dirty`` of the workflow, or 'unknown' outside git."""
    try:
        out = subprocess.run(["git", "-C", str(root), "describe", "--always", "--dirty", "--abbrev=12"],
                             capture_output=True, text=True, check=True, timeout=30)
        return out.stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def package_versions(summaries: Mapping[str, Mapping[str, Any]]) -> list[tuple[str, str]]:
    """Package versions of this report and of every summary (all versions if they differ)."""
    seen: dict[str, set[str]] = {"python": {platform.python_version()}}
    for name in REPORT_PACKAGES:
        try:
            seen.setdefault(name, set()).add(metadata.version(name))
        except metadata.PackageNotFoundError:
            pass
    for s in summaries.values():
        for name, v in (s.get("versions") or {}).items():
            seen.setdefault(name, set()).add(str(v))
    return [(k, ", ".join(sorted(v))) for k, v in sorted(seen.items())]


# --- the document ----------------------------------------------------------------------


def order_studies(names: Iterable[str], order: Iterable[str]) -> list[str]:
    """Studies in the configured order, then the rest alphabetically."""
    names, order = set(names), list(order)
    return [s for s in order if s in names] + sorted(names - set(order))


CARDS_CATEGORY = "designed arms"  # category of the figures of rule design_card (pipeline/rules/report_designs.smk)


def build_context(*, config: Mapping[str, Any], figures: list[dict[str, Any]],
                  summaries: Mapping[str, Mapping[str, Any]], notes: Mapping[str, Any],
                  runtime: Mapping[str, Any], revision: str, workflow_html: str,
                  results: str | Path | None = None) -> dict[str, Any]:
    """Everything the template shows, as plain data."""
    from pipeline.reporting.overview import overview
    from pipeline.core.plotting import STUDY_COLOURS

    opts = config["report"]
    digits = opts["significant_digits"]
    appendix = set(opts.get("appendix_categories", []))
    # the designed-arm cards: their figures go to the cards section, not to a study section
    card_figs = [f for f in figures if f["category"] == CARDS_CATEGORY]
    figures = [f for f in figures if f["category"] != CARDS_CATEGORY]
    names = order_studies({f["category"] for f in figures} | set(summaries), opts["study_order"])
    # design-sweep cases: their sections (and their FMU-check figures) go to an appendix; the
    # sweep's atlas is their main view
    swept = {n for n in names if ((summaries.get(n) or {}).get("details") or {}).get("sweep")}
    fmu_key = {n.replace("/", "_"): n for n in swept}   # fmu_check/<codesign_case>/... of each
    moved = {id(f): fmu_key[v] for f in figures if f["category"] == "fmu_check"
             for v in f["wildcards"].values() if v in fmu_key}
    studies = []
    for name in names:
        s = summaries.get(name)
        figs = [f for f in figures if f["category"] == name and id(f) not in moved]
        figs += [{**f, "subcategory": f"FMU check: {f['subcategory']}"} for f in figures if moved.get(id(f)) == name]
        meta = notes["studies"].get(name) or notes["studies"].get(name.split("/")[0], {})
        studies.append({
            "name": name, "anchor": name.replace("/", "-"),
            "title": meta.get("title", name), "paper": meta.get("paper", ""), "lead": meta.get("lead", ""),
            "colour": STUDY_COLOURS.get(name.split("/")[0], "#333333"), "summary": s,
            "method": (s or {}).get("details", {}).get("method", "") if s else "",
            "stale": bool(s and s.get("config") != config["run_name"]),
            "headline": headline_rows(s, digits) if s else [],
            "tolerance_notes": tolerance_notes(s) if s else [],
            "details": detail_rows(s.get("details", {}), digits) if s else [],
            "steps": _group(figs), "appendix": name in appendix and not s, "swept": name in swept,
        })
    view = overview(summaries, opts["study_order"])
    for r in view["rows"]:
        r["anchor"] = r["study"].replace("/", "-")
    from pipeline.reporting.executive import executive, grouped_rows
    from pipeline.reporting.overview import MARKS
    from pipeline.reporting.cards import comparisons, load_cards

    designs = list(dict.fromkeys(f["wildcards"].get("design", "") for f in card_figs))
    cards = load_cards(results, designs) if results is not None else []
    for c in cards:
        c["figures"] = {f["subcategory"]: f for f in card_figs if f["wildcards"].get("design") == c["design"]}
    assumptions = [(st["name"], a) for st in studies for a in (st["summary"] or {}).get("assumptions", [])]
    return {
        "title": opts["title"], "config_name": config["run_name"], "seed": config["seed"],
        "date": dt.datetime.now(dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "revision": revision, "versions": package_versions(summaries),
        "runtime": runtime, "digits": digits,
        "study_runtime_s": sum(float(s.get("runtime_s", 0.0)) for s in summaries.values()),
        "studies": [s for s in studies if not s["appendix"] and not s["swept"]],
        "sweep_cases": [s for s in studies if s["swept"]],
        "appendix_figures": [f for s in studies if s["appendix"] for _, figs in s["steps"] for f in figs],
        "overview": view, "assumptions": assumptions,
        "executive": executive(summaries, opts["study_order"]), "grouped": grouped_rows(summaries, opts["study_order"]),
        "marks": {w: m for m, w in MARKS.values()},
        "cards": cards, "comparisons": comparisons(cards),
        # the papers' inconsistencies of the studies in this report (all of them in a full run)
        "notes": [n for n in notes["notes"] if n["study"] in set(names) | {m.split("/")[0] for m in names}],
        "workflow_html": workflow_html, "fmt": lambda x: format_number(x, digits),
    }


def _group(figs: list[dict[str, Any]]) -> list[tuple[str, list[dict[str, Any]]]]:
    steps: dict[str, list[dict[str, Any]]] = {}
    for f in figs:
        steps.setdefault(f["subcategory"], []).append(f)
    return list(steps.items())


def render_html(context: Mapping[str, Any], templates: str | Path = TEMPLATES) -> str:
    """The report as one HTML document (template ``report.html.j2``)."""
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(templates)),
                             autoescape=jinja2.select_autoescape(["html", "j2"]),
                             undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True)
    return env.get_template("report.html.j2").render(**context)


def write_pdf(html: str, pdf: str | Path, templates: str | Path = TEMPLATES) -> dict[str, Any]:
    """Print the HTML to PDF with weasyprint and the stylesheet ``report.css``; return its
    layout record: the page count, the first page of each section and the boxes wider than
    the text block (:func:`overflowing_boxes`)."""
    import weasyprint

    Path(pdf).parent.mkdir(parents=True, exist_ok=True)
    doc = weasyprint.HTML(string=html, base_url=str(Path(templates).resolve())).render(
        stylesheets=[weasyprint.CSS(filename=str(Path(templates) / "report.css"))])
    layout = {"pages": len(doc.pages), "sections": section_pages(doc), "overflow": overflowing_boxes(doc)}
    doc.write_pdf(str(pdf))
    return layout


OVERFLOW_SLACK_PX = 1.0  # CSS px (1/96 in) a box may pass the text block's right edge (rounding)


def _box_label(box) -> str:
    el = getattr(box, "element", None)
    if el is None:
        return box.element_tag
    if box.element_tag == "img":
        return f"image {el.get('alt') or el.get('src', '')[-60:]}"
    heads = [" ".join("".join(th.itertext()).split()) for th in el.iter() if str(th.tag).endswith("th")]
    cls = el.get("class") or ""
    return f"table.{cls.split()[0] if cls else 'table'} ({', '.join(h for h in heads[:4] if h)})"


def overflowing_boxes(document) -> list[dict[str, Any]]:
    """Tables and images of a rendered weasyprint document that pass the right edge of the
    text block: one entry per element (its first page), with how far [mm]."""
    out, seen = [], set()
    for n, page in enumerate(document.pages, 1):
        pb = page._page_box  # weasyprint's layout tree (the only way to measure a laid-out box)
        right = pb.content_box_x() + pb.width
        for b in pb.descendants():
            tag = getattr(b, "element_tag", None)
            if tag not in ("table", "img") or (tag == "table" and type(b).__name__ != "TableBox"):
                continue
            over = b.position_x + b.margin_width() - right
            key = id(getattr(b, "element", b))
            if over > OVERFLOW_SLACK_PX and key not in seen:
                seen.add(key)
                out.append({"page": n, "what": _box_label(b), "over_mm": round(over * 25.4 / 96, 1)})
    return out


def section_pages(document) -> list[dict[str, Any]]:
    """First page of every top-level section (its id and heading), from the rendered document."""
    out, seen = [], set()
    for n, page in enumerate(document.pages, 1):
        for b in page._page_box.descendants():
            el = getattr(b, "element", None)
            if getattr(b, "element_tag", None) == "section" and el is not None and el.get("id") not in seen:
                seen.add(el.get("id"))
                h1 = next((x for x in el.iter() if str(x.tag).endswith("h1")), None)
                title = " ".join("".join(h1.itertext()).split()) if h1 is not None else el.get("id", "")
                out.append({"id": el.get("id") or "", "title": title, "first_page": n})
    if out:
        for a, b in zip(out, out[1:] + [{"first_page": len(document.pages) + 1}]):
            a["pages"] = b["first_page"] - a["first_page"]
    return out


def build_report(*, config: Mapping[str, Any], figures: Iterable[Mapping[str, Any]], root: str | Path,
                 results: str | Path, paper_notes: str | Path, pdf: str | Path, html: str | Path,
                 manifest: str | Path, workflow_rst: str | Path | None = None,
                 summaries: Iterable[str | Path] | None = None) -> dict[str, Any]:
    """Build the PDF report (and its HTML source and figure manifest); return the context.

    ``summaries``: the summary files of what the run builds (default: every one on disk).
    """
    root, results = Path(root), Path(results)
    figures = list(figures)
    opts = config["report"]
    figs = resolve_figures(figures, root, config, opts["significant_digits"], opts["max_table_rows"])
    log.info("%d registered figure patterns matched %d files", len(figures), len(figs))
    summaries = load_summaries(results, only=summaries)
    log.info("summaries: %s", ", ".join(summaries) or "none")
    wf = root / workflow_rst if workflow_rst else None
    context = build_context(
        config=config, figures=figs, summaries=summaries, notes=load_paper_notes(paper_notes),
        runtime=benchmark_runtime(results / "benchmarks"), revision=git_revision(root), results=results,
        workflow_html=render_rst(wf.read_text(), str(workflow_rst), config, whole=True) if wf else "")
    text = render_html(context)
    Path(html).parent.mkdir(parents=True, exist_ok=True)
    Path(html).write_text(text)
    layout = write_pdf(text, pdf)
    log.info("wrote %s: %d pages; %s", pdf, layout["pages"],
             ", ".join(f"{s['title']} {s['pages']}" for s in layout["sections"]))
    write_manifest(manifest, figures, figs, context, layout)
    return context


def write_manifest(path: str | Path, figures: Iterable[Mapping[str, Any]], matched: list[dict[str, Any]],
                   context: Mapping[str, Any], layout: Mapping[str, Any] | None = None) -> None:
    """``figures.json``: what the PDF shows, for pipeline.reporting.check (with the PDF's
    layout record: pages per section, boxes wider than the text block)."""
    patterns = [{"path": f["path"], "category": f["category"],
                 "n_files": sum(m["pattern"] == f["path"] for m in matched)} for f in figures]
    keys = ("path", "pattern", "category", "subcategory", "labels", "kind")
    fonts = {m["path"]: {"width_mm": m["width_mm"], "font_pt": m["font_pt"], "layout": m.get("layout")}
             for m in matched if m["kind"] == "image"}
    shown = [*context["studies"], *context.get("sweep_cases", [])]  # the sweep cases: in their appendix
    Path(path).write_text(json.dumps({
        "studies": [s["name"] for s in shown], "significant_digits": context["digits"],
        "summaries": [s["name"] for s in shown if s["summary"]],  # the ones this report shows
        "patterns": patterns, "figures": [{k: m[k] for k in keys} | fonts.get(m["path"], {}) for m in matched],
        "pdf_layout": dict(layout or {})}, indent=2) + "\n")
