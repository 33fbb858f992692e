"""Bad inputs on every surface a user edits, refused before any job with the file and field named.

Each case edits the smoke config (config.yaml + smoke.yaml), a task file, an arm file or a
table, then calls the pre-check that the Snakefile and ``bin/run`` share
(:func:`pipeline.workflow.precheck.check_config`) directly. A refusal must be one line naming the config
file, the config field, the edited task/arm file and its field where there is one, and what is
allowed. A few inputs are accepted on purpose; each carries the reason beside it. A handful of
cases go through ``snakemake -n`` and ``bin/run -n`` to show that the shared path refuses them
the same way, without a Python frame.

The 24 inputs of issue 22 are marked ``issue22`` in their ids.
"""
from __future__ import annotations

import ast
import copy
import math
import re
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import pytest
import yaml

from pipeline.core.config import ROOT, ConfigError, _merge, read_config_file
from pipeline.workflow.precheck import check_config

BAD = "bad.yaml"  # the name of the user's config file in the messages
SOURCES = ["config/config.yaml", "config/smoke.yaml", BAD]
BASE: dict = {}
for _f in SOURCES[:2]:
    _merge(BASE, read_config_file(ROOT / _f))
ARMS = ROOT / "casadi_models" / "arms"
TASKS = ROOT / "config" / "tasks"


def _yaml(path: Path) -> dict:
    return yaml.safe_load(path.read_text())


def _write(path: Path, data) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(data if isinstance(data, str) else yaml.safe_dump(data, sort_keys=False))
    return path


@dataclass
class Case:
    id: str
    edit: Callable[[dict, Path], None]  # (config, tmp dir) -> None; writes any file it names
    names: tuple[str, ...] = ()         # substrings the refusal must hold: fields, files, allowed values
    accept: str = ""                    # accepted inputs: the reason


def case(id, edit, *names):
    return Case(id, edit, tuple(names))


def ok(id, edit, reason):
    return Case(id, edit, accept=reason)


# --------------------------------------------------------------------------- editors
def top(**kv):
    return lambda cfg, tmp: cfg.update(kv)


def section(name, **kv):
    return lambda cfg, tmp: cfg[name].update(kv)


def sub(path: str, value):
    """Set config field ``a.b[0].c`` to ``value``."""
    def edit(cfg, tmp):
        node, parts = cfg, re.findall(r"[^.\[\]]+", path)
        for p in parts[:-1]:
            node = node[int(p)] if isinstance(node, list) else node.setdefault(p, {})
        last = parts[-1]
        if isinstance(node, list):
            node[int(last)] = value
        else:
            node[last] = value
    return edit


def cd(i: int, fn):
    """Edit codesign case ``i`` (0: tomato_harvest, 1: sweet_pepper)."""
    return lambda cfg, tmp: fn(cfg["codesign"]["cases"][i])


def both(*edits):
    def edit(cfg, tmp):
        for e in edits:
            e(cfg, tmp)
    return edit


# Task files: a copy of a shipped one (or the table task below), edited, as case 1's task.
TABLE_TASK = {
    "name": "table_task", "source": "tests/test_bad_inputs.py", "units": {"length": "mm", "angle": "deg"},
    "frame": "base", "target_sets": [{"name": "points", "generator": {"kind": "table", "file": "targets.csv"},
                                      "target": {"kind": "position"}}],
}
GOOD_CSV = "x,y,z\n0,600,500\n100,650,700\n-100,550,900\n"


def task(fn=None, base="sweet_pepper", csv: str | None = None, text: str | None = None, case_index: int = 1):
    def edit(cfg, tmp):
        data = copy.deepcopy(TABLE_TASK) if base == "table" else _yaml(TASKS / f"{base}.yaml")
        if fn:
            fn(data)
        if base == "table" or csv is not None:
            _write(tmp / "targets.csv", GOOD_CSV if csv is None else csv)
        p = _write(tmp / "task_under_test.yaml", text if text is not None else data)
        c = cfg["codesign"]["cases"][case_index]
        c["task"] = str(p)
        if base != "sweet_pepper":
            c.pop("task_sizes", None)  # smoke.yaml sizes sweet_pepper's set "fruits"
    return edit


def gen(**kv):
    """Edit the first target set's generator."""
    return lambda d: d["target_sets"][0]["generator"].update(kv)


def scale_lengths(factor):
    """Multiply every length of the sweet-pepper task by ``factor`` (a unit slip)."""
    def fn(d):
        g = d["target_sets"][0]["generator"]
        for k in ("start", "radius", "z"):
            g[k] = [v * factor for v in g[k]]
        g["spacing"] *= factor
        d["mount"]["base_xyz"] = [v * factor for v in d["mount"]["base_xyz"]]
        d["mount"]["height_above_ground"] *= factor
        d["target_sets"][0]["pre_approach"] *= factor
        for k in d["keep_out"]:
            for a in ("x", "y", "z"):
                k[a] = [v * factor for v in k[a]]
    return fn


# Arm files: a copy of a shipped one, edited, written as <name>.yaml into the arm folder (a
# temporary copy of casadi_models/arms, see arms_dir) and added to `arms` by name.
def arm(fn, base="ur5e", name="edited_arm", file_name: str | None = None):
    def edit(cfg, tmp):
        data = _yaml(ARMS / f"{base}.yaml")
        data["name"] = name
        fn(data)
        _write(tmp / "arms" / f"{file_name or name}.yaml", data)
        cfg["arms"] = list(cfg["arms"]) + [file_name or name]
    return edit


def link(i, **kv):
    return lambda d: d["dynamics"]["links"][i].update(kv)


def setk(path: str, value):
    """Set a field of a parsed YAML mapping by a dotted path (list indices as numbers)."""
    def fn(d):
        parts = re.findall(r"[^.\[\]]+", path)
        node = d
        for p in parts[:-1]:
            node = node[int(p)] if isinstance(node, list) else node[p]
        last = parts[-1]
        if isinstance(node, list):
            node[int(last)] = value
        else:
            node[last] = value
    return fn


