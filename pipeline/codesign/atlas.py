"""The atlas of a design sweep: its cases side by side (``results/<run>/codesign/sweeps/<sweep>/``).

Every number is read from the cases' own files, never recomputed: the chosen design's
variables, objectives and reachability from ``summary.json`` (``details.chosen``,
``details.initial``), the FMU verdicts and alerts from the same summary, the fronts from
``pareto_front.csv``. What the atlas adds is the comparison:

- ``atlas.csv``: one row per case, its axis values, the chosen design and its objectives,
  the initial design's reachability, the FMU trajectories passed and the checks it fails;
- ``trade_offs.csv``: per numeric axis and quantity, the least-squares slope of the quantity
  against the axis with every other axis held (a linear model of all numeric axes plus one
  level per value of each categorical axis), per unit and per 100 units of the axis (e.g.
  reachability gained per 100 mm of mount height); per categorical axis the mean of each
  quantity per value and its difference to the first value;
- ``vs_axes.png`` (quantities against each axis), ``fronts.png`` (the fronts overlaid).
"""
from __future__ import annotations

import textwrap

import json
from pathlib import Path
from typing import Any, Mapping

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from pipeline.core.plotting import save  # noqa: E402

STATUS_OK = "passes"


def _cell(v: Any) -> Any:
    """An axis value as a table cell: numbers and strings as they are, lists as JSON."""
    return v if isinstance(v, (int, float, str)) and not isinstance(v, bool) else json.dumps(v)


def failed_checks(summary: Mapping[str, Any]) -> list[str]:
    """The checks a case fails, from its summary: FMU trajectories that failed, and each alert."""
    d = summary["details"]
    out = [f"FMU: {t['name']}" for t in d.get("fmu", []) if not t["passed"]]
    out += [str(a) for a in d.get("alerts", [])]
    return out


def quantities(summaries: Mapping[str, Mapping[str, Any]]) -> list[str]:
    """Columns of the chosen design compared across cases: reachability, every objective and
    every design variable ([mm]) of any case, in first-seen order."""
    names = ["reachability"]
    for s in summaries.values():
        for k, v in s["details"]["chosen"].items():
            if k in ("solved_share", "sigma_deg") or k.startswith("motion_set_") or not isinstance(v, (int, float)):
                continue
            if k not in names:
                names.append(k)
    return names


def atlas_table(spec: Mapping[str, Any], summaries: Mapping[str, Mapping[str, Any]]) -> pd.DataFrame:
    """One row per case of ``spec`` (:meth:`pipeline.workflow.sweeps.Sweep.spec`), from its summary.

    Columns: ``case``, one per axis label (its value), ``arm``, ``chosen.<quantity>`` (reachability
    as a share 0-1, objectives in their units, design variables in mm, as in the summary),
    ``initial.reachability``, ``front_size``, ``fmu_passed``, ``fmu_total``, ``n_failed``
    (checks failed) and ``failed`` (their list, ``passes`` when none)."""
    qs = quantities(summaries)
    rows = []
    for c in spec["cases"]:
        s = summaries[c["name"]]
        d = s["details"]
        row = {"case": c["name"]}
        row.update({a["label"]: _cell(c["values"][a["field"]]) for a in spec["axes"]})
        row["arm"] = d["arm"]
        row.update({f"chosen.{q}": d["chosen"].get(q, np.nan) for q in qs})
        row["initial.reachability"] = d["initial"]["reachability"]
        row["front_size"] = d["front_size"]
        row["fmu_passed"] = sum(1 for t in d.get("fmu", []) if t["passed"])
        row["fmu_total"] = len(d.get("fmu", []))
        fails = failed_checks(s)
        row["n_failed"] = len(fails)
        row["failed"] = "; ".join(fails) or STATUS_OK
        rows.append(row)
    return pd.DataFrame(rows)


def _numeric(col: pd.Series) -> bool:
    return pd.api.types.is_numeric_dtype(col) and col.nunique() > 1


