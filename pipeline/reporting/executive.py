"""The executive summary: one line per study and codesign case, on one page.

Printed on page 2 of the PDF report (right after the title page) and at the top of the HTML
report's front page, so that a designer who reads one page knows whether the reproduction
worked, where it differs and why, and what the co-design loop designed. Each line counts the
verdicts over the study's *primary* rows only (``primary`` in summary.json, stated in each
study's ``summary.py``: readings, echoes of inputs and per-trajectory rows are not primary),
shows its first-ranked primary rows as key numbers (paper / ours / verdict, printed as in every
other table: pipeline.reporting.overview.row_view) and, where a key number differs, the
first sentence of that row's note as the reason. Every row, primary or not, is in the report's
appendix table, grouped by study, with its reason beside each ``differs``.
"""
from __future__ import annotations

import html
import re
from typing import Any, Iterable, Mapping

from pipeline.reporting.overview import MARKS, row_view

N_KEY = 3  # key numbers per line
REASON_CHARS = 170  # longest reason printed in the summary (the full note is in the appendix)


def reason_sentence(note: str, limit: int = REASON_CHARS) -> str:
    """The first sentence (or clause before ';') of a note, cut at ``limit`` characters."""
    text = " ".join(str(note).split())
    m = re.search(r"(?<=[a-z0-9)\]%])[.;](\s|$)", text)
    first = text[:m.start()] if m else text
    if len(first) > limit:
        cut = first[:limit].rsplit(" ", 1)[0].rstrip(",;:")
        first = cut + " …"
    return first


def _short_quantity(q: str) -> str:
    return " ".join(str(q).split())


def study_line(name: str, summary: Mapping[str, Any], n_key: int = N_KEY) -> dict[str, Any]:
    """One line of the executive summary for one summary.json (a study or a codesign case)."""
    rows = [h for h in summary.get("headline", []) if isinstance(h, Mapping)]
    primary = [h for h in rows if h.get("primary")]
    primary.sort(key=lambda h: (h.get("rank") is None, h.get("rank") or 0))
    counts = {w: 0 for _, w in MARKS.values()}
    for h in primary:
        counts[row_view(h)["verdict"]] += 1
    keys = []
    for h in primary[:n_key]:
        v = row_view(h)
        keys.append({"quantity": _short_quantity(h.get("quantity", "")), "unit": h.get("unit", ""),
                     "paper": v["paper"], "ours": v["ours"], "mark": v["mark"], "verdict": v["verdict"],
                     "cls": v["cls"], "tolerance": v["tolerance"],
                     "values": {"paper": h.get("paper"), "ours": h.get("ours")}})
    differs = [h for h in primary if row_view(h)["verdict"] == "differs"]
    # the reason of the first key number that differs, else of the first primary row that differs
    shown = [h for h in primary[:n_key] if row_view(h)["verdict"] == "differs"]
    why_row = (shown or differs or [None])[0]
    alerts = [str(a) for a in (summary.get("details") or {}).get("alerts", [])]
    return {"name": name, "anchor": name.replace("/", "-"), "counts": counts, "n_primary": len(primary),
            "n_rows": len(rows), "keys": keys,
            "reason": reason_sentence(why_row.get("note", "")) if why_row else "",
            "reason_of": _short_quantity(why_row.get("quantity", "")) if why_row else "",
            "n_alerts": len(alerts), "alert": reason_sentence(alerts[0], 140) if alerts else ""}


def ordered_names(summaries: Mapping[str, Any], order: Iterable[str]) -> list[str]:
    """Summary names by study (in ``order``, then the rest), a study's codesign cases after it."""
    order = list(order)
    base = {n.split("/")[0] for n in summaries}
    studies = [s for s in order if s in base] + sorted(base - set(order))
    return [n for s in studies for n in sorted(k for k in summaries if k == s or k.startswith(f"{s}/"))]


def sweep_line(sweep: str, cases: Mapping[str, Mapping[str, Any]]) -> dict[str, Any]:
    """One line for the cases of a design sweep: verdicts summed over them, their first primary
    row about the chosen design as its range over the cases (lowest and highest, each printed as in its own row), and the
    first alert of any case."""
    lines = [study_line(n, s, N_KEY) for n, s in cases.items()]
    counts = {w: sum(line["counts"][w] for line in lines) for _, w in MARKS.values()}
    # the first key number about the chosen design (what the sweep varies), else the first
    keys = [next((k for k in line["keys"] if "chosen design" in k["quantity"]), line["keys"][0])
            for line in lines if line["keys"]]
    out_keys = []
    if keys:
        q = keys[0]["quantity"]
        same = [k for k in keys if k["quantity"] == q and isinstance(k["values"]["ours"], (int, float))]
        if same:
            lo = min(same, key=lambda k: k["values"]["ours"])
            hi = max(same, key=lambda k: k["values"]["ours"])
            out_keys.append({**lo, "quantity": f"{q}, lowest and highest of {len(cases)} cases",
                             "ours": lo["ours"] if lo is hi else f"{lo['ours']} … {hi['ours']}",
                             "values": {"paper": lo["values"]["paper"], "ours": [lo["values"]["ours"], hi["values"]["ours"]]}})
    alerts = [line for line in lines if line["alert"]]
    first = next(iter(cases))
    return {"name": f"{first.split('/')[0]}/sweeps/{sweep}", "anchor": f"{first.split('/')[0]}-sweeps-{sweep}",
            "counts": counts, "n_primary": sum(line["n_primary"] for line in lines),
            "n_rows": sum(line["n_rows"] for line in lines), "keys": out_keys, "reason": "", "reason_of": "",
            "n_alerts": sum(line["n_alerts"] for line in lines),
            "alert": f"{alerts[0]['name'].split('/')[-1]}: {alerts[0]['alert']}" if alerts else "",
            "cases": [line["name"] for line in lines]}