def joint(i, col, value):
    cols = ["type", "a", "alpha", "d", "theta", "lower", "upper"]
    return lambda d: d["joints"][i].__setitem__(cols.index(col), value)


TP = "codesign.cases[1].task"      # the config field of case 1's task file
TFILE = "task_under_test.yaml"
AFILE = "edited_arm.yaml"

REFUSED = [
    # ---- run_name: stays in its folder (issue 22: .., ., _build)
    case("issue22-run_name-dotdot", top(run_name=".."), "field 'run_name'", "single folder name"),
    case("issue22-run_name-dot", top(run_name="."), "field 'run_name'", "single folder name"),
    case("issue22-run_name-_build", top(run_name="_build"), "field 'run_name'", "_build"),
    case("run_name-logs", top(run_name="logs"), "field 'run_name'", "pipeline's own folder"),
    case("run_name-benchmarks", top(run_name="benchmarks"), "field 'run_name'", "pipeline's own folder"),
    case("run_name-LOGS", top(run_name="LOGS"), "field 'run_name'", "pipeline's own folder"),
    case("run_name-slash", top(run_name="a/b"), "field 'run_name'", "single folder name"),
    case("run_name-parent", top(run_name="../x"), "field 'run_name'", "single folder name"),
    case("run_name-absolute", top(run_name="/tmp/x"), "field 'run_name'", "single folder name"),
    case("run_name-empty", top(run_name=""), "field 'run_name'", "single folder name"),
    case("run_name-space", top(run_name="my run"), "field 'run_name'", "single folder name"),
    case("run_name-hidden", top(run_name=".snakemake"), "field 'run_name'", "single folder name"),
    case("run_name-underscore-first", top(run_name="_mine"), "field 'run_name'", "single folder name"),
    case("run_name-too-long", top(run_name="r" * 65), "field 'run_name'", "1-64"),
    case("run_name-number", top(run_name=5), "field 'run_name'", "string"),
    case("run_name-backslash", top(run_name="a\\b"), "field 'run_name'", "single folder name"),
    # ---- top-level config
    case("seed-negative", top(seed=-1), "field 'seed'", ">= 0"),
    case("seed-float", top(seed=1.5), "field 'seed'", "whole number"),
    case("arms-unknown", top(arms=["tomato7", "nosuch"]), "field 'arms'", "no such arm file"),
    case("section-typo", top(codesing={}), "field 'codesing'", "known fields"),
    case("nan-anywhere", sub("fk_check.tolerance_m", math.nan), "field 'fk_check.tolerance_m'", "finite"),
    # ---- codesign cases: the 8 cross-field rules of issue 22
    case("issue22-weights-count", cd(0, lambda c: c["choice"].update(weights=[1.0])),
         "field 'codesign.cases[0].choice.weights'", "2 non-negative weights"),
    case("issue22-weights-all-zero", cd(0, lambda c: c["choice"].update(weights=[0, 0])),
         "field 'codesign.cases[0].choice.weights'", "not all 0"),
    case("issue22-duplicate-case-name", cd(1, lambda c: c.update(name="tomato_harvest")),
         "field 'codesign.cases'", "unique case names"),
    case("issue22-torque_feasible-0", cd(1, lambda c: c["constraints"][0].update(value=0)),
         "field 'codesign.cases[1].constraints[0].value'", "(0, 1]"),
    case("issue22-arm-without-design-variables", cd(0, lambda c: c.update(arm="ur5e")),
         "field 'codesign.cases[0].arm'", "design_variables"),
    case("issue22-unknown-reference-variable", cd(0, lambda c: c["reference_designs_mm"]["paper_optimum"].update(d9=1)),
         "field 'codesign.cases[0].reference_designs_mm.paper_optimum'", "['d1', 'd3', 'd5', 'd7']"),
    case("issue22-peak_torque-without-reach", cd(1, lambda c: c.update(
        objectives=["peak_torque", "total_length"], choice={"weights": [1, 1]}, constraints=[])),
        "field 'codesign.cases[1].objectives'", "unreachability or sigma"),
    case("issue22-unknown-prefilter-variable", cd(0, lambda c: c["reach"]["prefilter"].update(upper="d4")),
         "field 'codesign.cases[0].reach.prefilter.upper'", "design variable of tomato7"),
    # ---- codesign cases: more
    case("issue22-task_sizes-typo", cd(1, lambda c: c.update(task_sizes={"fruit": {"n_plants": 2}})),
         "field 'codesign.cases[1].task_sizes.fruit'", "no target set 'fruit'", "['fruits']"),
    case("task_sizes-count-of-another-generator", cd(1, lambda c: c.update(task_sizes={"fruits": {"n": 2}})),
         "field 'codesign.cases[1].task_sizes.fruits.n'", "['n_plants', 'per_plant']"),
    case("task_sizes-field-typo", cd(1, lambda c: c.update(task_sizes={"fruits": {"n_plant": 2}})),
         "codesign.cases[1].task_sizes.fruits.n_plant", "known fields"),
    case("task_sizes-zero", cd(1, lambda c: c.update(task_sizes={"fruits": {"n_plants": 0}})),
         "codesign.cases[1].task_sizes.fruits.n_plants", ">= 1"),
    case("task_sizes-on-listed-targets", both(task(base="table"), cd(1, lambda c: c.update(task_sizes={"points": {"n": 3}}))),
         "field 'codesign.cases[1].task_sizes.points.n'", "none (its targets are listed)"),
    case("prefilter-elbow-beyond-joints", cd(0, lambda c: c["reach"]["prefilter"].update(elbow_joint=9)),
         "field 'codesign.cases[0].reach.prefilter.elbow_joint'", "1..7"),
    case("objective-unknown", cd(0, lambda c: c.update(objectives=["sigma", "speed"])),
         "codesign.cases[0].objectives[1]", "one of"),
    case("objectives-empty", cd(0, lambda c: c.update(objectives=[])), "codesign.cases[0].objectives", "should be non-empty"),
    case("objectives-repeated", cd(0, lambda c: c.update(objectives=["sigma", "sigma"])),
         "codesign.cases[0].objectives", "non-unique"),
    case("case-name-with-space", cd(0, lambda c: c.update(name="my case")), "codesign.cases[0].name", "does not match"),
    case("case-task-not-yaml", cd(0, lambda c: c.update(task="config/tasks/tomato_harvest.txt")),
         "codesign.cases[0].task", "does not match"),
    case("case-task-missing", cd(0, lambda c: c.update(task="config/tasks/nosuch.yaml")),
         "field 'codesign.cases[0].task'", "no such task file"),
    case("case-arm-missing", cd(0, lambda c: c.update(arm="nosuch")), "field 'codesign.cases[0].arm'", "no such arm file"),
    case("case-pop-too-small", cd(0, lambda c: c["optimiser"].update(pop_size=2)), "codesign.cases[0].optimiser.pop_size", ">= 4"),
    case("case-pc-above-1", cd(0, lambda c: c["optimiser"].update(pc=1.5)), "codesign.cases[0].optimiser.pc", "<= 1"),
    case("case-dt-zero", cd(0, lambda c: c["motion"].update(dt_s=0)), "codesign.cases[0].motion.dt_s", "> 0"),
    case("case-torque-margin-zero", cd(1, lambda c: c["motion"]["torque_limits"].update(margin=0)),
         "codesign.cases[1].motion.torque_limits.margin", "> 0"),
    case("case-min_reachability-2", cd(0, lambda c: c.update(constraints=[{"name": "min_reachability", "value": 2}])),
         "codesign.cases[0].constraints[0].value", "<= 1"),
    case("case-constraint-unknown", cd(0, lambda c: c.update(constraints=[{"name": "max_mass", "value": 1}])),
         "codesign.cases[0].constraints[0].name", "one of"),
    case("case-weight-negative", cd(0, lambda c: c["choice"].update(weights=[-1, 2])),
         "codesign.cases[0].choice.weights[0]", ">= 0"),
    case("case-restarts-negative", cd(0, lambda c: c["reach"].update(restarts=-1)), "codesign.cases[0].reach.restarts", ">= 0"),
    case("case-tol-zero", cd(0, lambda c: c["reach"].update(tol_pos_mm=0)), "codesign.cases[0].reach.tol_pos_mm", "> 0"),
    case("case-reference-text", cd(0, lambda c: c["reference_designs_mm"]["paper_optimum"].update(d1="long")),
         "codesign.cases[0].reference_designs_mm.paper_optimum.d1", "number"),
    case("case-unknown-field", cd(0, lambda c: c.update(arms=["tomato7"])), "codesign.cases[0].arms", "known fields"),
    case("case-seed-namespace-empty", cd(0, lambda c: c.update(seed_namespace=[])),
         "codesign.cases[0].seed_namespace", "should be non-empty"),
    # ---- studies: the arm family each needs (issue 22: apple_pick.arm prrpr, tomato_harvest.arm ur5e)
    case("issue22-apple_pick-arm-prrpr", section("apple_pick", arm="prrpr"),
         "field 'apple_pick.arm'", "prrpr", "standard-DH 6R arm of the UR type"),
    case("issue22-tomato_harvest-arm-ur5e", section("tomato_harvest", arm="ur5e"),
         "field 'tomato_harvest.arm'", "ur5e", "['d1', 'd3', 'd5', 'd7']"),
    case("apple_pick-arm-tomato7", section("apple_pick", arm="tomato7"), "field 'apple_pick.arm'", "apple6"),
    case("apple_pick-arm-ur5e-tool", section("apple_pick", arm="iiwa14"), "field 'apple_pick.arm'", "6R"),
    case("tomato_prune-arm-apple6", section("tomato_prune", arm="apple6"), "field 'tomato_prune.arm'", "PRRPR"),
    case("tomato_harvest-arm-prubot7", section("tomato_harvest", arm="prubot7"), "field 'tomato_harvest.arm'", "tomato7"),
    case("vine_prune-arm-tomato7", section("vine_prune", arm="tomato7"), "field 'vine_prune.arm'", "['l2', 'l3']"),
    case("vine_prune-section-prubot7", section("vine_prune", arm_section="prubot7"),
         "field 'vine_prune.arm_section'", "RRRR (4 joints)"),
    case("study-arm-missing", section("tomato_prune", arm="nosuch"), "field 'tomato_prune.arm'", "no such arm file"),
    # ---- studies: their settings' cross-field rules, now in the shared pre-check
    case("apple-dt-longer-than-segment", both(sub("apple_pick.trajectory.dt_s", 0.9),
                                              sub("apple_pick.trajectory.segment_duration_s", 0.5)),
         "field 'apple_pick.trajectory.dt_s'", "longer than segment_duration_s"),
    case("apple-min-directions", sub("apple_pick.dexterous.min_directions", 12),
         "field 'apple_pick.dexterous.min_directions'", "1..9"),
    case("apple-hypothesis-limits-reversed", sub("apple_pick.workspace.hypotheses[1].joint_limits_deg", {"1": [90, -90]}),
         "field 'apple_pick.workspace.hypotheses[1].joint_limits_deg.1'", "lo < hi"),
    case("apple-hypothesis-limits-equal", sub("apple_pick.workspace.hypotheses[1].joint_limits_deg", {"1": [90, 90]}),
         "field 'apple_pick.workspace.hypotheses[1].joint_limits_deg.1'", "lo < hi"),
    case("tomato_harvest-band-asymmetric", sub("tomato_harvest.picking.acceptable_deg", [60, 110]),
         "field 'tomato_harvest.picking.acceptable_deg'", "symmetric about 90"),
    case("tomato_harvest-bands-decreasing", sub("tomato_harvest.picking.bands_deg", [30, 20, 10]),
         "field 'tomato_harvest.picking.bands_deg'", "strictly increasing"),
    case("tomato_harvest-region-counts", both(sub("tomato_harvest.task_space.region_counts", [2, 2, 1, 900]),
                                              sub("tomato_harvest.task_space.n_endpoints", 100)),
         "field 'tomato_harvest.task_space.region_counts'", "n_endpoints"),
    case("tomato_harvest-workspace-reversed", sub("tomato_harvest.task_space.workspace_mm.x", [200, -200]),
         "tomato_harvest.task_space.workspace_mm.x", "lo"),
    case("tomato_prune-band-below-base", sub("tomato_prune.task_space.base_height_mm", 2000),
         "field 'tomato_prune.task_space.height_above_ground_mm'", "base_height_mm"),
    case("tomato_prune-paper-outside-bounds", sub("tomato_prune.paper.d1max_mm", 5000),
         "field 'tomato_prune.paper.d1max_mm'", "design bounds"),
    case("vine-design-bounds-reversed", sub("vine_prune.optimisation.design_bounds_m", [1.3, 0.1]),
         "vine_prune.optimisation.design_bounds_m", "lo"),
    case("vine-breakpoints-decreasing", sub("vine_prune.indices.breakpoints_deg", {"2": [0], "4": [90, -90]}),
         "field 'vine_prune.indices.breakpoints_deg.4'", "increasing"),
    case("vine-motions-planner-not-run", sub("vine_prune.motions.planner", "PRM"),
         "field 'vine_prune.motions.planner'", "planning.planners"),
    case("tomato_prune-motions-dt-longer", both(sub("tomato_prune.motions.dt_s", 0.1),
                                                sub("tomato_prune.motions.min_segment_s", 0.05)),
         "field 'tomato_prune.motions.dt_s'", "dt_s <= min_segment_s"),
    case("tomato_harvest-motions-dt-longer", both(sub("tomato_harvest.motions.dt_s", 0.1),
                                                  sub("tomato_harvest.motions.min_segment_s", 0.05)),
         "field 'tomato_harvest.motions.dt_s'", "dt_s <= min_segment_s"),
    case("vine-motions-dt-longer", both(sub("vine_prune.motions.dt_s", 0.1), sub("vine_prune.motions.min_segment_s", 0.05)),
         "field 'vine_prune.motions.dt_s'", "dt_s <= min_segment_s"),
    case("vine-section-not-a-view", both(
        arm(lambda d: (d.update(joints=d["joints"][:3] + [["R", 0, 90, "l3", 0, -120, 120]]), d.pop("dynamics")),
            base="prubot7", name="prubot4_plain"),
        section("vine_prune", arm_section="prubot4_plain")),
        "field 'vine_prune.arm_section'", "not a view of the 7R arm", "readings[2] (twist2_plus90)"),
    case("apple-orchard-range-reversed", sub("apple_pick.orchard.fruit_height_m", [2.6, 0.6]),
         "apple_pick.orchard.fruit_height_m", "lo"),
    # ---- task files: tables read and checked before any job (issue 22: NaN, text, missing column, header only)
    case("issue22-table-nan", task(base="table", csv="x,y,z\n0,600,500\n0,nan,700\n"),
         TP, TFILE, "'target_sets[0].generator.file'", "column 'y' line 3: empty or NaN", "finite numbers"),
    case("issue22-table-text-value", task(base="table", csv="x,y,z\n0,600,500\n0,600,high\n"),
         TP, TFILE, "column 'z' line 3: 'high'", "finite numbers"),
    case("issue22-table-missing-column", task(base="table", csv="x,y\n0,600\n"), TP, TFILE, "no column(s) ['z']"),
    case("issue22-table-header-only", task(base="table", csv="x,y,z\n"), TP, TFILE, "no rows", "at least one"),
    case("table-empty-file", task(base="table", csv=""), TP, TFILE, "cannot be read"),
    case("table-inf", task(base="table", csv="x,y,z\n0,600,inf\n"), TP, TFILE, "column 'z' line 2"),
    case("table-blank-cell", task(base="table", csv="x,y,z\n0,,500\n"), TP, TFILE, "column 'y' line 2"),
    case("table-partial-approach", task(base="table", csv="x,y,z,ax\n0,600,500,1\n"), TP, TFILE, "all of ax, ay, az"),
    case("table-zero-approach", task(base="table", csv="x,y,z,ax,ay,az\n0,600,500,0,0,0\n"), TP, TFILE, "zero vector"),
    case("table-missing-file", task(gen(file="nosuch.csv"), base="table", csv=GOOD_CSV), TP, TFILE, "no such table"),
    case("table-wrong-extension", task(gen(file="targets.txt"), base="table"), TP, TFILE,
         "target_sets[0].generator.file", "does not match"),
    case("table-mm-numbers-declared-m", task(lambda d: d["units"].update(length="m"), base="table"),
         TP, TFILE, "'units.length'", "more than 10 x", "are the lengths in mm?"),
    case("table-m-numbers-declared-mm", task(base="table", csv="x,y,z\n0,0.6,0.5\n0.1,0.65,0.7\n"),
         TP, TFILE, "'units.length'", "less than 1% of", "are the lengths in m?"),
    case("table-all-at-the-base", task(base="table", csv="x,y,z\n0,0,0\n"), TP, TFILE, "'units.length'", "less than 1% of"),
    # ---- task files: ranges, units and plausibility (issue 22: negative range, m/mm slips)
    case("issue22-radius-range-negative", task(gen(radius=[120, 40])), TP, TFILE,
         "'target_sets[0].generator.radius'", "upper - lower = -80 < 0"),
    case("radius-lower-negative", task(gen(radius=[-40, 120])), TP, TFILE, "'target_sets[0].generator.radius'", "radii 0 <="),
    case("z-range-reversed", task(gen(z=[1700, 800])), TP, TFILE, "'target_sets[0].generator.z'", "lower <= upper"),
    case("sector-reversed", task(gen(sector=[-30, -150])), TP, TFILE, "'target_sets[0].generator.sector'", "lower <= upper"),
    case("issue22-task-mm-numbers-declared-m", task(lambda d: d["units"].update(length="m")),
         TP, TFILE, "'units.length'", "more than 10 x the largest reach", "m from the arm base", "are the lengths in mm?"),
    case("issue22-task-m-numbers-declared-mm", task(scale_lengths(1e-3)),
         TP, TFILE, "'units.length'", "less than 1% of the largest reach", "are the lengths in m?"),
    case("task-cm-numbers-declared-m", task(lambda d: (scale_lengths(0.1)(d), d["units"].update(length="m"))),
         TP, TFILE, "'units.length'", "more than 10 x", "are the lengths in cm?"),
    case("task-length-unit-unknown", task(lambda d: d["units"].update(length="inch")), TP, TFILE, "units.length", "one of"),
    case("task-angle-unit-unknown", task(lambda d: d["units"].update(angle="grad")), TP, TFILE, "units.angle", "one of"),
    case("task-frame-unknown", task(lambda d: d.update(frame="tool")), TP, TFILE, "'frame'", "one of"),
    case("task-duplicate-set-names", task(lambda d: d["target_sets"].append(copy.deepcopy(d["target_sets"][0]))),
         TP, TFILE, "'target_sets'", "duplicate set names"),
    case("task-approach-zero", task(lambda d: d["target_sets"][0].update(approach=[0, 0, 0])),
         TP, TFILE, "'target_sets[0].approach'", "non-zero"),
    case("task-cone-reversed", task(lambda d: d["target_sets"][0]["target"].update(angle=[40, 20])),
         TP, TFILE, "'target_sets[0].target.angle'", "lower <= upper"),
    case("task-cone-beyond-180", task(lambda d: d["target_sets"][0]["target"].update(angle=[0, 270])),
         TP, TFILE, "'target_sets[0].target.angle'", "<= 180 deg"),
    case("task-axis-free-asymmetric", task(lambda d: d["target_sets"][0]["target"].update(bounds=[-10, 30]), base="tomato_harvest"),
         TP, TFILE, "'target_sets[0].target.bounds'", "symmetric"),
    case("task-search-bands-miss-bound", task(lambda d: d["target_sets"][0]["target"].update(search_bands=[0, 10, 20]),
                                              base="tomato_harvest"),
         TP, TFILE, "'target_sets[0].target.search_bands'", "containing the bound"),
    case("task-axis-zero", task(lambda d: d["target_sets"][0]["target"].update(axis=[0, 0, 0]), base="tomato_harvest"),
         TP, TFILE, "'target_sets[0].target.axis'", "non-zero"),
    case("task-n-endpoints-small", task(gen(n_endpoints=10), base="tomato_harvest"), TP, TFILE,
         "target_sets[0].generator.n_endpoints", ">= 16"),
    case("task-sector-counts-3", task(gen(sector_counts=[1, 1, 1]), base="tomato_harvest"), TP, TFILE,
         "target_sets[0].generator.sector_counts", "4..4 items"),
    case("task-missing-source", task(lambda d: d.pop("source")), TP, TFILE, "'source'", "required"),
    case("task-unknown-field", task(lambda d: d.update(target_set=[])), TP, TFILE, "'target_set'", "known fields"),
    case("task-n-plants-zero", task(gen(n_plants=0)), TP, TFILE, "target_sets[0].generator.n_plants", ">= 1"),
    case("task-spacing-zero", task(gen(spacing=0)), TP, TFILE, "target_sets[0].generator.spacing", "> 0"),
    case("task-generator-unknown-field", task(gen(spacing_mm=300)), TP, TFILE, "target_sets[0].generator.spacing_mm"),
    case("task-duplicate-key", task(text="name: a\nname: b\n"), TP, TFILE, "'<file>'", "line 2: duplicate key 'name'"),
    case("task-empty-file", task(text=""), TP, TFILE, "'<file>'", "empty file"),
    case("task-not-a-mapping", task(text="- 1\n- 2\n"), TP, TFILE, "'<file>'", "the top level is a list"),
    case("task-keep-out-radius-zero", task(lambda d: d["keep_out"].append(
        {"name": "pole", "kind": "cylinder", "centre": [0, 0], "radius": 0, "z": [0, 100]})),
        TP, TFILE, "keep_out[2].radius", "> 0"),
    # ---- arm files (issue 22: a centre of mass 212 m from its joint, name: not the file name)
    case("issue22-com-212-m", arm(link(1, com=[212500, 0, 113.36])), AFILE, "'dynamics.links[1].com'",
         "from body 2's DH link", "check units.length"),
    case("issue22-name-not-file-name", arm(lambda d: None, file_name="ur5e_copy"), "ur5e_copy.yaml", "'name'",
         "allowed: the file name 'ur5e_copy'"),
    case("com-wrist-1-m", arm(link(4, com=[0, 1000, 0])), AFILE, "'dynamics.links[4].com'", "within"),
    case("inertia-kg-mm2-as-kg-m2", arm(lambda d: d["dynamics"]["links"][2].update(
        inertia=[v * 1e6 for v in d["dynamics"]["links"][2]["inertia"]])), AFILE, "'dynamics.links[2].inertia'",
        "check dynamics.units.inertia"),
    case("inertia-unit-kg-cm2-declared", arm(lambda d: d["dynamics"]["units"].update(inertia="kg m2")), AFILE,
         "'dynamics.units.inertia'", "allowed"),
    case("mass-zero", arm(link(0, mass=0)), AFILE, "'dynamics.links[0].mass'", "> 0"),
    case("mass-unit-unknown", arm(lambda d: d["dynamics"]["units"].update(mass="lb")), AFILE, "'dynamics.units.mass'", "['kg', 'g']"),
    case("inertia-not-positive-definite", arm(link(3, inertia=[0.001, 0.001, -0.001, 0, 0, 0])), AFILE,
         "'dynamics.links[3].inertia'", "positive definite"),
    case("inertia-triangle", arm(link(3, inertia=[0.001, 0.001, 0.01, 0, 0, 0])), AFILE,
         "'dynamics.links[3].inertia'", "triangle inequality"),
    case("links-count", arm(lambda d: d["dynamics"]["links"].pop()), AFILE, "'dynamics.links'", "one body per joint (6)"),
    case("motor-row-short", arm(lambda d: d["dynamics"]["motors"][0].pop()), AFILE, "'dynamics.motors[0]'", "7 entries"),
    case("motor-peak-below-rated", arm(lambda d: d["dynamics"]["motors"].__setitem__(0, [1, 150, 100, 180, 0, 0, 0])),
         AFILE, "'dynamics.motors[0].peak_torque'", ">= rated"),
    case("gravity-zero", arm(lambda d: d["dynamics"].update(gravity=[0, 0, 0])), AFILE, "'dynamics.gravity'", "0 < |g| < 30"),
    case("gravity-mm", arm(lambda d: d["dynamics"].update(gravity=[0, 0, -9810])), AFILE, "'dynamics.gravity'", "0 < |g| < 30"),
    case("arm-mm-numbers-declared-m", arm(lambda d: d["units"].update(length="m")), AFILE, "'units.length'",
         "are the lengths in mm"),
    case("arm-deg-declared-rad", arm(lambda d: d["units"].update(angle="rad")), AFILE, "'joints[0].alpha'", "are the angles in deg?"),
    case("arm-limits-reversed", arm(joint(1, "lower", 360)), AFILE, "'joints[1].lower'", "must be < upper"),
    case("arm-joint-type", arm(joint(0, "type", "X")), AFILE, "'joints[0].type'", "['R', 'P']"),
    case("arm-row-short", arm(lambda d: d["joints"][0].pop()), AFILE, "'joints[0]'", "expected 7"),
    case("arm-columns", arm(lambda d: d.update(columns=["type", "a", "d", "alpha", "theta", "lower", "upper"])),
         AFILE, "'columns'", "must be"),
    case("arm-unknown-field", arm(lambda d: d.update(joint_limits=[])), AFILE, "'joint_limits'", "unknown field"),
    case("arm-convention", arm(lambda d: d.update(convention="craig")), AFILE, "'convention'", "['standard', 'modified']"),
    case("arm-design-variable-reversed", arm(lambda d: d["design_variables"].update(
        d1max={"value": 320, "lower": 1200, "upper": 100}), base="prrpr"), AFILE, "'design_variables.d1max.lower'", "< upper"),
    case("arm-design-variable-unknown-in-table", arm(joint(1, "d", "d9"), base="prrpr"), AFILE, "'joints[1].d'",
         "design variable"),
    case("arm-design-variable-in-own-column", arm(lambda d: (d["design_variables"].update(
        th={"value": 1, "lower": 0, "upper": 2}), joint(1, "theta", "th")(d)), base="prrpr"), AFILE, "'joints[1].theta'",
         "this column needs a angle"),
    case("arm-tube-wall", arm(setk("dynamics.construction.tube", {"outer_diameter": 60, "wall": 40}), base="prrpr"),
         AFILE, "'dynamics.construction.tube.wall'", "outer_diameter / 2"),
    case("arm-density", arm(setk("dynamics.construction.density", 10), base="prrpr"), AFILE,
         "'dynamics.construction.density'", "100..20000"),
    case("arm-module-mm-as-m", arm(lambda d: (d["units"].update(length="m"), _scale_arm(d, 1e-3),
                                               d["dynamics"]["construction"]["modules"][0].update(diameter=90)), base="prrpr"),
         AFILE, "'dynamics.construction.modules[0].diameter'", "check units.length"),
    case("payload-com-far", arm(setk("dynamics.payload.com", [0, 0, -30000]), base="prrpr"), AFILE,
         "'dynamics.payload.com'", "beyond the arm's largest reach"),
    case("payload-radius-far", arm(setk("dynamics.payload.radius", 50000), base="prrpr"), AFILE,
         "'dynamics.payload.radius'", "check units.length"),
    case("tomato_harvest-arm-design-order", both(
        arm(lambda d: d.update(design_variables=dict(reversed(list(d["design_variables"].items())))), base="tomato7"),
        section("tomato_harvest", arm="edited_arm")),
        "field 'tomato_harvest.arm'", "in this order"),
    case("arm-duplicate-key", lambda cfg, tmp: (_write(tmp / "arms" / "dup_arm.yaml", "name: dup_arm\nname: dup_arm\n"),
                                                 cfg.update(arms=list(cfg["arms"]) + ["dup_arm"])),
         "dup_arm.yaml", "line 2: duplicate key"),
]


