"""The run's speed record: every computing rate the run measured, beside the baseline the same
job measured on the same inputs, and the ratio (issue 26: "a speed record that a reader sees").

One row per measurement, read from the run's summaries (nothing is timed here):

* ik: the batched IK engine (all cores and one thread) against Peng et al.'s PSO, per-pose
  IPOPT and roboticstoolbox's ik_LM, each on the same seeded reachable targets, with the
  ratio's interval where the baseline was sized for one (pipeline/ik/baselines.py);
* tomato_prune: our posture search against the paper's penalty solver (same forms), and the
  CasADi posture NLP's batched SQP against IPOPT and the closed form;
* vine_prune: the native OMPL planners' median time of Test 2 against the paper's printed times;
* the design searches (tomato_harvest's NSGA-II, vine_prune's, every codesign case): designs
  evaluated per second of the optimise step, which has no baseline in the run
  (``benchmarks/codesign.py`` measures the loop against its first version, outside the run).

Timings vary with the machine's load: the record states the load where the job recorded it,
and is never compared between runs (tests/fake_cluster/compare.py leaves timings out). Rule
``speed_record`` (pipeline/rules/report.smk) writes ``results/<run>/speed/speed.csv`` and ``.json``.
"""
from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Any, Iterable, Mapping

COLUMNS = ("study", "measured", "unit", "ours", "baseline", "baseline_value", "ratio", "ratio_lo", "ratio_hi", "note")
# the printed table (speed.csv): narrow enough for one page width; speed.json keeps every column
CSV_COLUMNS = ("measured", "unit", "ours", "baseline", "baseline_value", "ratio", "ratio_lo", "ratio_hi")


def _row(study: str, measured: str, unit: str, ours: float | None, baseline: str = "", base: float | None = None,
         ratio: float | None = None, interval: Iterable[float] | None = None, note: str = "") -> dict[str, Any]:
    lo, hi = (list(interval) + [None, None])[:2] if interval else (None, None)
    if ratio is None and ours and base:
        ratio = ours / base
    return {"study": study, "measured": measured, "unit": unit, "ours": ours, "baseline": baseline,
            "baseline_value": base, "ratio": ratio, "ratio_lo": lo, "ratio_hi": hi, "note": note}


def ik_rows(s: Mapping[str, Any]) -> list[dict[str, Any]]:
    rows = s.get("details", {}).get("rows") or []
    out = []
    for arm in dict.fromkeys(r["arm"] for r in rows):
        mine = [r for r in rows if r["arm"] == arm]
        engines = [r for r in mine if r["method"].startswith("engine")]
        if not engines:
            continue
        by = {r["method"]: r for r in mine}
        bases = [("PSO (Peng et al.)", by.get("PSO"), "pso"), ("IPOPT per pose", by.get("IPOPT (casadi.nlpsol)"), "ipopt"),
                 ("roboticstoolbox ik_LM", by.get("roboticstoolbox ik_LM (C++)"), None)]
        t = engines[0]["threads"]
        for e, label in ((engines[0], f"{t} thread{'s' if t != 1 else ''}"), (engines[-1], "1 thread")):
            for name, b, key in bases:
                if b is None:
                    continue
                out.append(_row("ik", f"ik: IK engine, {arm}, {label}", "solves/s", e["solves_per_s"], name,
                                b["solves_per_s"], e.get(f"ratio_vs_{key}") if key else None,
                                e.get(f"ratio_vs_{key}_interval") if key else None,
                                f"{e['n_targets']} seeded reachable targets (baseline: {b['n_targets']} counted); "
                                f"success {e['success_rate']:.3f} vs {b['success_rate']:.3f}"))
    return out


def tomato_prune_rows(s: Mapping[str, Any]) -> list[dict[str, Any]]:
    d = s.get("details", {})
    out = []
    b = d.get("baseline") or {}
    if b.get("seconds_per_form_ours") and b.get("seconds_per_form_paper"):
        out.append(_row("tomato_prune", "tomato_prune: posture search", "forms/s",
                        1 / b["seconds_per_form_ours"], "the paper's solver (penalty, Powell)",
                        1 / b["seconds_per_form_paper"], b.get("speedup"),
                        note=f"the same {b.get('n_forms')} seeded forms, wall time"))
    sol = ((d.get("casadi") or {}).get("agreement") or {}).get("solvers") or {}
    sqp = (sol.get("sqp") or {}).get("forms_per_s")
    for name, label in (("ipopt", "IPOPT, same NLP"), ("closed_form", "the closed form")):
        base = (sol.get(name) or {}).get("forms_per_s")
        if sqp and base:
            out.append(_row("tomato_prune", "tomato_prune: posture NLP, batched SQP", "forms/s", sqp, label, base,
                            note=f"{sol.get('n_forms')} forms"))
    return out


