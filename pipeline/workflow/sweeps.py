"""Design sweeps (config ``codesign.sweeps``): a base case and axes expanded into ordinary cases.

A sweep names a base case (every field of a codesign case but ``name``) and up to six axes,
each a field path with its values: a case field (``arm``, ``task``, ``optimiser.pop_size``),
``task.<path>`` into the case's task file (``task.mount.base_xyz[2]``) or ``arm.<path>`` into
its arm file (``arm.design_variables.d3.upper``). Its points are the full grid of the values
or a seeded Latin hypercube of ``n`` points. Each point becomes a case of
``codesign.cases``, so the rules (pipeline/rules/codesign.smk), the FMU check and the
reports treat it as a hand-written case:

- its name is derived from its values only (``<sweep>__<label>_<value>__...``), and so are
  its random streams (the default ``seed_namespace`` is ``[codesign, <case name>]``): adding a
  value to an axis adds cases and changes none of the others;
- a ``task.*`` axis gives the case a derived task file, ``results/_build/tasks/<task>_<hash>.yaml``
  (the base file with the overrides; relative table files re-pointed at the base file's
  folder); an ``arm.*`` axis a derived arm file, ``results/_build/arms/<arm>_<hash>.yaml``
  (:func:`casadi_models.arm_files.derived_arms_dir`, found by name like a shipped arm). Both are
  named by a hash of their content (results/_build is the content-keyed cache of every run) and
  validated in memory before they are written, and written only when their content changed,
  so an existing case's inputs keep their time stamps. The user's files are never changed;
- the case's ``sweep`` field records the sweep, its values, the base files and the overrides
  (printed in its summary).

A bad axis, an unknown field path, or a value the field's schema refuses is a
:class:`~pipeline.core.config.ConfigError` naming the sweep, the axis and the value, raised by
the pre-check (:func:`pipeline.workflow.precheck.check_config`) before any job.
"""
from __future__ import annotations

import copy
import hashlib
import itertools
import json
import math
import os
import re
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Mapping

import jsonschema

from casadi_models.arm import ArmFileError
from casadi_models.arm_files import derived_arms_dir, arm_from_data, arm_path, available_arms
from pipeline.core.config import ROOT, SCHEMA, ConfigError, _registry, _with_defaults
import yaml

from pipeline.core.yamlio import YamlFileError, load_yaml
from pipeline.toolkit.sampling import rng_from
from pipeline.toolkit.tasks import TaskFileError, resolve_task_path, task_from_data, validate_task



def derived_tasks_dir() -> Path:
    """Derived task files, content-keyed (one name, one content), beside the derived arm files
    in this workflow's results/_build (never ``$AGRI_ARM_BUILD_CACHE``: see derived_arms_dir)."""
    return derived_arms_dir().parent / "tasks"
SEP = "__"  # between the sweep name and each axis part of a case name
_PATH = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)|\[([0-9]+)\]")


@dataclass(frozen=True)
class Axis:
    """One axis: ``field`` as written, where it points (``case``, ``task`` or ``arm`` file) and
    the key path inside that document."""
    field: str
    target: str
    path: tuple[str | int, ...]
    label: str
    values: tuple[Any, ...] | None
    range: tuple[float, float] | None
    integer: bool
    digits: int


@dataclass(frozen=True)
class SweepCase:
    """One point of a sweep: its case (a codesign case dict) and its derived files."""
    name: str
    values: dict[str, Any]  # axis field -> value
    case: dict
    task_file: str | None = None  # derived task file (relative to the workflow root)
    task_doc: dict | None = None
    arm_doc: dict | None = None  # derived arm file contents (its name: case["arm"])


