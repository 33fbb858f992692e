"""What a run builds: the config's ``studies`` list (config/schema/config.schema.yaml).

The rule files define every rule whatever the selection (rules refer to each other's
outputs by path, so a selected study still gets what it needs from another one); only the
final outputs they append to ``TARGETS`` and the inputs of the collecting rules (FMU
summary, reports) follow the selection. This module holds the parts of that decision the
rule files share: which studies run, which registered figures belong to this run, and a
hint for a user's config that names cases but no ``studies``.
"""
from __future__ import annotations

import re
from pathlib import Path
from typing import Any, Iterable, Mapping

from pipeline.core.yamlio import load_yaml

# Every name ``studies`` allows, in the order of the schema's enum.
STUDIES = ("arms", "tomato_harvest", "tomato_prune", "apple_pick", "vine_prune", "baselines", "ik", "fmu_check",
           "codesign")
# Sections of the config that belong to a selectable study (a user's config touching one of
# them means more than its own cases).
STUDY_SECTIONS = ("tomato_harvest", "tomato_prune", "apple_pick", "vine_prune", "baselines", "ik")


def selected_studies(config: Mapping[str, Any]) -> frozenset[str]:
    """The studies of a validated config (schema default: all of :data:`STUDIES`)."""
    return frozenset(config.get("studies", STUDIES))


def selection_hint(config_files: Iterable[str | Path], default: str = "config/config.yaml") -> str | None:
    """A note for a config that sets ``codesign.cases`` and no ``studies``, so runs everything.

    ``config_files`` are the files merged over ``default``. None when some file sets
    ``studies`` or touches a study's section beside ``codesign`` (a deliberate full run,
    as config/smoke.yaml).
    """
    over = [Path(f) for f in config_files if Path(f) != Path(default)]
    data = [(f, load_yaml(f)) for f in over if f.is_file()]
    if not data or any("studies" in d for _, d in data):
        return None
    if any(set(d) & set(STUDY_SECTIONS) for _, d in data):
        return None
    with_cases = [f for f, d in data if (d.get("codesign") or {}).get("cases")]
    if not with_cases:
        return None
    return (f"{with_cases[0]} sets codesign.cases but no 'studies': every study runs (the four papers at "
            f"{default}'s sizes, the IK benchmark, the baselines). To run only your cases, add the line "
            "`studies: [codesign]` to it.")


_WILDCARD = re.compile(r"\{\s*(\w+)\s*(?:,[^{}]*)?\}")


def run_figures(figures: Iterable[Mapping[str, Any]], results: str, studies: Iterable[str],
                fmu_parts: Mapping[str, Any] | None, values: Mapping[str, Iterable[str]]) -> list[dict[str, Any]]:
    """The registered figures (``FIGURES`` of pipeline/rules/common.smk) this run produces.

    A figure belongs to the study of its folder (``<results>/<study>/...``) and is kept
    when that study is selected (a folder that is none of :data:`STUDIES` always); figures
    of the FMU check (``<results>/fmu_check/...``) when ``fmu_parts`` says the part runs: ``summary`` (its tables), ``reference`` (the
    scipy reference figure), ``servo`` and ``torques`` (the FMU studies whose servo and
    torque checks run; the ``{study}`` wildcard is limited to them). The other wildcards
    are limited to ``values`` (e.g. ``arm``: the configured arms, ``case``: the case
    names): a kept figure gets the key ``only`` ({wildcard: allowed values}), which
    pipeline.reporting.pdf applies to the files on disk, so that files of a study or case
    left from an earlier run of another selection do not enter the reports.
    """
    studies = set(studies)
    out = []
    for fig in figures:
        rel = fig["path"][len(results) + 1:] if fig["path"].startswith(f"{results}/") else fig["path"]
        folder = rel.split("/", 1)[0]
        names = set(_WILDCARD.findall(rel))
        only = {k: sorted(set(v)) for k, v in values.items() if k in names}
        if folder == "fmu_check" and fmu_parts is not None:
            if "{" not in rel:
                keep = fmu_parts["reference"] if rel.startswith("fmu_check/reference") else fmu_parts["summary"]
            else:
                part = "torques" if Path(rel).name.startswith("torque") else "servo"
                keep = bool(fmu_parts[part])
                only["study"] = sorted(fmu_parts[part])
        else:
            keep = folder in studies or folder not in STUDIES
        if any(not v for v in only.values()):
            keep = False  # a wildcard with no value in this run (no design sweep, say): no job makes it
        if keep:
            out.append(dict(fig, only=only) if only else dict(fig))
    return out