def _scale_arm(d, f):
    for row in d["joints"]:
        for k in (1, 3):
            if not isinstance(row[k], str):
                row[k] *= f
        if row[0] == "P":
            for k in (5, 6):
                if not isinstance(row[k], str):
                    row[k] *= f
    for v in d.get("design_variables", {}).values():
        for k in ("value", "lower", "upper"):
            v[k] *= f
    c = d["dynamics"]["construction"]
    c["tube"] = {k: v * f for k, v in c["tube"].items()}
    for m in c["modules"]:
        m["diameter"] *= f
        m["length"] *= f
    p = d["dynamics"]["payload"]
    p["com"] = [v * f for v in p["com"]]
    p["radius"] *= f


def _torque_case_without_motors(cfg, tmp):
    data = _yaml(ARMS / "tomato7.yaml")
    data["name"] = "no_motors"
    for k in ("motors", "motor_columns"):
        data["dynamics"].pop(k)
    p = _write(tmp / "arms" / "no_motors.yaml", data)
    cfg["codesign"]["cases"][1]["arm"] = str(p)


REFUSED += [
    case("case-torque-objective-arm-without-motors", _torque_case_without_motors,
         "field 'codesign.cases[1].", "motors"),
]

REFUSED += [
    case("fmu-dynamics-arm-without-motors", both(
        arm(lambda d: (d["dynamics"].pop("motors"), d["dynamics"].pop("motor_columns"))),
        sub("fmu_check.dynamics.arms", ["apple6", "iiwa14", "edited_arm"])),
        "field 'fmu_check.dynamics.arms[2]'", "no motors", AFILE),
]

