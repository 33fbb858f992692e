"""The atlas of a design sweep against its cases' summaries (``results/<run>/codesign/sweeps/<sweep>/atlas.csv``).

Read independently of the code that wrote the atlas (pipeline/codesign/atlas.py): every number
of a row must equal the case's ``summary.json`` (the chosen and initial designs, the front size,
the FMU trajectories passed) to the 10 significant digits the table is printed with. Run by the
report check (:func:`pipeline.reporting.check.check_reports`) and the tests.
"""
from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any, Mapping

from pipeline.core.io import read_json

REL = 1e-9  # the table prints 10 significant digits


def _same(a: float, b: float) -> bool:
    return (math.isnan(a) and math.isnan(b)) or math.isclose(a, b, rel_tol=REL, abs_tol=1e-12)


def _num(text: str) -> float:
    return float(text) if text not in ("", "nan", "NaN") else math.nan


def check_atlas(table: str | Path, summaries: Mapping[str, Mapping[str, Any]]) -> list[str]:
    """Problems: atlas cells that differ from the summaries of their cases (one line each)."""
    problems = []
    with open(table, newline="") as f:
        rows = list(csv.DictReader(f))
    for row in rows:
        name = row["case"]
        if name not in summaries:
            problems.append(f"{table}: case {name} has no summary")
            continue
        d = summaries[name]["details"]
        want = {f"chosen.{k}": v for k, v in d["chosen"].items() if f"chosen.{k}" in row}
        want["initial.reachability"] = d["initial"]["reachability"]
        want["front_size"] = d["front_size"]
        want["fmu_passed"] = sum(1 for t in d.get("fmu", []) if t["passed"])
        want["fmu_total"] = len(d.get("fmu", []))
        for col, v in want.items():
            if not _same(_num(row[col]), float(v)):
                problems.append(f"{table}: case {name}, {col} = {row[col]}; its summary says {v!r}")
        if row["arm"] != d["arm"]:
            problems.append(f"{table}: case {name}, arm = {row['arm']}; its summary says {d['arm']!r}")
    return problems


def check_run_atlases(results: str | Path) -> list[str]:
    """Every atlas of a run folder against the summaries on disk."""
    results = Path(results)
    problems = []
    for table in sorted(results.glob("codesign/sweeps/*/atlas.csv")):
        with open(table, newline="") as f:
            names = [r["case"] for r in csv.DictReader(f)]
        summaries = {}
        for n in names:
            p = results / "codesign" / n / "summary.json"
            if p.is_file():
                summaries[n] = read_json(p)
        problems += check_atlas(table, summaries)
    return problems