@dataclass(frozen=True)
class Sweep:
    name: str
    description: str
    kind: str
    axes: tuple[Axis, ...]
    cases: tuple[SweepCase, ...]

    def folder(self, results: str) -> str:
        """Where the sweep's atlas and derived task files go: ``<results>/codesign/sweeps/<name>``."""
        return f"{results}/codesign/sweeps/{self.name}"

    def spec(self) -> dict:
        """The sweep as plain data for the atlas rule (axes, cases and their values)."""
        return {"name": self.name, "description": self.description, "kind": self.kind,
                "axes": [{"field": a.field, "label": a.label, "target": a.target} for a in self.axes],
                "cases": [{"name": c.name, "values": c.values} for c in self.cases]}


# --- field paths ------------------------------------------------------------------------


def parse_field(field: str) -> tuple[str, tuple[str | int, ...]]:
    """``task.mount.base_xyz[2]`` -> (``task``, ("mount", "base_xyz", 2)); ``arm`` and ``task``
    alone, and every other path, are fields of the case (target ``case``)."""
    parts: list[str | int] = []
    pos = 0
    for m in _PATH.finditer(field):
        if m.start() != pos + (1 if pos and field[pos] == "." else 0):
            raise ValueError(f"malformed field path {field!r}")
        parts.append(m.group(1) if m.group(1) is not None else int(m.group(2)))
        pos = m.end()
    if pos != len(field) or not parts or not isinstance(parts[0], str):
        raise ValueError(f"malformed field path {field!r}; allowed: keys joined by '.', list indices as [i]")
    if parts[0] in ("task", "arm") and len(parts) > 1:
        if not isinstance(parts[1], str):
            raise ValueError(f"field path {field!r}: {parts[0]}.<key>... expected")
        return parts[0], tuple(parts[1:])
    return "case", tuple(parts)


def default_label(path: tuple[str | int, ...]) -> str:
    """The last key of a path with its indices, letters and digits only: ``base_xyz[2]`` -> ``base_xyz2``
    (underscores dropped: ``basexyz2``)."""
    i = max(k for k, p in enumerate(path) if isinstance(p, str))
    return re.sub(r"[^A-Za-z0-9]", "", str(path[i])) + "".join(str(p) for p in path[i + 1:])


def _show(path: tuple[str | int, ...]) -> str:
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else p)
    return out


def get_field(doc: Any, path: tuple[str | int, ...], where: str) -> Any:
    """The value at ``path``; :class:`KeyError` with what exists when it does not."""
    node = doc
    for k, p in enumerate(path):
        here = _show(path[:k]) or "the top level"
        if isinstance(p, int):
            if not isinstance(node, list):
                raise KeyError(f"{where}: {here} is not a list")
            if p >= len(node):
                raise KeyError(f"{where}: {here} has {len(node)} items (indices 0..{len(node) - 1})")
        else:
            if not isinstance(node, dict):
                raise KeyError(f"{where}: {here} is not a mapping")
            if p not in node:
                raise KeyError(f"{where}: {here} has no field {p!r}; it has {sorted(map(str, node))}")
        node = node[p]
    return node


def set_field(doc: Any, path: tuple[str | int, ...], value: Any, filled: Any = None) -> None:
    """Set ``path`` in ``doc`` to ``value``; a part missing in ``doc`` but present in ``filled``
    (the document with its schema defaults) is copied from there first."""
    node, full = doc, filled
    for p in path[:-1]:
        if isinstance(node, dict) and p not in node:
            node[p] = copy.deepcopy(full[p])
        node = node[p]
        full = full[p] if full is not None else None
    node[path[-1]] = copy.deepcopy(value)


# --- names ------------------------------------------------------------------------------


def _digest(value: Any, n: int = 6) -> str:
    return hashlib.sha256(json.dumps(value, sort_keys=True).encode()).hexdigest()[:n]