def executive(summaries: Mapping[str, Mapping[str, Any]], order: Iterable[str]) -> dict[str, Any]:
    """Lines of every study (in ``order``, then the rest; codesign cases after their study)
    and the verdict counts over all primary rows."""
    names = ordered_names(summaries, order)
    # The cases of a design sweep share one line (its atlas, a section of its own, compares them),
    # so a sweep of many cases still fits the page; with many lines a codesign case shows two keys.
    sweeps: dict[str, list[str]] = {}
    for n in names:
        sw = (summaries[n].get("details") or {}).get("sweep")
        if sw:
            sweeps.setdefault(str(sw.get("name", "sweep")), []).append(n)
    many = len(names) - sum(len(v) for v in sweeps.values()) + len(sweeps) > 9
    lines, done = [], set()
    for n in names:
        sw = (summaries[n].get("details") or {}).get("sweep")
        if sw:
            name = str(sw.get("name", "sweep"))
            if name not in done:
                done.add(name)
                lines.append(sweep_line(name, {c: summaries[c] for c in sweeps[name]}))
            continue
        lines.append(study_line(n, summaries[n], 2 if many and n.startswith("codesign/") else N_KEY))
    total = {w: sum(line["counts"][w] for line in lines) for _, w in MARKS.values()}
    return {"lines": lines, "counts": total, "n_primary": sum(line["n_primary"] for line in lines),
            "n_rows": sum(line["n_rows"] for line in lines)}


def grouped_rows(summaries: Mapping[str, Mapping[str, Any]], order: Iterable[str]) -> list[dict[str, Any]]:
    """Every headline row, grouped by study (as :func:`executive` orders them): per group the
    study's primary rule and its rows, each with its printed cells and, for ``differs``, its
    one-sentence reason."""
    out = []
    for name in ordered_names(summaries, order):
        s = summaries[name]
        rows = []
        for h in s.get("headline", []):
            v = row_view(h)
            rows.append({"quantity": h.get("quantity", ""), "unit": h.get("unit", ""), **v,
                         "primary": bool(h.get("primary")), "note": " ".join(str(h.get("note", "")).split()),
                         "reason": reason_sentence(h.get("note", "")) if v["verdict"] == "differs" else ""})
        out.append({"name": name, "anchor": name.replace("/", "-"), "rows": rows,
                    "rule": (s.get("details") or {}).get("primary_rule", "")})
    return out


def count_text(counts: Mapping[str, int]) -> str:
    """'3 ✓ 1 ✗ 2 ○' (zero counts left out; '–' when all are zero)."""
    parts = [f"{counts[w]} {m}" for m, w in MARKS.values() if counts.get(w)]
    return " ".join(parts) or "–"


CSS = """
.exec table { border-collapse: collapse; width: 100%; table-layout: fixed; }
.exec th, .exec td { border-bottom: 1px solid #ccc; padding: 3px 6px; text-align: left; vertical-align: top;
  overflow-wrap: anywhere; }
.exec thead th { background: #eee; border-bottom: 2px solid #333; }
.exec .num { text-align: right; white-space: nowrap; font-variant-numeric: tabular-nums; }
.exec .agrees { color: #1b7837; } .exec .differs { color: #b2182b; font-weight: bold; }
.exec .beyond { color: #555; } .exec .no-tolerance { color: #b35806; }
.exec .reason { font-size: 90%; color: #333; }
.exec .alert { color: #b2182b; font-size: 90%; }
.exec td.key div { margin-bottom: 2px; }
"""