def explicit(approaches):
    """The sweet-pepper task's first set as explicit points with the given approaches."""
    def fn(d):
        d["target_sets"][0]["generator"] = {"kind": "explicit", "points": [[0, 600, 500], [100, 650, 700]],
                                            "approaches": approaches}
    edit = task(fn)

    def both_(cfg, tmp):
        edit(cfg, tmp)
        cfg["codesign"]["cases"][1].pop("task_sizes", None)  # sized for the plant row, not for listed points
    return both_


REFUSED += [
    case("explicit-approach-zero", explicit([[0, 1, 0], [0, 0, 0]]), TFILE,
         "'target_sets[0].generator.approaches[1]'", "zero vector"),
    case("explicit-approach-count", explicit([[0, 1, 0], [0, 1, 0], [1, 0, 0]]), TFILE,
         "'target_sets[0].generator.approaches'", "3 directions for 2 points"),
]

ACCEPTED = [
    ok("run_name-dash-underscore", top(run_name="pepper-trial_2"), "one folder name of letters, digits, - and _"),
    ok("run_name-64", top(run_name="r" * 64), "64 characters is the stated limit"),
    ok("weights-one-zero", cd(0, lambda c: c["choice"].update(weights=[1, 0])),
       "non-negative and not all 0: a weight of 0 drops an objective from the choice, not from the front"),
    ok("torque_feasible-1", cd(1, lambda c: c["constraints"][0].update(value=1.0)), "the shipped value: peak |tau| <= the limit"),
    ok("task_sizes-valid", cd(1, lambda c: c.update(task_sizes={"fruits": {"n_plants": 2, "per_plant": 5}})),
       "a set and counts the task file has"),
    ok("table-extra-columns", task(base="table", csv="x,y,z,label\n0,600,500,a\n100,650,700,b\n"),
       "columns beyond x, y, z, ax, ay, az are ignored (a label column is allowed)"),
    ok("explicit-one-approach-for-all", explicit([[0, 2, 0]]), "one direction for every point, any length"),
    ok("table-with-approaches", task(base="table", csv="x,y,z,ax,ay,az\n0,600,500,0,1,0\n100,650,700,0,1,0.2\n"),
       "approach columns given together and non-zero"),
    ok("table-in-metres", task(lambda d: d["units"].update(length="m"), base="table",
                               csv="x,y,z\n0,0.6,0.5\n0.1,0.65,0.7\n"), "metre numbers declared m"),
    ok("targets-5x-reach", task(scale_lengths(5.0)),
       "up to 10 x the reach is kept: targets beyond the reach are what unreachability measures"),
    ok("com-at-link-end", arm(link(1, com=[-425, 0, 0])), "at the link's far joint, inside its capsule"),
    ok("arm-copy-named-as-file", arm(lambda d: None, name="ur5e_copy"), "name: equals the file name"),
    ok("tomato_harvest-arm-tomato7-variant", both(
        arm(lambda d: d["design_variables"]["d7"].update(lower=250), base="tomato7", name="tomato7_wide"),
        section("tomato_harvest", arm="tomato7_wide")), "same family: 7R with d1, d3, d5, d7 (other bounds)"),
    ok("apple_pick-arm-apple6-copy", both(arm(lambda d: None, base="apple6", name="apple6_copy"),
                                          section("apple_pick", arm="apple6_copy")), "the UR-type 6R structure"),
    ok("vine-sizes-at-schema-caps", both(sub("vine_prune.optimisation.pop_size", 100000), sub("vine_prune.optimisation.n_gen", 100000)),
       "within the schema caps; the CPU time is stated by bin/run's cost estimate (issue 22, run behaviour), not refused"),
    ok("codesign-sizes-at-schema-caps", both(cd(1, lambda c: c.update(task_sizes={"fruits": {"n_plants": 10000, "per_plant": 10000}})),
                                             cd(1, lambda c: c["optimiser"].update(pop_size=10000, n_gen=10000))),
       "1e8 targets x pop 1e4 x n_gen 1e4 is within the schema caps; bin/run's cost estimate states its CPU time"),
]


