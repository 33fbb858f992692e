"""The ``summary.json`` contract: one shape for every study (docs/summary-json.md).

Every study writes ``results/<run>/<study>/summary.json`` (a codesign case
``results/<run>/codesign/<case>/summary.json``) through :func:`pipeline.core.summary.write_summary`;
the reports build their paper-versus-ours tables from these files the same way for every
study. :func:`check_summary` lists what is wrong with one file, so that a study that writes
its summary by other means, or a change to ``write_summary``, cannot break the reports
silently. Standard library only: it runs before any environment exists.

Usage::

    python -m pipeline.core.contract results/<run>      # every summary.json below the folder
    python -m pipeline.core.contract path/to/summary.json

Exit status 0 when every summary found keeps the contract, 1 otherwise (one line per
problem), 2 when no summary is found.
"""
from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Any, Iterator

#: Top-level keys and their types (``bool`` is never accepted where a number is due).
TOP: dict[str, type | tuple[type, ...]] = {
    "study": str, "config": str, "seed": int, "runtime_s": (int, float),
    "headline": list, "details": dict, "assumptions": list, "versions": dict}
#: Keys of a headline row: required ones, then the optional ones.
ROW_REQUIRED = ("quantity", "unit", "paper", "ours", "note", "primary")
ROW_OPTIONAL = ("tolerance", "tolerance_reason", "verdict", "rank")
#: How the reason of a tolerance that only an exact computation can meet starts
#: (pipeline.core.summary.EXACT).
EXACT = "exact"
VERDICTS = ("agrees", "differs", "beyond")
#: Relative slack of the ``agrees`` test, as in :class:`pipeline.core.summary.Headline`.
SLACK = 1e-12


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _top_problems(s: dict, path: Path) -> Iterator[str]:
    for key, typ in TOP.items():
        if key not in s:
            yield f"missing '{key}'"
        elif isinstance(s[key], bool) or not isinstance(s[key], typ):
            name = typ.__name__ if isinstance(typ, type) else " or ".join(t.__name__ for t in typ)
            yield f"'{key}' must be {name}, not {type(s[key]).__name__}"
    for key in sorted(set(s) - set(TOP)):
        yield f"unknown top-level key '{key}' (allowed: {', '.join(TOP)})"
    if isinstance(s.get("study"), str):
        if not s["study"]:
            yield "'study' is empty"
        elif s["study"] not in (path.parent.name, path.parent.parent.name):
            yield f"study '{s['study']}' differs from its folder '{path.parent.name}'"
    if isinstance(s.get("config"), str) and not s["config"]:
        yield "'config' (the run name) is empty"
    if _is_number(s.get("seed")) and s["seed"] < 0:
        yield f"'seed' must be >= 0, not {s['seed']}"
    if isinstance(s.get("runtime_s"), (int, float)) and not isinstance(s["runtime_s"], bool) \
            and not (math.isfinite(s["runtime_s"]) and s["runtime_s"] >= 0):
        yield f"'runtime_s' must be a finite number >= 0 (seconds), not {s['runtime_s']}"
    if isinstance(s.get("headline"), list) and not s["headline"]:
        yield "'headline' is empty: which numbers does this study stand on?"
    if isinstance(s.get("assumptions"), list):
        for i, a in enumerate(s["assumptions"]):
            if not isinstance(a, str) or not a.strip():
                yield f"assumptions[{i}] must be a non-empty string"
    if isinstance(s.get("versions"), dict):
        for name, v in s["versions"].items():
            if not isinstance(v, str) or not v:
                yield f"versions.{name} must be a version string"


def _details_problems(details: dict) -> Iterator[str]:
    method = details.get("method")
    if not isinstance(method, str) or not method.strip():
        yield "details.method must be a non-empty string (what the study computes)"
    if "alerts" in details:
        alerts = details["alerts"]
        if not isinstance(alerts, list) or not alerts:
            yield "details.alerts must be a non-empty list of strings (left out when there is none)"
        else:
            for i, a in enumerate(alerts):
                if not isinstance(a, str) or not a.strip():
                    yield f"details.alerts[{i}] must be a non-empty string"


def _row_problems(row: Any, where: str) -> Iterator[str]:
    if not isinstance(row, dict):
        yield f"{where} must be an object"
        return
    for key in ROW_REQUIRED:
        if key not in row:
            yield f"{where}: missing '{key}'"
    for key in sorted(set(row) - set(ROW_REQUIRED) - set(ROW_OPTIONAL)):
        yield f"{where}: unknown key '{key}' (allowed: {', '.join(ROW_REQUIRED + ROW_OPTIONAL)})"
    for key in ("quantity", "unit", "note"):
        if key in row and not isinstance(row[key], str):
            yield f"{where}.{key} must be a string"
    if isinstance(row.get("quantity"), str) and not row["quantity"].strip():
        yield f"{where}.quantity is empty"
    paper, ours = row.get("paper"), row.get("ours")
    if "paper" in row and paper is not None and not _is_number(paper):
        yield f"{where}.paper must be a finite number or null (no published value)"
    if "ours" in row and not _is_number(ours):
        yield f"{where}.ours must be a finite number"
    yield from _tolerance_problems(row, where)
    yield from _verdict_problems(row, where)
    yield from _primary_problems(row, where)


