"""Helpers for ``pipeline/rules/fmu_check.smk``: which manifests can be checked."""
from __future__ import annotations

from pathlib import Path
from typing import Iterable

from pipeline.core.config import ConfigError


CASE_STUDIES = ("codesign",)  # studies with one folder (and one manifest) per case


def manifests_by_study(manifests: Iterable[str], results: str) -> dict[str, str]:
    """``<study>/.../manifest.json`` (relative to the run's folder ``results``) -> {study: path};
    a case of a study with cases (``codesign/<case>/...``) is checked as ``codesign_<case>``."""
    out = {}
    for m in manifests:
        parts = Path(m).parts
        key = f"{parts[0]}_{parts[1]}" if parts[0] in CASE_STUDIES and len(parts) > 2 else parts[0]
        out[key] = f"{results}/{m}"
    return out


def available_studies(manifests: dict[str, str], rules: Iterable) -> list[str]:
    """Studies whose manifest exists or is produced by one of the workflow's ``rules``.

    A study whose planning rule has not landed yet is skipped (and listed in the
    summary) instead of failing the whole workflow on a missing input.
    """
    rules = list(rules)
    return [s for s, m in manifests.items() if Path(m).exists() or any(r.is_producer(m) for r in rules)]


def unavailable_manifests(manifests: dict[str, str], rules: Iterable) -> list[str]:
    """The listed manifests that nothing produces (yet)."""
    ok = set(available_studies(manifests, rules))
    return [m for s, m in manifests.items() if s not in ok]


def manifest_problems(manifests: list[str], results: str, rules: Iterable) -> list[tuple[int, str]]:
    """(index, problem) of every listed manifest that no rule produces and that does not exist.

    Called once every rule file is included (the Snakefile's checks after the includes),
    so a manifest of a study added later, by another rule file, counts as produced. Two
    manifests of one study are refused too: the FMU check keeps one per study.
    """
    rules = list(rules)
    problems, seen = [], {}
    for i, m in enumerate(manifests):
        study = Path(m).parts[0]
        if study in seen:
            problems.append((i, f"{m!r}: a second manifest of study {study!r} (first: {seen[study]!r}); "
                                f"one manifest per study"))
            continue
        seen[study] = m
        path = f"{results}/{m}"
        if not Path(path).exists() and not any(r.is_producer(path) for r in rules):
            produced = sorted({str(o)[len(results) + 1:] for r in rules for o in r.output
                               if str(o).startswith(f"{results}/") and Path(str(o)).name == "manifest.json"})
            problems.append((i, f"{m!r}: no rule produces {path} and it does not exist (manifests the "
                                f"workflow produces: {produced})"))
    return problems


def check_manifests(manifests: list[str], results: str, rules: Iterable, sources: str) -> None:
    """Raise :class:`ConfigError` (config ``sources``, field, problem) for the first bad manifest."""
    for i, problem in manifest_problems(manifests, results, rules):
        raise ConfigError(f"config ({sources}): field 'fmu_check.manifests[{i}]': {problem}")


def check_dynamics_arms(arms: list[str], cases: list[dict], sources: str) -> None:
    """Raise :class:`ConfigError` for an arm of ``fmu_check.dynamics.arms`` that has no motors in its
    arm file (the dynamics FMU needs inertial data and motors), or for a codesign case whose arm has
    none while the case asks for torques (:func:`pipeline.toolkit.objectives.torque_requests`). A
    kinematics-only case asking for none is valid: its FMU torque check does not run
    (:func:`pipeline.toolkit.objectives.torque_check_runs`)."""
    from casadi_models.arm_files import load_arm
    from pipeline.toolkit.objectives import has_motors, torque_requests

    for i, name in enumerate(arms):
        arm = load_arm(name)
        if not has_motors(arm):
            raise ConfigError(f"config ({sources}): field 'fmu_check.dynamics.arms[{i}]': arm {name!r} has no motors "
                              f"in its dynamics block ({arm.path}); the dynamics FMU needs inertial data and motors")
    for i, c in enumerate(cases):
        arm = load_arm(c["arm"])
        asks = torque_requests(c)
        if asks and not has_motors(arm):
            f, v = asks[0]
            raise ConfigError(f"config ({sources}): field 'codesign.cases[{i}].{f}': {v!r} needs joint torques, and arm "
                              f"{c['arm']!r} has no motors in its dynamics block ({arm.path}); the torque objectives, "
                              f"torque_feasible and torque-aware timing need inertial data and motors")