def trade_offs(spec: Mapping[str, Any], table: pd.DataFrame) -> pd.DataFrame:
    """Per axis and quantity: a numeric axis's slope (least squares, every other axis held), a
    categorical axis's mean per value and its difference to the first value."""
    labels = [a["label"] for a in spec["axes"]]
    qcols = [c for c in table.columns if c.startswith("chosen.")]
    num = [lab for lab in labels if _numeric(table[lab])]
    cat = [lab for lab in labels if lab not in num and table[lab].nunique() > 1]
    cols = [np.ones(len(table))] + [table[lab].to_numpy(float) for lab in num]
    for lab in cat:
        levels = list(dict.fromkeys(table[lab]))
        cols += [(table[lab] == v).to_numpy(float) for v in levels[1:]]
    X = np.column_stack(cols)
    rows = []
    for q in qcols:
        y = table[q].to_numpy(float)
        ok = np.isfinite(y)
        if ok.sum() < 2:
            continue
        coef, *_ = np.linalg.lstsq(X[ok], y[ok], rcond=None)
        resid = y[ok] - X[ok] @ coef
        ss = float(np.sum((y[ok] - y[ok].mean()) ** 2))
        r2 = 1.0 - float(np.sum(resid ** 2)) / ss if ss > 0 else 1.0
        for k, lab in enumerate(num):
            rows.append({"axis": lab, "quantity": q[len("chosen."):], "kind": "slope", "value": "",
                         "per_unit": coef[1 + k], "per_100": 100.0 * coef[1 + k], "mean": np.nan,
                         "delta_vs_first": np.nan, "r2": r2, "n_cases": int(ok.sum())})
        for lab in cat:
            levels = list(dict.fromkeys(table[lab]))
            first = float(np.nanmean(y[(table[lab] == levels[0]).to_numpy()]))
            for v in levels:
                m = float(np.nanmean(y[(table[lab] == v).to_numpy()]))
                rows.append({"axis": lab, "quantity": q[len("chosen."):], "kind": "by value", "value": str(v),
                             "per_unit": np.nan, "per_100": np.nan, "mean": m, "delta_vs_first": m - first,
                             "r2": r2, "n_cases": int(ok.sum())})
    return pd.DataFrame(rows, columns=["axis", "quantity", "kind", "value", "per_unit", "per_100", "mean",
                                       "delta_vs_first", "r2", "n_cases"])


def _unit(q: str, summaries: Mapping[str, Mapping[str, Any]]) -> str:
    if q == "reachability":
        return "share"
    if q.endswith("_mm"):
        return "mm"
    if q.endswith("_m"):
        return "m"
    if q == "collision_free_reachability":
        return "share"
    for s in summaries.values():
        for h in s.get("headline", []):
            if h["quantity"] == f"{q} of the chosen design":
                return h["unit"]
    return "-"


def plot_vs_axes(spec: Mapping[str, Any], table: pd.DataFrame, summaries: Mapping[str, Mapping[str, Any]],
                 path: str | Path) -> None:
    """Each quantity of the chosen design (rows) against each axis (columns); cases that share
    the other axes' values joined by a line; cases failing a check drawn as red crosses."""
    labels = [a["label"] for a in spec["axes"]]
    qcols = [c for c in table.columns if c.startswith("chosen.")]
    fig, axes = plt.subplots(len(qcols), len(labels), figsize=(min(3.3 * len(labels), 6.7), min(1.5 * len(qcols), 7.2)),
                             squeeze=False, layout="constrained")
    for j, lab in enumerate(labels):
        others = [o for o in labels if o != lab]
        numeric = pd.api.types.is_numeric_dtype(table[lab])
        levels = list(dict.fromkeys(table[lab]))
        x_of = (lambda v: float(v)) if numeric else (lambda v: levels.index(v))
        groups = table.groupby(others, sort=False) if others else [((), table)]
        for i, q in enumerate(qcols):
            ax = axes[i, j]
            for key, g in groups:
                g = g.sort_values(lab, key=lambda s: s.map(x_of))
                key = key if isinstance(key, tuple) else (key,)
                ax.plot(g[lab].map(x_of), g[q], "o-", ms=4, lw=1, alpha=0.8,
                        label=", ".join(f"{o} {v}" for o, v in zip(others, key)) if i == 0 else None)
            if i == 0 and others:  # above its column: the lines fill the axes
                ax.legend(fontsize=7, title="other axes", title_fontsize=7, loc="lower center",
                          bbox_to_anchor=(0.5, 1.02), ncol=2)
            bad = table[table["n_failed"] > 0]
            ax.plot(bad[lab].map(x_of), bad[q], "x", color="r", ms=8, mew=1.5)
            if not numeric:
                ax.set_xticks(range(len(levels)), [str(v) for v in levels], fontsize=7)
            if i == len(qcols) - 1:
                ax.set_xlabel(lab, fontsize=8)
            if j == 0:
                name = q[len('chosen.'):]
                ax.set_ylabel(textwrap.fill(name.replace("_", " "), 14) + f"\n[{_unit(name, summaries)}]", fontsize=7)
            ax.tick_params(labelsize=7)
    fig.suptitle(f"sweep {spec['name']}: chosen design vs each axis\n({len(table)} cases; red x: fails a check)",
                 fontsize=9)
    save(fig, path)


