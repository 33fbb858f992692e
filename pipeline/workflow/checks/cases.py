"""Codesign cases against their task files: sizes that exist, targets at a plausible distance.

- ``task_sizes`` may only name target sets of the case's task file and counts its generator has
  (``n`` of a box, cylinder or canopy face; ``n_models`` of stem sectors; ``n_plants``,
  ``per_plant`` of a plant row).
- The farthest target of every set must lie between :data:`NEAR` and :data:`FAR` times the
  arm's largest reach (:func:`casadi_models.arm.implied_reach` over its design box): a file of mm
  numbers declared ``m`` puts the targets a thousand times too far, the reverse a thousand times
  too near (every design "reaches" them); both are refused naming ``units.length``.
"""
from __future__ import annotations

import math
from typing import Any, Mapping

from casadi_models.arm import implied_reach
from casadi_models.arm_files import load_arm
from pipeline.toolkit.tasks import LENGTH, COUNT_FIELDS, load_task, resolve_task_path, target_extent

from .errors import FieldError

NEAR, FAR = 0.01, 10.0


def check(config: Mapping[str, Any]) -> None:
    for i, c in enumerate((config.get("codesign") or {}).get("cases", [])):
        where = f"codesign.cases[{i}]"
        task = load_task(resolve_task_path(c["task"]))  # check_config has loaded it once already
        sets = {s.name: s for s in task.sets}
        for set_name, sizes in (c.get("task_sizes") or {}).items():
            if set_name not in sets:
                raise FieldError(f"{where}.task_sizes.{set_name}",
                                 f"{c['task']} has no target set {set_name!r}; allowed: {sorted(sets)}")
            kind = sets[set_name].generator["kind"]
            for k in sizes:
                if k not in COUNT_FIELDS.get(kind, ()):
                    raise FieldError(f"{where}.task_sizes.{set_name}.{k}",
                                     f"the set's generator {kind} has no count {k!r}; allowed: "
                                     f"{list(COUNT_FIELDS.get(kind, ())) or 'none (its targets are listed)'}")
        arm = load_arm(c["arm"])
        reach = implied_reach(arm)
        unit = task.length_unit
        for set_name, d in target_extent(task):
            if NEAR * reach <= d <= FAR * reach:
                continue
            word = (f"more than {FAR:g} x" if d > FAR * reach else f"less than {NEAR:.0%} of")
            in_file = d / LENGTH[unit]
            # the unit that would put the farthest target nearest half the reach
            hint = (sorted(LENGTH, key=lambda u: abs(math.log(in_file * LENGTH[u] / (0.5 * reach))))[:1]
                    if in_file > 0 else [])
            in_m = "" if unit == "m" else f" = {d:.4g} m"
            raise FieldError(f"{where}.task", f"{c['task']}: field 'units.length': the targets of set {set_name!r} lie "
                             f"up to {in_file:.4g} {unit}{in_m} from the arm base, {word} the largest reach "
                             f"{reach:.3g} m of arm {arm.name}; allowed: {NEAR:.0%} to {FAR:g} x the reach"
                             + (f" (are the lengths in {hint[0]}?)" if hint and hint[0] != unit else ""))