def render_html(view: Mapping[str, Any]) -> str:
    """The executive summary as an HTML fragment (the HTML report's front page)."""
    e = html.escape
    out = [f"<div class='exec'><p>Verdicts over the {view['n_primary']} primary rows of {len(view['lines'])} "
           f"studies and cases ({view['n_rows']} rows in all, in the table below): "
           + ", ".join(f"<span class='{w.replace(' ', '-')}'>{m} {view['counts'][w]} {w}</span>"
                       for m, w in MARKS.values()) + ".</p>",
           "<table><colgroup><col style='width:16%'><col style='width:11%'><col style='width:45%'>"
           "<col style='width:28%'></colgroup><thead><tr><th>study</th><th>primary</th>"
           "<th>key numbers: paper → ours</th><th>why it differs</th></tr></thead><tbody>"]
    for line in view["lines"]:
        keys = "".join(
            f"<div>{e(k['quantity'])}{' [' + e(k['unit']) + ']' if k['unit'] not in ('', '-', '1') else ''}: "
            f"{e(k['paper'])} → <b>{e(k['ours'])}</b> <span class='{k['cls']}'>{k['mark']}</span></div>"
            for k in line["keys"])
        why = (f"<span class='reason'>{e(line['reason_of'])}: {e(line['reason'])}</span>" if line["reason"] else "")
        if line["alert"]:
            why += f"<div class='alert'>⚠ {e(line['alert'])}</div>"
        out.append(f"<tr><td>{e(line['name'])}</td><td>{e(count_text(line['counts']))}</td>"
                   f"<td class='key'>{keys}</td><td>{why}</td></tr>")
    out.append("</tbody></table></div>")
    return "\n".join(out)


def render_grouped_html(groups: list[Mapping[str, Any]]) -> str:
    """Every headline row grouped by study, reason beside each ``differs`` (HTML fragment)."""
    e = html.escape
    out = ["<div class='exec'><table><colgroup><col style='width:30%'><col style='width:10%'>"
           "<col style='width:10%'><col style='width:12%'><col style='width:38%'></colgroup>"
           "<thead><tr><th>quantity</th><th class='num'>paper</th><th class='num'>ours</th><th>verdict</th>"
           "<th>note (why it differs)</th></tr></thead><tbody>"]
    for g in groups:
        rule = f"<div class='reason'>{e(g['rule'])}</div>" if g["rule"] else ""
        out.append(f"<tr><th colspan='5'>{e(g['name'])}{rule}</th></tr>")
        for r in g["rows"]:
            unit = f" [{e(r['unit'])}]" if r["unit"] not in ("", "-", "1") else ""
            star = " ★" if r["primary"] else ""
            tol = f" <span class='reason'>{e(r['tolerance'])}</span>" if r["tolerance"] else ""
            out.append(f"<tr><td>{e(r['quantity'])}{unit}{star}</td><td class='num'>{e(r['paper'])}</td>"
                       f"<td class='num'>{e(r['ours'])}</td><td class='{r['cls']}'>{r['mark']} {e(r['verdict'])}{tol}</td>"
                       f"<td class='reason{' differs' if r['reason'] else ''}'>{e(r['note'])}</td></tr>")
    out.append("</tbody></table><p class='reason'>★ primary row (counted in the executive summary).</p></div>")
    return "\n".join(out)


# Snakemake's HTML report shows the front page (pipeline/reporting/workflow.rst, with the fragment
# of rule report_overview) in a box of the window's height that centres its content vertically
# and horizontally ("flex items-center justify-center h-screen overflow-auto"): content taller
# than the window overflows above the top, where it cannot be scrolled to. The description
# column is at most 32 rem wide ("prose max-w-lg"), narrower than the tables. The fragment
# carries this style, which applies while the front page is shown: the box aligned to its top
# left (so it scrolls from the title down) and the description column as wide as the page.
FRONT_PAGE_CSS = """
div.h-screen.items-center.justify-center { align-items: flex-start !important; justify-content: flex-start !important; }
div.h-screen.items-center.justify-center > div { flex-wrap: wrap; min-width: 0; }
div.prose.max-w-lg { max-width: min(100%, 75rem) !important; width: 100%; }
div.prose.max-w-lg table { display: table; width: 100%; table-layout: fixed; font-size: 90%; }
div.prose.max-w-lg th, div.prose.max-w-lg td { overflow-wrap: anywhere; }
div.prose.max-w-lg img { max-width: 100%; height: auto; }
div.prose.max-w-lg td.num { white-space: normal; }
"""


def render_notes_html(notes: Iterable[Mapping[str, str]]) -> str:
    """The papers' inconsistencies and how the pipeline handles them (config/paper_notes.yaml)."""
    e = html.escape
    rows = "".join(f"<tr><td>{e(n['study'])}</td><td>{e(n['issue'])}</td><td>{e(n['handling'])}</td></tr>" for n in notes)
    return ("<div class='exec'><table><colgroup><col style='width:14%'><col style='width:43%'><col style='width:43%'>"
            "</colgroup><thead><tr><th>study</th><th>inconsistency in the paper</th><th>how the pipeline handles it</th>"
            f"</tr></thead><tbody>{rows}</tbody></table></div>")


def render_assumptions_html(summaries: Mapping[str, Mapping[str, Any]], order: Iterable[str]) -> str:
    """Every study's assumptions (summary.json ``assumptions``), one row each."""
    e = html.escape
    rows = "".join(f"<tr><td>{e(name)}</td><td>{e(a)}</td></tr>"
                   for name in ordered_names(summaries, order) for a in summaries[name].get("assumptions", []))
    return ("<div class='exec'><table><colgroup><col style='width:16%'><col style='width:84%'></colgroup>"
            f"<thead><tr><th>study</th><th>assumption</th></tr></thead><tbody>{rows}</tbody></table></div>")
