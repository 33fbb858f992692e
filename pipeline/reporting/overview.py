"""The verdict overview: every headline row of every study in one table.

Shown right after the title page of the PDF report and as the first item of the HTML
report (``results/<run>/report/overview.html``), so that a reader who reads one page
knows where the pipeline agrees with the papers and where not. Numbers are rounded to
the precision the paper printed, differences of percentages are in percentage points,
and each row carries its verdict (``agrees`` / ``differs`` / ``beyond``, see
pipeline/core/summary.py) as a mark and a colour. Alerts (failed checks, unconverged runs)
that studies list in ``details.alerts`` are collected below the table.
"""
from __future__ import annotations

import html
import math
from typing import Any, Iterable, Mapping

from pipeline.core.summary import EXACT  # how a tolerance only an exact computation meets starts its reason
MARKS = {"agrees": ("✓", "agrees"), "differs": ("✗", "differs"), "beyond": ("○", "beyond"),
         None: ("?", "no tolerance")}
MAX_DECIMALS = 8
BEYOND_DIGITS = 4  # significant digits of a value without a published counterpart


def decimals_of(x: float) -> int:
    """Decimal places of a number as printed (its shortest repr): 89.98 -> 2, 600.0 -> 0."""
    s = repr(float(x))
    if "e" in s or "E" in s:
        mant, exp = s.lower().split("e")
        d = len(mant.split(".")[1]) if "." in mant and not mant.endswith(".0") else 0
        return min(MAX_DECIMALS, max(0, d - int(exp)))
    frac = s.split(".")[1] if "." in s else ""
    return 0 if frac in ("", "0") else min(MAX_DECIMALS, len(frac))


def format_fixed(x: float | None, decimals: int) -> str:
    """``x`` with ``decimals`` places ('–' for none); tiny values keep two significant digits."""
    if x is None or not math.isfinite(x):
        return "–"
    if x != 0 and abs(x) < 10 ** (-decimals) / 2:
        return f"{x:.2g}"
    out = f"{x:.{decimals}f}"
    return out[1:] if out.startswith("-") and float(out) == 0 else out


def format_sig(x: float | None, digits: int = BEYOND_DIGITS) -> str:
    """``x`` with ``digits`` significant digits, without float noise."""
    if x is None or not math.isfinite(x):
        return "–"
    if x == 0:
        return "0"
    if 1e-3 <= abs(x) < 1e6:
        d = max(0, digits - 1 - int(math.floor(math.log10(abs(x)))))
        return format_fixed(round(x, d), d)
    return f"{x:.{digits - 1}e}"


def is_percent(unit: str) -> bool:
    return unit.strip() in ("%", "percent", "pct")


def row_view(row: Mapping[str, Any]) -> dict[str, str]:
    """The printed cells of one headline row: paper, ours, difference, verdict mark."""
    paper, ours, unit = row.get("paper"), row.get("ours"), row.get("unit", "")
    verdict = row.get("verdict")
    if paper is None:
        verdict = "beyond"
    mark, word = MARKS.get(verdict, MARKS[None])
    if paper is None:
        # a count is a whole number: "14", not "14.00"
        whole = unit == "count" and isinstance(ours, (int, float)) and math.isfinite(ours) and float(ours).is_integer()
        return {"paper": "–", "ours": str(int(ours)) if whole else format_sig(ours), "diff": "", "mark": mark, "verdict": word,
                "cls": "beyond", "tolerance": ""}
    if paper != 0 and not 1e-3 <= abs(paper) < 1e6:  # 8.88e-6: significant digits, not places
        sig = len(repr(float(paper)).lower().split("e")[0].replace("-", "").replace(".", "").lstrip("0")) or 1
        p_text, o_text = format_sig(paper, sig), format_sig(ours, max(sig, 3))
        d_text = format_sig(None if ours is None else ours - paper, 2)
        diff_text = "" if ours is None else (d_text if d_text.startswith("-") else "+" + d_text)
    else:
        dec = decimals_of(paper)
        # ours at the paper's precision, but never fewer than 3 significant digits
        dec_o = max(dec, _decimals_for_sig(ours, 3))
        p_text, o_text = format_fixed(paper, dec), format_fixed(ours, dec_o)
        diff_text = ""
        if ours is not None and math.isfinite(ours):
            d = float(ours) - float(paper)
            if is_percent(unit):
                diff_text = f"{_signed(d, max(1, dec_o))} pp"
            else:
                diff_text = _signed(d, dec_o)
                if paper != 0:
                    diff_text += f" ({_signed(100.0 * d / abs(paper), 1)} %)"
    tol = row.get("tolerance")
    exact = tol is not None and str(row.get("tolerance_reason", "")).startswith(EXACT)
    return {"paper": p_text, "ours": o_text, "diff": diff_text,
            "mark": mark, "verdict": word, "cls": word.replace(" ", "-"),
            "tolerance": "" if tol is None else "exact" if exact else f"± {format_sig(tol, 2)}"}