def plot_fronts(spec: Mapping[str, Any], fronts: Mapping[str, pd.DataFrame], summaries: Mapping[str, Mapping[str, Any]],
                path: str | Path) -> None:
    """Every case's final front on its first two objectives, overlaid, the chosen design starred."""
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    # the objectives: headline rows "<objective> of the chosen design" whose objective is a value of
    # the chosen design (not the reachability rows, not their collision-free twins)
    first = next(iter(summaries.values()))
    chosen = first["details"]["chosen"]
    objs = [q for q in (h["quantity"][: -len(" of the chosen design")] for h in first["headline"]
                        if h["quantity"].endswith(" of the chosen design"))
            if q in chosen and q not in ("reachability", "collision_free_reachability")]
    a, b = (objs + objs)[:2] if objs else ("reachability", "reachability")
    cmap = plt.get_cmap("viridis")
    n = len(spec["cases"])
    for k, c in enumerate(spec["cases"]):
        f, ch = fronts[c["name"]], summaries[c["name"]]["details"]["chosen"]
        colour = cmap(k / max(n - 1, 1))
        if a in f and b in f:
            f = f.sort_values(b)
            ax.plot(f[b], f[a], ".-", color=colour, ms=3, lw=0.8, label=c["name"].split("__", 1)[-1])
        ax.plot(ch.get(b), ch.get(a), "*", color=colour, ms=10, mec="k", mew=0.4)
    ax.set_xlabel(f"{b} [{_unit(b, summaries)}]", fontsize=8)
    ax.set_ylabel(f"{a} [{_unit(a, summaries)}]", fontsize=8)
    arms = sorted({s["details"]["arm"] for s in summaries.values()})
    ax.set_title(f"sweep {spec['name']}: fronts of {n} cases (stars: chosen designs; arms {', '.join(arms)})",
                 fontsize=8)
    ax.legend(fontsize=7, ncol=2 if n > 6 else 1, loc="best")
    ax.tick_params(labelsize=7)
    save(fig, path)


def write_atlas(spec: Mapping[str, Any], summaries: Mapping[str, Mapping[str, Any]],
                fronts: Mapping[str, pd.DataFrame], out: Mapping[str, str]) -> dict[str, Any]:
    """Write the atlas files (``out``: table, trade_offs, json, vs_axes, fronts); return its JSON."""
    table = atlas_table(spec, summaries)
    tr = trade_offs(spec, table)
    table.to_csv(out["table"], index=False, float_format="%.10g")
    tr.to_csv(out["trade_offs"], index=False, float_format="%.6g")
    plot_vs_axes(spec, table, summaries, out["vs_axes"])
    plot_fronts(spec, fronts, summaries, out["fronts"])
    result = {"sweep": spec["name"], "description": spec.get("description", ""), "kind": spec["kind"],
              "axes": spec["axes"], "n_cases": len(table),
              "failing_cases": table.loc[table["n_failed"] > 0, "case"].tolist(),
              "cases": json.loads(table.to_json(orient="records")),
              "trade_offs": json.loads(tr.to_json(orient="records"))}
    Path(out["json"]).write_text(json.dumps(result, indent=2) + "\n")
    return result