def _primary_problems(row: dict, where: str) -> Iterator[str]:
    if "primary" in row and not isinstance(row["primary"], bool):
        yield f"{where}.primary must be true or false (a number the study stands on, or not)"
    if "rank" in row:
        rank = row["rank"]
        if isinstance(rank, bool) or not isinstance(rank, int) or rank < 1:
            yield f"{where}.rank must be an integer >= 1 (1 = the study's most important row)"
        elif row.get("primary") is not True:
            yield f"{where}: a rank is only for a primary row"


def _tolerance_problems(row: dict, where: str) -> Iterator[str]:
    tol = row.get("tolerance")
    if tol is not None and not (_is_number(tol) and tol >= 0):
        yield f"{where}.tolerance must be a number >= 0 (in the row's unit) or null"
    if _is_number(tol) and not (isinstance(row.get("tolerance_reason"), str) and row["tolerance_reason"].strip()):
        yield f"{where}: a tolerance needs its tolerance_reason (why this much, stated before the result)"
    if "tolerance_reason" in row and not isinstance(row["tolerance_reason"], str):
        yield f"{where}.tolerance_reason must be a string"
    elif str(row.get("tolerance_reason", "")).startswith(EXACT) and _is_number(tol) and _is_number(row.get("paper")):
        half = 0.5 * 10.0 ** -_printed_decimals(row["paper"])
        if tol > half * (1 + SLACK):
            yield (f"{where}: an '{EXACT}' tolerance is at most half a unit of the paper's last printed digit "
                   f"({half:g}), not {tol:g}")


def _printed_decimals(x: float) -> int:
    s = repr(float(x))
    return 0 if s.endswith(".0") or "." not in s or "e" in s else len(s.split(".")[1])


def _verdict_problems(row: dict, where: str) -> Iterator[str]:
    paper, ours, tol = row.get("paper"), row.get("ours"), row.get("tolerance")
    if "verdict" not in row:
        if _is_number(tol):
            yield f"{where}: a row with a tolerance needs its verdict"
        if "paper" in row and paper is None:
            yield f"{where}: a row without a published value has the verdict 'beyond'"
        return
    verdict = row["verdict"]
    if verdict not in VERDICTS:
        yield f"{where}.verdict must be one of {VERDICTS}, not {verdict!r}"
    elif "tolerance" not in row:
        yield f"{where}: a row with a verdict carries 'tolerance' (a number, or null for 'beyond')"
    elif verdict == "beyond":
        if paper is not None:
            yield f"{where}.verdict 'beyond' is for rows without a published value"
    elif paper is None:
        yield f"{where}.verdict '{verdict}' needs a published value"
    elif not _is_number(tol):
        yield f"{where}.verdict '{verdict}' needs a numeric tolerance"
    elif _is_number(paper) and _is_number(ours):
        within = abs(ours - paper) <= tol * (1 + SLACK)
        if within != (verdict == "agrees"):
            yield (f"{where}.verdict '{verdict}' contradicts |ours - paper| = {abs(ours - paper):g} "
                   f"{'<=' if within else '>'} tolerance {tol:g}")


def _ranking_problems(rows: list[dict]) -> Iterator[str]:
    if rows and not any(r.get("primary") is True for r in rows):
        yield "no headline row is primary: which numbers does this study stand on? (pipeline.core.summary.with_primary)"
    ranks = [r["rank"] for r in rows if isinstance(r.get("rank"), int) and not isinstance(r.get("rank"), bool)]
    dup = sorted({k for k in ranks if ranks.count(k) > 1})
    if dup:
        yield f"headline ranks repeat: {dup} (each primary row has its own)"


def check_summary(path: str | Path) -> list[str]:
    """Problems of one ``summary.json`` (empty when it keeps the contract).

    Each problem is one line that starts with the file's path and names the key, e.g.
    ``results/smoke/ik/summary.json: headline[2].verdict 'agrees' needs a published value``.
    """
    path = Path(path)
    try:
        s = json.loads(path.read_text(), parse_constant=_refuse_constant)
    except (OSError, ValueError) as e:
        return [f"{path}: not readable JSON ({e})"]
    if not isinstance(s, dict):
        return [f"{path}: the top level must be an object"]
    out = list(_top_problems(s, path))
    if isinstance(s.get("details"), dict):
        out += _details_problems(s["details"])
    rows = s.get("headline") if isinstance(s.get("headline"), list) else []
    for i, row in enumerate(rows):
        out += _row_problems(row, f"headline[{i}]")
    out += _ranking_problems([r for r in rows if isinstance(r, dict)])
    return [f"{path}: {p}" for p in out]


def _refuse_constant(name: str) -> None:
    raise ValueError(f"{name} is not JSON (write null)")


def find_summaries(root: str | Path) -> list[Path]:
    """Every ``summary.json`` at or below ``root`` (build caches and .snakemake left out)."""
    root = Path(root)
    if root.is_file():
        return [root]
    return sorted(p for p in root.rglob("summary.json")
                  if ".snakemake" not in p.parts and "_build" not in p.parts)


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if any(a in ("-h", "--help") for a in args):
        print(__doc__.strip())
        return 0
    roots = args or ["results"]
    files = [f for r in roots for f in find_summaries(r)]
    if not files:
        print(f"no summary.json under {', '.join(roots)}")
        return 2
    bad = [p for f in files for p in check_summary(f)]
    for p in bad:
        print(p)
    print(f"{len(files)} summaries, {len(bad)} problems")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
