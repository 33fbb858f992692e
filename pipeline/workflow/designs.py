"""The designed-arm cards a run builds (rule design_card, pipeline/rules/designs.smk).

One card per chosen design whose motion the FMU check co-simulates: every codesign case
(``codesign_<case>``) and the study optima of tomato_harvest and tomato_prune. On the top
floor: it knows where each study writes its design, its targets and its FMU check.
"""
from __future__ import annotations

from typing import Iterable, Mapping

#: Studies with an optimum of their own and the files of it: (design file, targets file).
STUDY_DESIGNS = {"tomato_harvest": ("optimum.json", "poses.parquet"),
                 "tomato_prune": ("optimise.json", "task_space.npz")}


def design_cards(config: Mapping, studies: Iterable[str], results: str,
                 fmu_studies: Iterable[str]) -> dict[str, dict[str, str]]:
    """Card name -> its kind, arm and input files (the FMU check of its motion among them)."""
    studies, fmu = set(studies), set(fmu_studies)
    out: dict[str, dict[str, str]] = {}
    for s, (design, targets) in STUDY_DESIGNS.items():
        if s in studies and s in fmu:
            out[s] = {"kind": s, "arm": config[s]["arm"], "design": f"{results}/{s}/{design}",
                      "targets": f"{results}/{s}/{targets}", "summary": f"{results}/{s}/summary.json",
                      "check": f"{results}/fmu_check/{s}/checks.json",
                      "simulated": f"{results}/fmu_check/{s}/simulated.csv"}
    if "codesign" in studies:
        for c in config.get("codesign", {}).get("cases", []):
            key = f"codesign_{c['name']}"
            if key in fmu:
                d = f"{results}/codesign/{c['name']}"
                out[key] = {"kind": "codesign", "case": c["name"], "arm": c["arm"], "task": c["task"],
                            "design": f"{d}/optimum.json", "targets": f"{d}/targets.parquet",
                            "summary": f"{d}/summary.json", "check": f"{results}/fmu_check/{key}/checks.json",
                            "simulated": f"{results}/fmu_check/{key}/simulated.csv"}
    return out