def value_slug(value: Any) -> str:
    """A value as a name part of letters and digits: ``900`` -> ``900``, ``-0.25`` -> ``m0p25``,
    ``tomato7`` -> ``tomato7``; lists joined by ``x``. A value whose part is not a one-to-one
    spelling (a string with other characters, a nested list) gets a short hash of the value, so
    two values never share a name part."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value).replace("-", "m")
    if isinstance(value, float):
        return repr(value).replace("-", "m").replace("+", "").replace(".", "p")
    if isinstance(value, str):
        plain = re.sub(r"[^A-Za-z0-9]", "", Path(value).stem if value.endswith((".yaml", ".yml")) else value)
        return plain if plain == value else f"{plain}h{_digest(value)}"
    if isinstance(value, list) and value and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
        return "x".join(value_slug(v) for v in value)
    return f"h{_digest(value)}"


def case_name(sweep: str, axes: Iterable[Axis], values: Mapping[str, Any]) -> str:
    """``<sweep>__<label>_<value>__...`` in axis order: the name depends on the values only."""
    return SEP.join([sweep] + [f"{a.label}_{value_slug(values[a.field])}" for a in axes])


# --- points -----------------------------------------------------------------------------


def _round(x: float, digits: int, integer: bool) -> float | int:
    if integer:
        return int(round(x))
    return float(f"{x:.{digits}g}")


def points(name: str, axes: tuple[Axis, ...], kind: str, n: int | None, seed: int) -> list[dict[str, Any]]:
    """The sweep's points (axis field -> value): the grid of the values (last axis fastest), or a
    Latin hypercube of ``n`` points from the generator of ``(seed, "sweep", name)``: each axis cut
    into ``n`` strata, one uniform draw in each, the strata permuted independently per axis; a
    range axis maps the draw onto [low, high] (rounded), a value axis picks ``values[floor(u k)]``."""
    if kind == "grid":
        return [dict(zip((a.field for a in axes), combo)) for combo in itertools.product(*(a.values for a in axes))]
    rng = rng_from(seed, "sweep", name)
    out = [{} for _ in range(n)]
    for a in axes:
        u = (rng.permutation(n) + rng.random(n)) / n
        for p, uk in zip(out, u):
            if a.range is not None:
                lo, hi = a.range
                p[a.field] = _round(lo + uk * (hi - lo), a.digits, a.integer)
            else:
                p[a.field] = a.values[min(int(math.floor(uk * len(a.values))), len(a.values) - 1)]
    return out


# --- expansion --------------------------------------------------------------------------


class SweepError(ValueError):
    """A sweep's problem: the field of the config, the sweep, the axis, the value."""

    def __init__(self, fieldname: str, problem: str):
        self.field, self.problem = fieldname, problem
        super().__init__(f"config {fieldname}: {problem}")


def _case_validator():
    schema = load_yaml(SCHEMA.parent / "codesign.schema.yaml")
    schema.pop("$schema", None)
    case = dict(schema["$defs"]["case"], **{"$defs": schema["$defs"]})
    return _with_defaults(jsonschema.Draft202012Validator)(case, registry=_registry(SCHEMA))


def _axes(s: Mapping[str, Any], where: str) -> tuple[Axis, ...]:
    kind = s["design"]["kind"]
    out, labels = [], {}
    for j, a in enumerate(s["axes"]):
        w = f"{where}.axes[{j}]"
        try:
            target, path = parse_field(a["field"])
        except ValueError as exc:
            raise SweepError(f"{w}.field", f"sweep {s['name']!r}: {exc}") from None
        if target == "case" and path[0] in ("name", "sweep"):
            raise SweepError(f"{w}.field", f"sweep {s['name']!r}, axis {a['field']!r}: the case's {path[0]} is set by "
                             "the sweep; allowed: another case field, task.<path> or arm.<path>")
        label = a.get("label") or default_label(path)
        if label in labels:
            raise SweepError(f"{w}.label", f"sweep {s['name']!r}: axes {labels[label]!r} and {a['field']!r} share the "
                             f"label {label!r}; allowed: a distinct label per axis (set label:)")
        labels[label] = a["field"]
        if a["field"] in (x.field for x in out):
            raise SweepError(f"{w}.field", f"sweep {s['name']!r}: axis {a['field']!r} given twice")
        values, rng = a.get("values"), a.get("range")
        if (values is None) == (rng is None):
            raise SweepError(w, f"sweep {s['name']!r}, axis {a['field']!r}: give either values or range")
        if kind == "grid" and values is None:
            raise SweepError(f"{w}.values", f"sweep {s['name']!r}, axis {a['field']!r}: a grid needs values (range "
                             "is for design kind lhs)")
        if values is not None:
            dup = [v for k, v in enumerate(values) if v in values[:k]]
            if dup:
                raise SweepError(f"{w}.values", f"sweep {s['name']!r}, axis {a['field']!r}: value {dup[0]!r} given twice")
        out.append(Axis(a["field"], target, path, label, None if values is None else tuple(values),
                        None if rng is None else (float(rng[0]), float(rng[1])), bool(a.get("integer", False)),
                        int(a.get("digits", 4))))
    return tuple(out)