def vine_prune_rows(s: Mapping[str, Any]) -> list[dict[str, Any]]:
    out = []
    for h in s.get("headline", []):
        if "median planner time" in h["quantity"] and "ratio" not in h["quantity"] and h.get("ours") and h.get("paper"):
            planner = h["quantity"].split(", ", 1)[-1]
            out.append(_row("vine_prune", f"vine_prune: Test 2 plans, {planner}", "plans/s", 1 / h["ours"],
                            "the paper (its machine)",
                            1 / h["paper"], note=f"ours {h['ours']:.4g} s, paper {h['paper']:.4g} s; {h['note'].split('. ')[0]}"))
    return out


def search_rows(name: str, s: Mapping[str, Any]) -> list[dict[str, Any]]:
    """Designs per second of a design search (no baseline in the run)."""
    d = s.get("details", {})
    if name.startswith("codesign/") and d.get("n_evaluations") and d.get("optimise_runtime_s"):
        n, t = d["n_evaluations"], d["optimise_runtime_s"]
        what = f"codesign {d.get('case', name)}: design evaluations"
    elif name == "tomato_harvest" and (d.get("optimisation") or {}).get("runtime_s"):
        n, t = d["optimisation"]["n_evaluations"], d["optimisation"]["runtime_s"]
        what = "tomato_harvest: design evaluations"
    else:
        return []
    return [_row(name, what, "designs/s", n / t, note=f"{n} designs in {t:.3g} s of the optimise step (it also "
                 "evaluates the reference designs: a lower bound)")]


def speed_record(summaries: Mapping[str, Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Every row, studies in a fixed order (ik, tomato_prune, vine_prune, then the design searches)."""
    rows = []
    if "ik" in summaries:
        rows += ik_rows(summaries["ik"])
    if "tomato_prune" in summaries:
        rows += tomato_prune_rows(summaries["tomato_prune"])
    if "vine_prune" in summaries:
        rows += vine_prune_rows(summaries["vine_prune"])
    for name in sorted(summaries):
        rows += search_rows(name, summaries[name])
    return rows


def write(rows: list[dict[str, Any]], csv_path: str | Path, json_path: str | Path) -> None:
    """speed.csv (the printed columns, :data:`CSV_COLUMNS`) and speed.json (every column, notes too)."""
    Path(csv_path).parent.mkdir(parents=True, exist_ok=True)
    with open(csv_path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_COLUMNS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    Path(json_path).write_text(json.dumps({"columns": list(COLUMNS), "rows": rows}, indent=2) + "\n")


def plot(rows: list[dict[str, Any]], path: str | Path) -> None:
    """The ratios of the rows with a baseline on a log axis, their intervals as whiskers."""
    import matplotlib.pyplot as plt
    import numpy as np

    from pipeline.core.plotting import save

    r = [x for x in rows if x["ratio"]]
    fig, ax = plt.subplots(figsize=(6.7, 0.36 * max(len(r), 1) + 1.0), layout="constrained")
    if not r:
        ax.text(0.5, 0.5, "no rate with a baseline in this run", ha="center", va="center", transform=ax.transAxes)
        ax.set_axis_off()
        save(fig, path)
        return
    y = np.arange(len(r))[::-1]
    v = np.array([x["ratio"] for x in r], float)
    lo = np.array([x["ratio_lo"] if x["ratio_lo"] else x["ratio"] for x in r], float)
    hi = np.array([x["ratio_hi"] if x["ratio_hi"] else x["ratio"] for x in r], float)
    ax.barh(y, v - 1.0, left=1.0, color=["#2b8cbe" if x >= 1 else "#de2d26" for x in v], alpha=0.8)  # from 1
    ax.errorbar(v, y, xerr=[np.clip(v - lo, 0, None), np.clip(hi - v, 0, None)], fmt="none", ecolor="k", capsize=2, lw=0.8)
    ax.axvline(1.0, color="k", lw=0.8)
    ax.set_xscale("log")
    ax.set_yticks(y, [f"{x['measured'].split(': ', 1)[-1]}\nvs {x['baseline']}" for x in r], fontsize=6.5)
    for study in dict.fromkeys(x["study"] for x in r):        # the study of each group of rows, at its top
        k = next(i for i, x in enumerate(r) if x["study"] == study)
        ax.annotate(study, (1.0, y[k]), xytext=(4, 0), textcoords="offset points", fontsize=7, va="center",
                    xycoords=("axes fraction", "data"), ha="left", color="0.3")
    ax.set_xlabel("ours / baseline, rate ratio (> 1: ours faster)")
    ax.grid(axis="x", alpha=0.3)
    save(fig, path)

