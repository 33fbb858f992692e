"""The arm family each study needs (joint count and types, DH structure, design variables).

A study's code reads its arm's geometry in a closed form (apple_pick's analytic IK, tomato_prune's
posture IK) or optimises named design variables (tomato_harvest's d1, d3, d5, d7; vine_prune's
l2, l3). An arm of another family would fail inside a job (``not enough values to unpack``);
here it is refused by name before any job, with what the study needs and an arm that fits.
"""
from __future__ import annotations

from typing import Any, Callable, Mapping

from casadi_models.arm import Arm, ArmFileError
from casadi_models.arm_files import load_arm

from .errors import FieldError


def _describe(arm: Arm) -> str:
    dv = list(arm.design_names) or "none"
    return f"{arm.convention}-DH {arm.joint_types} ({arm.n} joints), design variables {dv}"


def _apple(arm: Arm) -> str | None:
    from pipeline.apple_pick.analytic_ik import geometry_of

    try:
        geometry_of(arm)
    except ValueError as exc:
        detail = f": {str(exc).split(': ', 1)[-1]}" if arm.joint_types == "RRRRRR" else ""
        return ("a standard-DH 6R arm of the UR type of Guo et al. 2023 Table 2 for the analytic IK "
                f"(alpha 90, 0, 0, 90, -90, 0 deg; e.g. apple6){detail}")
    return None


def _tomato_prune(arm: Arm) -> str | None:
    from pipeline.tomato_prune.geometry import ALPHAS_DEG, TYPES, prrpr_geometry

    need = (f"a modified-DH {TYPES} arm of Ma et al. 2024 Table 1 (alpha {list(ALPHAS_DEG)} deg, zero joint "
            "offsets) with two design variables, the slide and telescope ranges (e.g. prrpr)")
    try:
        prrpr_geometry(arm)
    except ValueError:
        return need
    if len(arm.design_variables) != 2:
        return need
    return None


def _names(types: str, names: tuple[str, ...], example: str, what: str) -> Callable[[Arm], str | None]:
    def check(arm: Arm) -> str | None:
        # in this order: the study reads designs as vectors in the arm file's order
        if arm.joint_types != types or tuple(arm.design_names) != names:
            return (f"{what}: joints {types} ({len(types)} joints) and exactly the design variables "
                    f"{list(names)} in this order (e.g. {example})")
        return None
    return check


# (section, field) -> what the study needs of the arm named there; None = any valid arm file.
FAMILIES: dict[tuple[str, str], Callable[[Arm], str | None]] = {
    ("apple_pick", "arm"): _apple,
    ("tomato_prune", "arm"): _tomato_prune,
    ("tomato_harvest", "arm"): _names("RRRRRRR", ("d1", "d3", "d5", "d7"), "tomato7",
                                      "a 7R arm whose link lengths d1, d3, d5, d7 NSGA-II optimises (Peng et al. 2024)"),
    ("vine_prune", "arm"): _names("RRRRRRR", ("l2", "l3"), "prubot7",
                                  "the 7R Prubot of Molaei & Ghatrehsamani 2022 Table 1 with design lengths l2, l3"),
    ("vine_prune", "arm_section"): _names("RRRR", ("l2", "l3"), "prubot_arm4",
                                          "the 4R arm section of Table 2 with design lengths l2, l3"),
}


def check(config: Mapping[str, Any]) -> None:
    for (section, key), needs in FAMILIES.items():
        name = (config.get(section) or {}).get(key)
        if not isinstance(name, str):
            continue
        try:
            arm = load_arm(name)
        except ArmFileError as exc:  # check_config names the file already; keep its problem
            raise FieldError(f"{section}.{key}", f"arm {name!r} is invalid: {exc}") from None
        problem = needs(arm)
        if problem:
            raise FieldError(f"{section}.{key}", f"arm {name!r} ({arm.path}) is {_describe(arm)}; {section} needs "
                             f"{problem}")