@pytest.fixture
def arms_dir(tmp_path, monkeypatch):
    """casadi_models/arms as a temporary folder (links to the shipped files), where an edited
    arm file is written as a user would add one."""
    import casadi_models.arm_files as arm_module

    d = tmp_path / "arms"
    d.mkdir()
    for f in ARMS.iterdir():
        (d / f.name).symlink_to(f)
    monkeypatch.setattr(arm_module, "ARMS_DIR", d)
    return d


def _run(c: Case, tmp: Path):
    cfg = copy.deepcopy(BASE)
    c.edit(cfg, tmp)
    check_config(cfg, SOURCES)


@pytest.mark.parametrize("c", REFUSED, ids=[c.id for c in REFUSED])
def test_refused_before_any_job_naming_file_and_field(c: Case, tmp_path, arms_dir):
    with pytest.raises(ConfigError) as info:
        _run(c, tmp_path)
    msg = str(info.value)
    assert "\n" not in msg, msg
    assert msg.startswith(f"config ({' + '.join(SOURCES)}): field '"), msg
    for s in c.names:
        assert s in msg, f"{s!r} not in: {msg}"
    # the edited task or arm file is named with its own field
    if any(s in (TFILE, AFILE) for s in c.names):
        assert re.search(r"\.(ya?ml): field '[^']+'", msg), msg