def _refuse(where: str, sweep: str, axis: str | None, value: Any, problem: str, case: str | None = None) -> SweepError:
    what = f"sweep {sweep!r}" + (f", axis {axis!r}, value {value!r}" if axis else "") + (f" (case {case})" if case else "")
    return SweepError(where, f"{what}: {problem}")


def _shown(path) -> str:
    p = Path(path).resolve()
    return p.relative_to(ROOT).as_posix() if p.is_relative_to(ROOT) else str(path)


def _base_files(base: Mapping[str, Any]) -> tuple[dict, dict]:
    task_raw = load_yaml(resolve_task_path(base["task"]))
    arm_raw = load_yaml(arm_path(base["arm"]))
    return task_raw, arm_raw


def _derive_task(raw: dict, task_file: str, overrides: list[tuple[Axis, Any]]) -> dict:
    """The derived task document: the base file's with the overrides; relative table files
    re-pointed from the derived file's folder to the base file's."""
    filled = validate_task(raw, task_file)
    doc = copy.deepcopy(raw)
    for a, v in overrides:
        try:
            get_field(filled, a.path, f"task file {task_file}")
        except KeyError as exc:
            raise _CaseProblem(a, f"no such field ({exc.args[0]})") from None
        set_field(doc, a.path, v, filled)
    moved = _ground_follows(doc, filled, overrides)
    base_dir = resolve_task_path(task_file).parent
    for s in doc.get("target_sets", []) or []:
        g = s.get("generator") if isinstance(s, dict) else None
        if isinstance(g, dict) and isinstance(g.get("file"), str) and not Path(g["file"]).is_absolute():
            table = Path(os.path.normpath(base_dir / g["file"]))
            # inside the workflow: relative to the derived file's folder (the same in every copy of the
            # workflow, so the derived file's name and content are too); elsewhere: absolute
            g["file"] = (os.path.relpath(table, derived_tasks_dir()) if table.is_relative_to(ROOT)
                         else str(table))
    shown = ", ".join(f"{_show(a.path)} = {v!r}" for a, v in overrides)
    doc["notes"] = list(doc.get("notes") or []) + [f"Derived by a design sweep from {task_file}: {shown}." + moved]
    return doc


def _ground_follows(doc: dict, filled: Mapping, overrides: list[tuple[Axis, Any]]) -> str:
    """An axis that raises the base (``mount.base_xyz[2]``) leaves the ground where it was: the
    file's ``mount.height_above_ground``, when it has one and no axis sets it, moves by the same
    amount (else the case would record the base file's height). Returns the note saying so."""
    z = [v for a, v in overrides if tuple(a.path) == ("mount", "base_xyz", 2)]
    hag = (doc.get("mount") or {}).get("height_above_ground")
    if not z or hag is None or any(tuple(a.path) == ("mount", "height_above_ground") for a, _ in overrides):
        return ""
    new = hag + (z[-1] - filled["mount"]["base_xyz"][2])
    doc["mount"]["height_above_ground"] = new
    return (f" mount.height_above_ground {hag!r} -> {new!r}: the base moved by base_xyz[2], the ground did not "
            "(pipeline/workflow/sweeps.py _ground_follows).")