def _decimals_for_sig(x: float | None, sig: int) -> int:
    if x is None or not math.isfinite(x) or x == 0:
        return 0
    return min(MAX_DECIMALS, max(0, sig - 1 - int(math.floor(math.log10(abs(x))))))


def _signed(x: float, decimals: int) -> str:
    s = format_fixed(abs(x), decimals)
    if s == "0" or set(s) <= set("0. "):
        return s
    return ("+" if x > 0 else "−") + s


def overview(summaries: Mapping[str, Mapping[str, Any]], order: Iterable[str]) -> dict[str, Any]:
    """Rows of every study (in ``order``, then the rest) with counts per verdict and alerts."""
    names = [s for s in order if s in summaries] + sorted(set(summaries) - set(order))
    rows, alerts = [], []
    counts = {w: 0 for _, w in MARKS.values()}
    for name in names:
        s = summaries[name]
        for h in s.get("headline", []):
            v = row_view(h)
            counts[v["verdict"]] += 1
            rows.append({"study": name, "quantity": h.get("quantity", ""), "unit": h.get("unit", ""),
                         "note": h.get("note", ""), **v})
        for a in (s.get("details") or {}).get("alerts", []):
            alerts.append({"study": name, "text": str(a)})
    return {"rows": rows, "alerts": alerts, "counts": counts, "studies": names}


CSS = """
body { font: 14px/1.4 "DejaVu Sans", sans-serif; margin: 1em; color: #111; }
table { border-collapse: collapse; width: 100%; }
th, td { border-bottom: 1px solid #ccc; padding: 3px 6px; text-align: left; vertical-align: top; }
thead th { background: #eee; border-bottom: 2px solid #333; }
td.num { text-align: right; white-space: nowrap; font-variant-numeric: tabular-nums; }
td.note { font-size: 12px; color: #333; }
.agrees { color: #006d2c; } .differs { color: #b30000; } .beyond { color: #555; } .no-tolerance { color: #b35900; }
td.mark { font-weight: bold; white-space: nowrap; }
.counts span { margin-right: 1.5em; font-weight: bold; }
"""


def render_html(view: Mapping[str, Any], title: str, run: str, links: bool = False) -> str:
    """The overview as a standalone HTML page (the HTML report's first item)."""
    e = html.escape
    c = view["counts"]
    out = [f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>{e(title)}</title>",
           f"<style>{CSS}</style></head><body>",
           f"<h1>{e(title)}</h1><p>Run <b>{e(run)}</b>: every headline number of every study, rounded to the "
           "paper's printed precision; differences of percentages in percentage points.</p>",
           "<p class='counts'>" + "".join(f"<span class='{w.replace(' ', '-')}'>{m} {c[w]} {w}</span>"
                                         for m, w in MARKS.values()) + "</p>"]
    out.append(table_html(view, links))
    out.append(alerts_html(view))
    out.append("</body></html>")
    return "\n".join(out)


def table_html(view: Mapping[str, Any], links: bool = True) -> str:
    """The overview table (rows link to their study's section when ``links``)."""
    e = html.escape
    out = ["<table class='overview'><thead><tr><th>study</th><th>quantity</th><th>unit</th>"
           "<th class='num'>paper</th><th class='num'>ours</th><th class='num'>ours − paper</th>"
           "<th>verdict</th></tr></thead><tbody>"]
    for r in view["rows"]:
        study = f"<a href='#study-{e(r['study'])}'>{e(r['study'])}</a>" if links else e(r["study"])
        tol = f" <span class='tol'>{e(r.get('tolerance', ''))}</span>" if r.get("tolerance") else ""
        out.append(f"<tr class='{r['cls']}'><td>{study}</td><td>{e(r['quantity'])}</td><td>{e(r['unit'])}</td>"
                   f"<td class='num'>{e(r['paper'])}</td><td class='num'>{e(r['ours'])}</td>"
                   f"<td class='num'>{e(r['diff'])}</td><td class='mark {r['cls']}'>{r['mark']} {e(r['verdict'])}{tol}</td></tr>")
    out.append("</tbody></table>")
    return "\n".join(out)


def alerts_html(view: Mapping[str, Any]) -> str:
    """Failures and unconverged runs the studies reported (``details.alerts``)."""
    e = html.escape
    if not view["alerts"]:
        return "<p class='no-alerts'>No study reported a failed check or an unconverged run.</p>"
    items = "".join(f"<li><b>{e(a['study'])}</b>: {e(a['text'])}</li>" for a in view["alerts"])
    return f"<h2>Failures and unconverged runs</h2><ul class='alerts'>{items}</ul>"