@pytest.mark.parametrize("c", ACCEPTED, ids=[c.id for c in ACCEPTED])
def test_accepted_with_reason(c: Case, tmp_path, arms_dir):
    assert c.accept
    _run(c, tmp_path)


def test_suite_size_and_issue_cases():
    assert len(REFUSED) + len(ACCEPTED) >= 100
    issue = [c.id for c in REFUSED + ACCEPTED if c.id.startswith("issue22-")]
    issue += [c.id for c in ACCEPTED if "schema-caps" in c.id]  # accepted: the cost estimate's to state
    assert len(issue) >= 24, issue
    assert len({c.id for c in REFUSED + ACCEPTED}) == len(REFUSED) + len(ACCEPTED)


# ------------------------------------------------------------------ through the shared path
SHARED = ["issue22-run_name-dotdot", "issue22-apple_pick-arm-prrpr", "issue22-weights-all-zero"]


def _as_file(c: Case, tmp: Path) -> Path:
    """The edit of case ``c`` as a user's override file (the difference to the smoke config)."""
    cfg = copy.deepcopy(BASE)
    c.edit(cfg, tmp)
    over = {k: v for k, v in cfg.items() if BASE.get(k) != v}
    return _write(tmp / BAD, over)


@pytest.mark.parametrize("cid", SHARED)
def test_snakemake_dry_run_refuses_in_one_line(cid, tmp_path):
    c = next(c for c in REFUSED if c.id == cid)
    f = _as_file(c, tmp_path)
    out = subprocess.run([str(Path(sys.executable).parent / "snakemake"), "-n", "--cores", "1", "--configfile",
                          str(ROOT / "config/smoke.yaml"), str(f)], cwd=ROOT, capture_output=True, text=True)
    text = out.stdout + out.stderr
    assert out.returncode != 0, text
    assert 'File "' not in text and "Traceback" not in text, text
    line = next(ln for ln in text.splitlines() if ln.startswith("config error: "))
    assert str(f) in line and all(s in line for s in c.names), line
    assert "Job stats" not in text and "rule " not in text, text