def _derive_arm(raw: dict, arm_name: str, overrides: list[tuple[Axis, Any]]) -> dict:
    """The derived arm document, named ``<base arm>_<hash of its content>`` (a name must equal its
    file's, and one name must always mean one table)."""
    doc = copy.deepcopy(raw)
    for a, v in overrides:
        try:
            get_field(doc, a.path, f"arm file {_shown(arm_path(arm_name))}")
        except KeyError as exc:
            raise _CaseProblem(a, f"no such field ({exc.args[0]})") from None
        set_field(doc, a.path, v)
    doc.pop("name", None)
    stem = Path(str(arm_path(arm_name))).stem
    doc = {"name": f"{stem}_{_digest(doc, 8)}", **doc}
    return doc


def _build_case(s: Mapping[str, Any], axes: tuple[Axis, ...], values: Mapping[str, Any], name: str,
                results: str, validator) -> SweepCase:
    """One case of the sweep, its derived files checked in memory; raises ``(axis or None, problem)``
    as :class:`_CaseProblem`."""
    case = copy.deepcopy(dict(s["base"]))
    for a in axes:
        if a.target == "case":
            try:
                get_field(case, a.path, "the base case")
            except KeyError as exc:
                raise _CaseProblem(a, f"no such field ({exc.args[0]})") from None
            set_field(case, a.path, values[a.field])
    case = {"name": name, **case}
    errors = sorted(validator.iter_errors(case), key=lambda e: list(e.absolute_path))
    if errors:
        e = errors[0]
        field = _show(tuple(e.absolute_path)) or "the case"
        raise _CaseProblem(None, f"case field {field}: {e.message}")
    sweep = {"name": s["name"], "values": dict(values)}
    overrides: dict[str, dict] = {}
    case_over = {a.field: values[a.field] for a in axes if a.target == "case"}
    if case_over:
        overrides["case"] = case_over
    task_over = [(a, values[a.field]) for a in axes if a.target == "task"]
    arm_over = [(a, values[a.field]) for a in axes if a.target == "arm"]
    task_file = task_doc = arm_doc = None
    if not resolve_task_path(case["task"]).is_file():
        raise _CaseProblem(None, f"no such task file {case['task']}")
    if not arm_path(case["arm"]).is_file():
        raise _CaseProblem(None, f"no such arm file {_shown(arm_path(case['arm']))}; shipped arms: {available_arms()}")
    try:
        task_raw, arm_raw = _base_files(case)
    except YamlFileError as exc:
        raise _CaseProblem(None, f"base file unreadable: {exc}") from None
    if task_over:
        try:
            task_doc = _derive_task(task_raw, case["task"], task_over)
            task_file = _shown(derived_tasks_dir() / f"{Path(case['task']).stem}_{_digest(task_doc, 8)}.yaml")
            task_from_data(task_doc, resolve_task_path(task_file))
        except TaskFileError as exc:
            problem = str(exc).split(": ", 1)[1] if ": " in str(exc) else str(exc)  # without the derived path
            raise _CaseProblem(None, f"task file {case['task']} with this value is refused: {problem}") from None
        sweep["base_task"] = case["task"]
        overrides["task"] = {_show(a.path): v for a, v in task_over}
        case["task"] = task_file
    if arm_over:
        try:
            arm_doc = _derive_arm(arm_raw, case["arm"], arm_over)
            arm_from_data(arm_doc, derived_arms_dir() / f"{arm_doc['name']}.yaml")
        except ArmFileError as exc:
            raise _CaseProblem(None, f"arm file {_shown(arm_path(case['arm']))} with this value is refused: field "
                                     f"'{exc.field}': {exc.problem}") from None
        sweep["base_arm"] = case["arm"]
        overrides["arm"] = {_show(a.path): v for a, v in arm_over}
        case["arm"] = arm_doc["name"]
    if overrides:
        sweep["overrides"] = overrides
    case["sweep"] = sweep
    return SweepCase(name, dict(values), case, task_file, task_doc, arm_doc)


