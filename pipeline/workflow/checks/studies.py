"""Each study section through its own settings checks (``pipeline/<study>/settings.py``).

The rule files build the same settings when they are included; running them here first puts
their refusals in the pre-check that ``bin/run`` and the Snakefile share (one line: file, field,
allowed values) instead of a Snakemake traceback from the rule file.
"""
from __future__ import annotations

from typing import Any, Callable, Mapping

from .errors import FieldError, as_field_error


def _apple(c: Mapping[str, Any]) -> None:
    from pipeline.apple_pick import settings as s

    s.trajectory_settings(c["trajectory"])
    s.limits(c["limits"])
    s.hypotheses(c["workspace"])
    s.dexterous_settings(c["dexterous"])
    if "orchard" in c and "base_height_m" in c:
        from pipeline.toolkit.orchard import orchard_from_config

        orchard_from_config(c["orchard"], c["base_height_m"])


def _tomato_harvest(c: Mapping[str, Any]) -> None:
    from pipeline.tomato_harvest.settings import settings

    settings(c)


def _tomato_prune(c: Mapping[str, Any]) -> None:
    from casadi_models.arm_files import load_arm
    from pipeline.tomato_prune.settings import settings

    settings(c, load_arm(c["arm"]).design_bounds)


def _vine_prune(c: Mapping[str, Any]) -> None:
    from casadi_models.arm_files import arm_path
    from pipeline.vine_prune.readings import changes_arm
    from pipeline.vine_prune.settings import check
    from pipeline.core.yamlio import load_yaml

    check(c)
    for i, r in enumerate(c.get("readings") or []):
        if changes_arm(r) and "view_of" not in load_yaml(arm_path(c["arm_section"])):
            raise FieldError("vine_prune.arm_section", f"{c['arm_section']!r} is not a view of the 7R arm, and reading "
                             f"vine_prune.readings[{i}] ({r.get('name')}) changes the arm; allowed: a view file "
                             "(view_of: <7R arm>, casadi_models/views.py), e.g. prubot_arm4")


def _codesign(c: Mapping[str, Any]) -> None:
    from pipeline.codesign.settings import settings

    settings(c)


def _motions(section: str) -> Callable[[Mapping[str, Any]], None]:
    """A study's ``motions`` block (pipeline/toolkit/motion.py; the motions job reads it)."""
    def check(c: Mapping[str, Any]) -> None:
        from pipeline.toolkit.motion import motion_settings

        if "motions" in c:
            motion_settings(c["motions"], f"{section}.motions")
        if section == "vine_prune" and "motions" in c and "planning" in c:
            planner, run = c["motions"].get("planner"), list(c["planning"].get("planners") or [])
            if planner is not None and planner not in run:
                raise FieldError(f"{section}.motions.planner", f"got {planner!r}, a planner the planning step does not "
                                 f"run; allowed: one of vine_prune.planning.planners {run}")
    return check


CHECKS: dict[str, Callable[[Mapping[str, Any]], None]] = {
    "apple_pick": _apple, "tomato_harvest": _tomato_harvest, "tomato_prune": _tomato_prune,
    "vine_prune": _vine_prune, "codesign": _codesign,
}


def dynamics_arms(config: Mapping[str, Any]) -> None:
    """Every arm whose motions the dynamics FMU checks (``fmu_check.dynamics.arms``, and the arm of
    each codesign case that asks for torques) has inertial data and motors
    (pipeline/rules/fmu_dynamics.smk). A kinematics-only case's torque check is skipped, with
    the reason in the FMU summary (pipeline/workflow/fmu_plan.py)."""
    from casadi_models.arm_files import load_arm
    from pipeline.toolkit.objectives import torque_requests

    dyn = (config.get("fmu_check") or {}).get("dynamics") or {}
    named = [(f"fmu_check.dynamics.arms[{i}]", a) for i, a in enumerate(dyn.get("arms") or [])]
    named += [(f"codesign.cases[{i}].arm", c["arm"]) for i, c in enumerate((config.get("codesign") or {}).get("cases") or [])
              if torque_requests(c)]
    for fieldname, name in named:
        arm = load_arm(name)
        if arm.dynamics is None or not arm.dynamics.motors:
            raise FieldError(fieldname, f"arm {name!r}: {arm.path}: field 'dynamics.motors': no motors; allowed: an "
                             "arm file with dynamics (links or construction) and dynamics.motors, as the dynamics FMU "
                             "checks its motions")


MOTION_CHECKS = {s: _motions(s) for s in ("tomato_harvest", "tomato_prune", "vine_prune")}


def check(config: Mapping[str, Any]) -> None:
    for section, fn in [*CHECKS.items(), *MOTION_CHECKS.items()]:
        if section not in config:
            continue
        try:
            fn(config[section])
        except FieldError:
            raise
        except (ValueError, KeyError, TypeError, IndexError) as exc:
            if isinstance(exc, ValueError):
                raise as_field_error(exc, section) from None
            raise FieldError(section, f"{type(exc).__name__}: {exc}") from None
