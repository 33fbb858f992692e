"""The validated config section ``codesign`` as frozen settings, with the checks a JSON
schema cannot make (objectives and weights agree, design variables named by the pre-filter
and the reference designs exist in the arm file). Errors name the field."""
from __future__ import annotations

import copy
from dataclasses import dataclass
from typing import Any, Mapping

from casadi_models.arm_files import load_arm
from casadi_models.minimax import design_limits
from pipeline.toolkit.motion import TorqueSettings, torque_settings
from pipeline.toolkit.objectives import (TORQUE_NAMES, TORQUE_SKIPPED, has_motors, torque_check_runs,  # noqa: F401
                                         torque_requests)
from pipeline.toolkit.optimisation import NSGA2Settings
from pipeline.toolkit.reach import Escalation

SECTION = "codesign"


def _fail(field: str, got: Any, allowed: str) -> None:
    raise ValueError(f"config {SECTION}.{field}: got {got!r}; allowed: {allowed}")


@dataclass(frozen=True)
class Reach:
    restarts: int
    max_iter: int
    tol_pos_m: float
    tol_rot_deg: float
    warm_start: bool
    prefilter: dict | None
    escalation: Escalation = Escalation()
    batch: bool = True  # an NSGA-II generation's designs share engine calls (Evaluator.batch)


@dataclass(frozen=True)
class Motion:
    n_targets: int
    segment_min_s: float
    dt_s: float
    margin: float
    torque: TorqueSettings = TorqueSettings()


@dataclass(frozen=True)
class Case:
    name: str
    description: str
    arm: str
    task: str
    task_sizes: dict
    namespace: tuple[str, ...]
    reach: Reach
    objectives: tuple[str, ...]
    constraints: tuple[tuple[str, float], ...]
    optimiser: NSGA2Settings
    weights: tuple[float, ...]
    reference_designs: dict[str, dict[str, float]]  # name -> {variable: value [m]}
    motion: Motion
    seed_designs: bool = True  # the arm file's and the reference designs enter NSGA-II's first population


def case(c: Mapping[str, Any], i: int) -> Case:
    where = f"cases[{i}]"
    arm = load_arm(c["arm"])
    if not arm.design_variables:
        _fail(f"{where}.arm", c["arm"], "an arm file with design_variables")
    names = arm.design_names
    objs = tuple(c["objectives"])
    ch = c.get("choice", {})
    w = tuple(float(x) for x in ch.get("weights", [1.0] * len(objs)))
    if len(w) != len(objs) or sum(w) <= 0:
        _fail(f"{where}.choice.weights", list(w), f"{len(objs)} non-negative weights (one per objective), not all 0")
    cons = tuple((g["name"], float(g["value"])) for g in c.get("constraints", []))
    torque_used = sorted(set(objs) & set(TORQUE_NAMES) | {n for n, _ in cons if n in TORQUE_NAMES})
    if not has_motors(arm):
        for fieldname, what in torque_requests(c):
            _fail(f"{where}.{fieldname}", what, f"an objective, constraint or timing without torques: {what} needs "
                  f"inertial data and motors (a dynamics block with motors), and arm {arm.name} "
                  f"({arm.path}) is kinematics-only")
    if torque_used:
        if not ({"unreachability", "sigma"} & set(objs) or any(n == "min_reachability" for n, _ in cons)):
            _fail(f"{where}.objectives", list(objs), f"with {torque_used} also unreachability or sigma, or the "
                  "constraint min_reachability (a design reaching nothing has an empty motion set)")
    for k, (n, v) in enumerate(cons):
        if n == "torque_feasible" and v <= 0:
            _fail(f"{where}.constraints[{k}].value", v, "torque_feasible: a peak |tau| / limit in (0, 1]")
    if "minimax_limits" in objs:
        try:
            design_limits(arm)
        except ValueError as exc:
            _fail(f"{where}.objectives", list(objs), f"minimax_limits needs design variables as upper joint limits ({exc})")
    r = c["reach"]
    pre = r.get("prefilter")
    if pre:
        for k in ("shoulder", "upper", "fore", "tool"):
            if pre[k] not in names:
                _fail(f"{where}.reach.prefilter.{k}", pre[k], f"a design variable of {arm.name}: {list(names)}")
        if pre["elbow_joint"] > arm.n:
            _fail(f"{where}.reach.prefilter.elbow_joint", pre["elbow_joint"], f"1..{arm.n}")
    refs = {}
    for name, d in c.get("reference_designs_mm", {}).items():
        bad = sorted(set(d) - set(names))
        if bad:
            _fail(f"{where}.reference_designs_mm.{name}", bad, f"design variables of {arm.name}: {list(names)}")
        refs[name] = {k: float(v) * 1e-3 for k, v in d.items()}
    o, m = c["optimiser"], c["motion"]
    return Case(
        name=c["name"], description=c.get("description", ""), arm=c["arm"], task=c["task"],
        task_sizes=dict(c.get("task_sizes", {})),
        namespace=tuple(c.get("seed_namespace", [SECTION, c["name"]])),
        reach=Reach(int(r["restarts"]), int(r["max_iter"]), r["tol_pos_mm"] * 1e-3, float(r["tol_rot_deg"]),
                    bool(r["warm_start"]), dict(pre) if pre else None, Escalation(**r.get("escalation", {})),
                    bool(r.get("batch", True))),
        objectives=objs, constraints=cons,
        optimiser=NSGA2Settings(int(o["pop_size"]), int(o["n_gen"]), float(o["pc"]), float(o["pm"]),
                                float(o["eta_c"]), float(o["eta_m"]), o.get("beta"), int(o["patience"])),
        weights=w, reference_designs=refs,
        motion=Motion(int(m["n_targets"]), float(m["segment_min_s"]), float(m["dt_s"]), float(m["margin"]),
                      torque_settings(m.get("torque_limits"), f"{SECTION}.{where}.motion.torque_limits")),
        seed_designs=bool(o.get("seed_designs", True)))




def settings(section: Mapping[str, Any]) -> dict[str, Case]:
    """Case name -> frozen settings, from the filled section."""
    cases = [case(c, i) for i, c in enumerate(section.get("cases", []))]
    names = [c.name for c in cases]
    if len(set(names)) != len(names):
        _fail("cases", names, "unique case names")
    return {c.name: c for c in cases}


def section_with_defaults(section: Mapping[str, Any] | None = None) -> dict:
    """A copy of ``codesign`` validated against its schema with the defaults filled (tests)."""
    from pipeline.core.config import SCHEMA, _with_defaults
    from jsonschema import Draft202012Validator

    from pipeline.core.yamlio import load_yaml

    out = copy.deepcopy(dict(section or {}))
    schema = load_yaml(SCHEMA.parent / f"{SECTION}.schema.yaml")
    schema.pop("$schema", None)
    cls = _with_defaults(Draft202012Validator)
    errors = list(cls(schema).iter_errors(out))
    if errors:
        raise ValueError(f"config {SECTION}: {errors[0].message}")
    return out