class _CaseProblem(Exception):
    def __init__(self, axis: Axis | None, problem: str):
        self.axis, self.problem = axis, problem
        super().__init__(problem)


def _culprit(s, axes, values, results, validator) -> tuple[Axis, Any, str] | None:
    """The first axis whose value alone (the base elsewhere) is refused, with the problem."""
    for a in axes:
        try:
            _build_case(s, (a,), {a.field: values[a.field]}, f"{s['name']}{SEP}check", results, validator)
        except _CaseProblem as exc:
            return a, values[a.field], exc.problem
    return None


def expand(config: Mapping[str, Any]) -> list[Sweep]:
    """Every sweep of a schema-valid config (defaults filled), expanded and checked in memory.

    Raises :class:`SweepError` (field ``codesign.sweeps[i]...``) naming the sweep, the axis and
    the value for an unknown field path or a value the field's schema refuses; a refused
    combination of values names the case and its values.
    """
    section = config.get("codesign") or {}
    results = f"results/{config['run_name']}"
    validator = _case_validator()
    sweeps, names = [], {c["name"]: "codesign.cases" for c in section.get("cases", []) if "sweep" not in c}
    seen_sweeps: dict[str, int] = {}
    for i, s in enumerate(section.get("sweeps", [])):
        where = f"codesign.sweeps[{i}]"
        if s["name"] in seen_sweeps:
            raise SweepError(f"{where}.name", f"sweep {s['name']!r} is also codesign.sweeps[{seen_sweeps[s['name']]}]; "
                             "allowed: unique sweep names")
        seen_sweeps[s["name"]] = i
        if "name" in s["base"]:
            raise SweepError(f"{where}.base.name", f"sweep {s['name']!r}: the cases are named from their values; "
                             "allowed: a base without name")
        axes = _axes(s, where)
        design = s["design"]
        if design["kind"] == "lhs" and "n" not in design:
            raise SweepError(f"{where}.design.n", f"sweep {s['name']!r}: a Latin hypercube needs n (points)")
        pts = points(s["name"], axes, design["kind"], design.get("n"), design["seed"])
        cases, own = [], {}
        for values in pts:
            name = case_name(s["name"], axes, values)
            if name in own and own[name] != values:
                raise SweepError(f"{where}.axes", f"sweep {s['name']!r}: values {own[name]} and {values} both give "
                                 f"the case name {name!r}; allowed: values whose names differ (set distinct labels, "
                                 "or values of one type per axis)")
            if name in own:  # a Latin hypercube over values may draw one point twice
                continue
            if name in names:
                raise SweepError(f"{where}.name", f"sweep {s['name']!r}: case {name!r} is also in {names[name]}; "
                                 "allowed: case names no other case or sweep has")
            own[name] = values
            try:
                cases.append(_build_case(s, axes, values, name, results, validator))
            except _CaseProblem as exc:
                blamed = (exc.axis, values[exc.axis.field], exc.problem) if exc.axis else \
                    _culprit(s, axes, values, results, validator)
                if blamed:
                    a, v, problem = blamed
                    j = axes.index(a)
                    raise _refuse(f"{where}.axes[{j}]", s["name"], a.field, v, problem) from None
                raise _refuse(where, s["name"], None, None, f"the values {values} together: {exc.problem}",
                              case=name) from None
        for name in own:
            names[name] = f"sweep {s['name']!r}"
        sweeps.append(Sweep(s["name"], s.get("description", ""), design["kind"], axes, tuple(cases)))
    return sweeps


