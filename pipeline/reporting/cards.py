"""Designed-arm cards in the reports: one per chosen design (``results/<run>/designs/<name>/card.json``,
written by rule design_card, pipeline/arms/designs.py), and one table that puts a study's
optimum beside the codesign case that solves the same problem (tomato_harvest and the
codesign case tomato_harvest).

Shown in the PDF right after the executive summary and on the HTML report's front page.
Numbers are printed with :func:`pipeline.reporting.overview.format_sig`.
"""
from __future__ import annotations

import base64
import html
from pathlib import Path
from typing import Any, Iterable, Mapping

from pipeline.core.io import read_json
from pipeline.reporting.overview import format_sig

DIGITS = 4
#: Studies whose optimum a codesign case computes again: study -> case card name.
SAME_PROBLEM = {"tomato_harvest": "codesign_tomato_harvest"}
ORDER = ("codesign_", "tomato_harvest", "tomato_prune")  # cases first: what the loop designed


def fmt(x: Any) -> str:
    return "–" if x is None else format_sig(float(x), DIGITS)


def load_cards(results: str | Path, names: Iterable[str]) -> list[dict[str, Any]]:
    """The cards of ``names`` (design names) that exist under ``results/designs``, ordered
    codesign cases first, then the study optima; each with printed cells."""
    out = []
    for name in names:
        f = Path(results) / "designs" / name / "card.json"
        if f.is_file():
            out.append(with_text(read_json(f)))
    rank = lambda c: next((i for i, p in enumerate(ORDER) if c["design"].startswith(p)), len(ORDER))  # noqa: E731
    return sorted(out, key=lambda c: (rank(c), c["design"]))


def with_text(card: Mapping[str, Any]) -> dict[str, Any]:
    """A card with its numbers printed (``text`` beside each value)."""
    c = dict(card)
    c["variables"] = [dict(v, text={k: fmt(v.get(k)) for k in ("arm_file", "paper", "chosen")}) for v in card["variables"]]
    c["numbers"] = [dict(v, text={k: fmt(v.get(k)) for k in ("arm_file", "paper", "chosen")}) for v in card["numbers"]]
    f = card["fmu"]
    c["fmu_text"] = (f"passed {f['passed']} of {f['of']} co-simulated trajectories" if f["ok"]
                     else f"FAILED: {f['of'] - f['passed']} of {f['of']} trajectories ({f['reason']})"
                     if f["of"] else "no trajectory co-simulated")
    return c


def comparisons(cards: list[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Side-by-side tables of a study optimum and the codesign case on the same problem."""
    by = {c["design"]: c for c in cards}
    out = []
    for study, case in SAME_PROBLEM.items():
        if study not in by or case not in by:
            continue
        s, k = by[study], by[case]
        rows = []
        for v in s["variables"]:
            w = next((x for x in k["variables"] if x["name"] == v["name"]), None)
            rows.append({"quantity": f"{v['name']} [{v['unit']}]", "paper": fmt(v.get("paper")),
                         "arm_file": fmt(v.get("arm_file")), "study": fmt(v.get("chosen")),
                         "case": fmt(w and w.get("chosen"))})
        for n in s["numbers"]:
            m = next((x for x in k["numbers"] if n.get("key") and x.get("key") == n["key"]), None)
            rows.append({"quantity": f"{n['quantity']} [{n['unit']}]", "paper": fmt(n.get("paper")),
                         "arm_file": fmt(n.get("arm_file")), "study": fmt(n.get("chosen")),
                         "case": fmt(m and m.get("chosen"))})
        rows.append({"quantity": "optimiser", "paper": "", "arm_file": "", "study": s["optimiser"],
                     "case": k["optimiser"]})
        rows.append({"quantity": "FMU check", "paper": "", "arm_file": "", "study": s["fmu_text"],
                     "case": k["fmu_text"]})
        out.append({"title": f"{study}: the study's optimum beside codesign case {case.removeprefix('codesign_')}",
                    "study": study, "case": case, "rows": rows})
    return out


def _img(path: str | Path, alt: str, width: str) -> str:
    p = Path(path)
    if not p.is_file():
        return ""
    data = base64.b64encode(p.read_bytes()).decode()
    return f"<img alt='{html.escape(alt)}' style='width:{width}; max-width:100%' src='data:image/png;base64,{data}'>"


CSS = """
.cards .card { border-top: 2px solid #0072b2; margin: 1.2em 0; overflow: hidden; }
.cards .card table { border-collapse: collapse; margin: 0.3em 0; }
.cards th, .cards td { border-bottom: 1px solid #ccc; padding: 2px 6px; text-align: left; vertical-align: top; }
.cards td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
.cards .fail { color: #d55e00; font-weight: bold; } .cards .pass { color: #007a5a; }
.cards .pictures img { display: inline-block; vertical-align: top; margin: 0.3em 0.6em 0.3em 0; }
"""


def render_html(cards: list[Mapping[str, Any]], root: str | Path = ".") -> str:
    """The cards and the side-by-side tables as an HTML fragment (the HTML report's front page),
    the drawings embedded."""
    e = html.escape
    out = ["<div class='cards'>"]
    for cmp in comparisons(cards):
        out.append(f"<h3>{e(cmp['title'])}</h3><table><thead><tr><th>quantity</th><th>paper</th><th>arm file</th>"
                   "<th>study optimum</th><th>codesign case</th></tr></thead><tbody>")
        out += [f"<tr><td>{e(r['quantity'])}</td><td class='num'>{e(r['paper'])}</td><td class='num'>{e(r['arm_file'])}</td>"
                f"<td>{e(r['study'])}</td><td>{e(r['case'])}</td></tr>" for r in cmp["rows"]]
        out.append("</tbody></table>")
    for c in cards:
        ok = c["fmu"]["ok"]
        out.append(f"<div class='card'><h3>{e(c['title'])} <small>(arm {e(c['arm'])})</small></h3>")
        out.append("<table><thead><tr><th>design variable</th><th>arm file</th><th>paper</th><th>chosen</th></tr></thead><tbody>")
        out += [f"<tr><td>{e(v['name'])} [{e(v['unit'])}]</td>" + "".join(
            f"<td class='num'>{e(v['text'][k])}</td>" for k in ("arm_file", "paper", "chosen")) + "</tr>"
            for v in c["variables"]]
        out.append("</tbody></table><table><thead><tr><th>quantity</th><th>arm file</th><th>paper</th><th>chosen</th>"
                   "<th>note</th></tr></thead><tbody>")
        out += [f"<tr><td>{e(n['quantity'])} [{e(n['unit'])}]</td>" + "".join(
            f"<td class='num'>{e(n['text'][k])}</td>" for k in ("arm_file", "paper", "chosen"))
            + f"<td>{e(n['note'])}</td></tr>" for n in c["numbers"]]
        out.append(f"</tbody></table><p>{e(c['optimiser'])}. FMU: <span class='{'pass' if ok else 'fail'}'>"
                   f"{e(c['fmu_text'])}</span>; motion of {e(c['fmu']['motion_design'])}. The interactive 3-D view "
                   "is under <i>designed arms / 3-D views</i> in the menu.</p>")
        out.append("<div class='pictures'>" + _img(Path(root) / c["files"]["drawing"], c["title"], "420px")
                   + _img(Path(root) / c["files"]["keyframes"], c["title"] + " key frames", "560px") + "</div></div>")
    out.append("</div>")
    return "\n".join(out)