def test_bin_run_dry_run_refuses_before_snakemake(tmp_path):
    c = next(c for c in REFUSED if c.id == "issue22-tomato_harvest-arm-ur5e")
    f = _as_file(c, tmp_path)
    out = subprocess.run(["bash", "bin/run", "smoke", "-n", "--configfile", str(f)], cwd=ROOT,
                         capture_output=True, text=True)
    text = out.stdout + out.stderr
    assert out.returncode != 0, text
    assert 'File "' not in text and "Traceback" not in text and "Building DAG" not in text, text
    line = next(ln for ln in text.splitlines() if "config error: " in ln)
    assert str(f) in line and all(s in line for s in c.names), line


# ------------------------------------------------------------------ every raise names file and field
# The modules that run while the config, arm files and task files load. Every ValueError they
# raise reaches the user through check_config as "config (<files>): field '<field>': ...":
# typed errors carry the file and field (ArmFileError, TaskFileError, ConfigError, FieldError);
# the settings modules' plain ValueErrors start with "config <section>.<field>:", which
# pipeline.workflow.checks.as_field_error reads.
LOAD_MODULES = {  # module -> the functions of it that run while loading (None: all but RUNTIME_FUNCTIONS)
    "pipeline/core/config.py": None, "pipeline/workflow/precheck.py": None, "casadi_models/arm_files.py": None,
    "pipeline/workflow/checks/__init__.py": None, "pipeline/workflow/checks/errors.py": None,
    "pipeline/workflow/checks/run_name.py": None,
    "pipeline/workflow/checks/families.py": None, "pipeline/workflow/checks/studies.py": None, "pipeline/workflow/checks/cases.py": None,
    "casadi_models/arm.py": None, "casadi_models/inertia.py": None, "casadi_models/views.py": None,
    "casadi_models/urdf.py": None, "casadi_models/yamlio.py": None, "pipeline/toolkit/tasks.py": None,
    "pipeline/apple_pick/settings.py": None, "pipeline/tomato_harvest/settings.py": None,
    "pipeline/tomato_prune/settings.py": None, "pipeline/vine_prune/settings.py": None,
    "pipeline/codesign/settings.py": None, "pipeline/toolkit/motion.py": {"torque_settings", "motion_settings", "num"},
}
TYPED = {"ArmFileError", "TaskFileError", "ConfigError", "FieldError", "YamlFileError", "_DuplicateKey", "_error",
         "_fail", "fail", "as_field_error"}