# --- files ------------------------------------------------------------------------------


def write_if_changed(path: Path, text: str) -> bool:
    """Write ``text`` atomically unless the file holds it already (its time stamp then stays, so
    nothing downstream reruns); True when written."""
    path = Path(path)
    try:
        if path.read_text() == text:
            return False
    except OSError:
        pass
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    with os.fdopen(fd, "w") as f:
        f.write(text)
    os.replace(tmp, path)
    return True


def dump_yaml(doc: Any) -> str:
    """A derived file's text (block style, the base file's key order)."""
    return yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=120)


HEADER = "# Written by the pre-check (pipeline/workflow/sweeps.py) for a design sweep: do not edit.\n"


def write_inputs(sweeps: Iterable[Sweep]) -> list[Path]:
    """Write every derived task and arm file (only those whose content changed); return them."""
    written = []
    for s in sweeps:
        for c in s.cases:
            if c.task_doc is not None and write_if_changed(resolve_task_path(c.task_file), HEADER + dump_yaml(c.task_doc)):
                written.append(resolve_task_path(c.task_file))
            if c.arm_doc is not None:
                p = derived_arms_dir() / f"{c.arm_doc['name']}.yaml"
                if write_if_changed(p, HEADER + dump_yaml(c.arm_doc)):
                    written.append(p)
    return written


def check_cases(sweeps: Iterable[Sweep]) -> None:
    """The cross-field checks of a codesign case (pipeline/codesign/settings.py, the task-distance
    and task-size checks, torques of arms without motors) on every sweep case, once its derived
    files exist; a refusal names the sweep, the case and its values."""
    from pipeline.codesign.settings import case as case_settings
    from pipeline.fmu.workflow import check_dynamics_arms
    from pipeline.workflow.checks import cases as case_checks

    for i, s in enumerate(sweeps):
        for c in s.cases:
            try:
                case_settings(c.case, 0)
                case_checks.check({"codesign": {"cases": [c.case]}})
                check_dynamics_arms([], [c.case], "")
            except (ValueError, ConfigError) as exc:
                msg = " ".join(str(exc).split()).replace("codesign.cases[0].", "").replace("cases[0].", "")
                msg = re.sub(r"^config (\(\): )?", "field ", msg)
                raise SweepError(f"codesign.sweeps[{i}]", f"sweep {s.name!r} (case {c.name}, values {c.values}): "
                                 f"{msg}") from None


def apply(config: dict) -> list[Sweep]:
    """Expand the sweeps of a schema-valid ``config``, write their derived files, check their
    cases and append them to ``codesign.cases`` (a case already there, equal, is not added
    twice: the pre-check may run more than once on one config)."""
    sweeps = expand(config)
    if not sweeps:
        return sweeps
    write_inputs(sweeps)
    check_cases(sweeps)
    cases = config["codesign"].setdefault("cases", [])
    have = {c["name"]: c for c in cases}
    for s in sweeps:
        for c in s.cases:
            if c.name not in have:
                cases.append(c.case)
    return sweeps


def sweep_specs(config: Mapping[str, Any]) -> dict[str, dict]:
    """Sweep name -> its atlas spec (axes, cases, values) from a config the pre-check has expanded
    (its cases carry their ``sweep`` field): no file is read, so the rule files can call it."""
    section = config.get("codesign") or {}
    out = {}
    for s in section.get("sweeps", []):
        axes = []
        for a in s["axes"]:
            target, path = parse_field(a["field"])
            axes.append({"field": a["field"], "label": a.get("label") or default_label(path), "target": target})
        cases = [{"name": c["name"], "values": c["sweep"]["values"]} for c in section.get("cases", [])
                 if (c.get("sweep") or {}).get("name") == s["name"]]
        out[s["name"]] = {"name": s["name"], "description": s.get("description", ""),
                          "kind": s["design"]["kind"], "axes": axes, "cases": cases}
    return out
