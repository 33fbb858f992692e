"""Registered CSV/TSV tables as standalone HTML pages (the HTML report's table view).

Cells are printed as in the PDF (pipeline.reporting.pdf.read_table: significant digits,
pass/fail colours); every row is shown, with a header that stays in view.
"""
from __future__ import annotations

import html
from pathlib import Path

from pipeline.reporting.pdf import read_table

CSS = """
body { font: 13px/1.35 "DejaVu Sans", sans-serif; margin: 0.5em; color: #111; }
table { border-collapse: collapse; }
th, td { border-bottom: 1px solid #ccc; padding: 2px 8px; text-align: left; white-space: nowrap; }
thead th { position: sticky; top: 0; background: #eee; border-bottom: 2px solid #333; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
td.pass { color: #006d2c; font-weight: bold; } td.fail { color: #b30000; font-weight: bold; }
p.meta { color: #555; font-size: 12px; }
"""


def table_html(path: str | Path, digits: int = 6) -> str:
    """The table at ``path`` as an HTML document."""
    path = Path(path)
    t = read_table(path, digits, max_rows=100_000, max_columns=10_000)
    e = html.escape
    out = [f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>{e(path.name)}</title>",
           f"<style>{CSS}</style></head><body>",
           f"<p class='meta'>{e(path.name)}: {t['n_rows']} rows; numbers to {digits} significant digits.</p>"]
    for b in t["blocks"]:
        out.append("<table><thead><tr>" + "".join(f"<th>{e(c)}</th>" for c in b["columns"]) + "</tr></thead><tbody>")
        for row in b["rows"]:
            out.append("<tr>" + "".join(f"<td class='{c['cls']}'>{e(c['text'])}</td>" for c in row) + "</tr>")
        out.append("</tbody></table>")
    out.append("</body></html>")
    return "\n".join(out)


def write_table_html(table: str | Path, out: str | Path, digits: int = 6) -> None:
    """Write ``table`` as an HTML page to ``out``."""
    Path(out).parent.mkdir(parents=True, exist_ok=True)
    Path(out).write_text(table_html(table, digits))