# Raises in these modules that are not reached while loading: the arm's methods at run time;
# section_view's ValueErrors are re-raised by parse_view as ArmFileError (file, field);
# tasks.py's sampling (_generate) and _region_corners run on loaded, valid tasks only; urdf.py's
# writer (arm_to_urdf, gravity_rotation) runs in the URDF jobs on loaded arms.
RUNTIME_FUNCTIONS = {"design_vector", "bodies", "_construction_parts", "section_with_defaults", "with_twist",
                     "section_view", "_generate", "_region_corners", "arm_to_urdf", "gravity_rotation"}


def _raises(path: Path, only: set[str] | None):
    tree = ast.parse(path.read_text())
    for fn in ast.walk(tree):
        if isinstance(fn, (ast.FunctionDef, ast.AsyncFunctionDef)) and fn.name not in RUNTIME_FUNCTIONS \
                and (only is None or fn.name in only):
            for node in ast.walk(fn):
                if isinstance(node, ast.Raise) and node.exc is not None:
                    yield fn.name, node


def _message_start(call: ast.Call) -> str:
    if not call.args:
        return ""
    a = call.args[0]
    if isinstance(a, ast.Constant) and isinstance(a.value, str):
        return a.value
    if isinstance(a, ast.JoinedStr):
        return "".join(v.value if isinstance(v, ast.Constant) else "{" + ast.unparse(v.value) + "}" for v in a.values)
    return ""


def test_every_load_time_error_names_file_and_field():
    problems = []
    for rel, only in LOAD_MODULES.items():
        for fn, node in _raises(ROOT / rel, only):
            exc = node.exc
            if isinstance(exc, ast.Name):  # re-raise of a caught error
                continue
            call = exc if isinstance(exc, ast.Call) else None
            name = (call.func.id if call and isinstance(call.func, ast.Name) else
                    call.func.attr if call and isinstance(call.func, ast.Attribute) else "?")
            if name in TYPED:
                start = _message_start(call)
                if name == "ConfigError" and "field '" not in start and not start.startswith("config file {exc}"):
                    problems.append(f"{rel}:{node.lineno} ({fn}): ConfigError without \"field '...'\"")
                continue
            if name == "ValueError" and re.match(r"^config \{(SECTION|where)\}[.\[]", _message_start(call)):
                continue  # "config <section>.<field>: ..." (a settings module)
            problems.append(f"{rel}:{node.lineno} ({fn}): raise {name}({_message_start(call)[:60]!r})")
    assert not problems, "\n".join(problems)
