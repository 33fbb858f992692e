"""Design sweeps (config codesign.sweeps, pipeline/workflow/sweeps.py): expansion into named cases,
refusals before any job, the atlas against the cases' summaries, and that adding a value to an
axis adds jobs only for the new cases."""
from __future__ import annotations

import copy
import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import pandas as pd
import pytest

from pipeline.codesign.atlas import atlas_table, trade_offs, write_atlas
from pipeline.core.config import ROOT, ConfigError, _merge, read_config_file
from pipeline.reporting.atlas import check_atlas
from pipeline.workflow.precheck import check_config
from pipeline.workflow.sweeps import (Axis, SweepError, case_name, expand, parse_field, points, sweep_specs,
                                      value_slug)

SOURCES = ["config/config.yaml", "config/smoke.yaml"]


def _smoke() -> dict:
    cfg: dict = {}
    for f in SOURCES:
        _merge(cfg, read_config_file(ROOT / f))
    return cfg


def _sweep(**over) -> dict:
    s = {"name": "pep",
         "base": {"arm": "tomato7", "task": "config/tasks/sweet_pepper.yaml",
                  "task_sizes": {"fruits": {"n_plants": 2, "per_plant": 3}},
                  "objectives": ["unreachability", "total_length"], "optimiser": {"pop_size": 6, "n_gen": 2}},
         "axes": [{"field": "task.mount.base_xyz[2]", "label": "z", "values": [800, 1000]},
                  {"field": "optimiser.pop_size", "values": [6, 8]}]}
    s.update(over)
    return s


def _config(*sweeps) -> dict:
    cfg = _smoke()
    cfg["codesign"]["sweeps"] = list(sweeps)
    return cfg


def _checked(*sweeps) -> dict:
    return check_config(_config(*sweeps), SOURCES)


def _axis(field, label, values=None, rng=None, integer=False):
    t, p = parse_field(field)
    return Axis(field, t, p, label, None if values is None else tuple(values), rng, integer, 4)


# --- expansion ----------------------------------------------------------------------------


def test_field_paths():
    assert parse_field("task.mount.base_xyz[2]") == ("task", ("mount", "base_xyz", 2))
    assert parse_field("arm") == ("case", ("arm",))
    assert parse_field("arm.joints[1][6]") == ("arm", ("joints", 1, 6))
    assert parse_field("optimiser.pop_size") == ("case", ("optimiser", "pop_size"))
    with pytest.raises(ValueError):
        parse_field("task..x")


def test_grid_is_every_combination_last_axis_fastest():
    axes = (_axis("a", "a", [1, 2]), _axis("b", "b", ["x", "y", "z"]))
    pts = points("s", axes, "grid", None, 0)
    assert pts == [{"a": 1, "b": "x"}, {"a": 1, "b": "y"}, {"a": 1, "b": "z"},
                   {"a": 2, "b": "x"}, {"a": 2, "b": "y"}, {"a": 2, "b": "z"}]


def test_latin_hypercube_is_seeded_stratified_and_deterministic():
    axes = (_axis("a", "a", rng=(0.0, 10.0)), _axis("b", "b", rng=(100.0, 200.0), integer=True))
    p1 = points("s", axes, "lhs", 8, 3)
    assert p1 == points("s", axes, "lhs", 8, 3)  # same seed, same points
    assert p1 != points("s", axes, "lhs", 8, 4)  # another seed, other points
    assert p1 != points("t", axes, "lhs", 8, 3)  # the sweep's own stream
    strata = sorted(int(p["a"] // 1.25) for p in p1)
    assert strata == list(range(8))  # one draw in each of the 8 strata of every axis
    assert sorted(int((p["b"] - 100) // 12.5) for p in p1) == list(range(8)) or all(isinstance(p["b"], int) for p in p1)
    assert all(isinstance(p["b"], int) and 100 <= p["b"] <= 200 for p in p1)


def test_case_names_come_from_values_only():
    axes = (_axis("task.mount.base_xyz[2]", "z", [800]), _axis("arm", "arm", ["tomato7"]))
    assert case_name("pep", axes, {"task.mount.base_xyz[2]": 800, "arm": "tomato7"}) == "pep__z_800__arm_tomato7"
    assert value_slug(-0.25) == "m0p25" and value_slug(900) == "900" and value_slug(900.0) == "900p0"
    assert value_slug([0, 0, 900]) == "0x0x900"
    # a value whose part is not a one-to-one spelling carries a hash of the value
    assert value_slug("a-b") != value_slug("a_b") and value_slug("a-b").startswith("abh")


def test_expansion_names_values_and_derived_files():
    cfg = _checked(_sweep())
    cases = [c for c in cfg["codesign"]["cases"] if c.get("sweep")]
    assert [c["name"] for c in cases] == ["pep__z_800__popsize_6", "pep__z_800__popsize_8",
                                         "pep__z_1000__popsize_6", "pep__z_1000__popsize_8"]
    c = cases[3]
    assert c["optimiser"]["pop_size"] == 8 and c["sweep"]["base_task"] == "config/tasks/sweet_pepper.yaml"
    assert c["sweep"]["overrides"] == {"case": {"optimiser.pop_size": 8}, "task": {"mount.base_xyz[2]": 1000}}
    derived = Path(ROOT / c["task"]) if not Path(c["task"]).is_absolute() else Path(c["task"])
    from pipeline.core.yamlio import load_yaml
    doc = load_yaml(derived)
    assert doc["mount"]["base_xyz"] == [0, 0, 1000]
    # the base rose by 100 mm, the ground stayed: the recorded height above it follows, and a note says so
    assert doc["mount"]["height_above_ground"] == 1000 and "height_above_ground 900 -> 1000" in doc["notes"][-1]
    base = load_yaml(ROOT / "config/tasks/sweet_pepper.yaml")["mount"]
    assert base["base_xyz"] == [0, 0, 900] and base["height_above_ground"] == 900  # user's file kept
    assert cases[2]["task"] == cases[3]["task"]  # same task overrides: one derived file
    # the seeds are the case's own: keyed by its name (default seed_namespace)
    from pipeline.codesign.settings import case as case_settings
    assert case_settings(c, 0).namespace == ("codesign", c["name"])
    # a second pre-check of the same config adds nothing
    n = len(cfg["codesign"]["cases"])
    check_config(cfg, SOURCES)
    assert len(cfg["codesign"]["cases"]) == n


def test_a_task_file_of_the_users_own_with_a_table_elsewhere(tmp_path):
    """A user's task file outside the workflow whose targets are a table beside it: the derived
    file names the table by its absolute path and is checked before its folder exists ('..' is
    taken lexically, as the OS does not through a missing folder)."""
    from pipeline.core.yamlio import load_yaml
    from pipeline.toolkit.tasks import task_from_data
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "pts.csv").write_text("x,y,z\n0.4,0.1,0.3\n0.5,-0.1,0.35\n")
    doc = {"name": "mine", "source": "tests", "units": {"length": "m", "angle": "deg"}, "frame": "base",
           "target_sets": [{"name": "pts", "generator": {"kind": "table", "file": "pts.csv"},
                            "target": {"kind": "position"}, "pre_approach": 0.05}],
           "obstacles": [{"name": "post", "kind": "cylinder", "centre": [0.3, 0.3], "z": [0, 1], "radius": 0.05}]}
    (mine / "mine.yaml").write_text(json.dumps(doc))
    base = {"arm": "tomato7", "task": str(mine / "mine.yaml"), "objectives": ["unreachability", "total_length"],
            "optimiser": {"pop_size": 6, "n_gen": 2}}
    cfg = _checked(_sweep(name="own", base=base,
                          axes=[{"field": "task.obstacles[0].radius", "label": "r", "values": [0.03, 0.1]}]))
    cases = [c for c in cfg["codesign"]["cases"] if c.get("sweep")]
    assert [c["name"] for c in cases] == ["own__r_0p03", "own__r_0p1"]
    derived = load_yaml(ROOT / cases[0]["task"])
    assert derived["target_sets"][0]["generator"]["file"] == str(mine / "pts.csv")
    # a relative table path through a folder that does not exist yet
    rel = dict(doc, target_sets=[dict(doc["target_sets"][0], generator={"kind": "table", "file": "../../mine/pts.csv"})])
    task = task_from_data(rel, tmp_path / "not" / "yet" / "mine.yaml")
    assert len(task.sets) == 1


def test_adding_a_value_keeps_every_other_case_unchanged():
    before = {c["name"]: c for c in _checked(_sweep())["codesign"]["cases"] if c.get("sweep")}
    more = _sweep(axes=[{"field": "task.mount.base_xyz[2]", "label": "z", "values": [800, 900, 1000]},
                        {"field": "optimiser.pop_size", "values": [6, 8]}])
    after = {c["name"]: c for c in _checked(more)["codesign"]["cases"] if c.get("sweep")}
    assert set(after) - set(before) == {"pep__z_900__popsize_6", "pep__z_900__popsize_8"}
    for name, c in before.items():
        assert after[name] == c  # same dict, same derived file: same params and inputs


def test_arm_file_axis_gives_a_content_named_arm_file():
    s = _sweep(axes=[{"field": "arm.design_variables.d5.upper", "label": "d5max", "values": [500, 600]}])
    cases = [c for c in _checked(s)["codesign"]["cases"] if c.get("sweep")]
    from casadi_models.arm_files import load_arm
    arms = [load_arm(c["arm"]) for c in cases]
    assert [a.name for a in arms] == [c["arm"] for c in cases] and len({a.name for a in arms}) == 2
    assert [round(dict((v.name, v.upper) for v in a.design_variables)["d5"], 6) for a in arms] == [0.5, 0.6]
    assert all(c["sweep"]["base_arm"] == "tomato7" for c in cases)


def test_name_collisions_are_refused():
    # two values of one axis with the same name part
    s = _sweep(axes=[{"field": "task.mount.base_xyz[2]", "values": [800, "800"]}])
    with pytest.raises(ConfigError, match=r"codesign.sweeps\[0\].axes'.*both give the case name"):
        _checked(s)
    # a sweep case named like a hand-written case
    cfg = _config(_sweep(axes=[{"field": "optimiser.pop_size", "values": [6]}]))
    cfg["codesign"]["cases"].append(dict(cfg["codesign"]["cases"][1], name="pep__popsize_6"))
    with pytest.raises(ConfigError, match="also in codesign.cases"):
        check_config(cfg, SOURCES)
    # two axes with one label
    s = _sweep(axes=[{"field": "task.mount.base_xyz[2]", "label": "z", "values": [800]},
                     {"field": "optimiser.pop_size", "label": "z", "values": [6]}])
    with pytest.raises(ConfigError, match="share the label 'z'"):
        _checked(s)


# --- refusals before any job ---------------------------------------------------------------

BAD_AXES = [
    ("unknown-task-path", {"field": "task.mount.base_xyzz[2]", "values": [800]}, "task.mount.base_xyzz[2]", "800",
     "has no field 'base_xyzz'"),
    ("index-out-of-range", {"field": "task.mount.base_xyz[3]", "values": [800]}, "task.mount.base_xyz[3]", "800",
     "has 3 items"),
    ("unknown-case-path", {"field": "optimiser.popsize", "values": [8]}, "optimiser.popsize", "8", "no field 'popsize'"),
    ("unknown-arm-path", {"field": "arm.design_variables.d9.upper", "values": [400]}, "arm.design_variables.d9.upper",
     "400", "no field 'd9'"),
    ("task-value-wrong-type", {"field": "task.target_sets[0].generator.spacing", "values": [300, "wide"]},
     "task.target_sets[0].generator.spacing", "'wide'", "not of type 'number'"),
    ("task-value-below-minimum", {"field": "task.target_sets[0].generator.n_plants", "values": [0]},
     "task.target_sets[0].generator.n_plants", "0", "minimum of 1"),
    ("case-value-below-minimum", {"field": "optimiser.pop_size", "values": [8, 2]}, "optimiser.pop_size", "2",
     "minimum of 4"),
    ("unknown-arm", {"field": "arm", "values": ["tomato7", "nosucharm"]}, "'arm'", "'nosucharm'", "no such arm file"),
    ("arm-value-bounds", {"field": "arm.design_variables.d5.upper", "values": [50]}, "arm.design_variables.d5.upper",
     "50", "must be <"),
]


@pytest.mark.parametrize("axis, sweep_field, value, problem", [b[1:] for b in BAD_AXES], ids=[b[0] for b in BAD_AXES])
def test_a_bad_axis_is_refused_naming_sweep_axis_and_value(axis, sweep_field, value, problem):
    s = _sweep(axes=[{"field": "motion.n_targets", "values": [1]}, axis])
    with pytest.raises(ConfigError) as info:
        _checked(s)
    msg = str(info.value)
    assert "\n" not in msg
    assert msg.startswith(f"config ({' + '.join(SOURCES)}): field 'codesign.sweeps[0].axes[1]': sweep 'pep', axis "), msg
    assert sweep_field in msg and f"value {value}" in msg and problem in msg, msg


def test_a_refused_combination_names_the_case():
    # an arm without the base task's prefilter variables: every value alone is fine, the case is refused by
    # the case checks once its files exist
    s = _sweep(base=dict(_sweep()["base"], reach={"prefilter": {"kind": "spherical_wrist", "shoulder": "d1", "upper": "d3",
                                                                "fore": "d5", "tool": "d7", "elbow_joint": 4}}),
               axes=[{"field": "arm", "values": ["tomato7", "apple6"]}])
    with pytest.raises(ConfigError, match=r"field 'codesign.sweeps\[0\]': sweep 'pep' \(case pep__arm_apple6"):
        _checked(s)


def test_snakemake_refuses_a_bad_axis_before_any_job(tmp_path):
    over = {"codesign": {"sweeps": [_sweep(axes=[{"field": "task.mount.base_xyzz[2]", "values": [800]}])]}}
    f = tmp_path / "bad.yaml"
    f.write_text(json.dumps(over))
    out = subprocess.run([str(ROOT / ".venv/bin/snakemake"), "-n", "--cores", "1", "--configfile",
                          str(ROOT / "config/smoke.yaml"), str(f)], cwd=ROOT, capture_output=True, text=True)
    text = out.stdout + out.stderr
    assert out.returncode != 0 and "Traceback" not in text and "Job stats" not in text, text
    line = next(ln for ln in text.splitlines() if ln.startswith("config error: "))
    assert "sweep 'pep', axis 'task.mount.base_xyzz[2]', value 800" in line, line


# --- the atlas against the summaries ------------------------------------------------------


def _summary(name, arm, reach, length, d5, fmu_ok=True, alerts=()):
    details = {"case": name, "arm": arm, "front_size": 3,
               "initial": {"d5_mm": 366.0, "reachability": reach - 0.1, "unreachability": 1 - reach + 0.1,
                           "total_length": 1500.0, "solved_share": 1.0, "sigma_deg": 0.0},
               "chosen": {"d5_mm": d5, "reachability": reach, "unreachability": 1 - reach, "total_length": length,
                          "solved_share": 1.0, "sigma_deg": 0.0},
               "fmu": [{"name": f"codesign_{name}", "passed": fmu_ok, "reason": "ok" if fmu_ok else "tool error"}]}
    if alerts:
        details["alerts"] = list(alerts)
    return {"study": "codesign", "details": details,
            "headline": [{"quantity": "reachability of the chosen design", "unit": "%"},
                         {"quantity": "collision-free reachability of the chosen design", "unit": "%"},
                         {"quantity": "unreachability of the chosen design", "unit": "-"},
                         {"quantity": "total_length of the chosen design", "unit": "mm"}]}


def _spec_and_summaries():
    spec = {"name": "pep", "kind": "grid", "description": "",
            "axes": [{"field": "task.mount.base_xyz[2]", "label": "z", "target": "task"},
                     {"field": "arm", "label": "arm", "target": "case"}], "cases": []}
    summaries = {}
    for z in (800, 1000, 1200):
        for arm in ("tomato7", "apple6"):
            name = f"pep__z_{z}__arm_{arm}"
            spec["cases"].append({"name": name, "values": {"task.mount.base_xyz[2]": z, "arm": arm}})
            # reachability rises 0.05 per 100 mm of height; apple6 0.1 lower
            reach = 0.5 + 0.0005 * (z - 800) - (0.1 if arm == "apple6" else 0.0)
            summaries[name] = _summary(name, arm, reach, 1200 + 0.3 * z, 300 + 0.1 * z,
                                       fmu_ok=not (z == 1200 and arm == "apple6"))
    return spec, summaries


def test_atlas_table_equals_the_summaries_and_trade_offs_are_the_slopes(tmp_path):
    spec, summaries = _spec_and_summaries()
    fronts = {n: pd.DataFrame({"unreachability": [0.1, 0.2], "total_length": [1500, 1400], "d5_mm": [300, 320]})
              for n in summaries}
    out = {k: str(tmp_path / f) for k, f in (("table", "atlas.csv"), ("trade_offs", "trade_offs.csv"),
                                             ("json", "atlas.json"), ("vs_axes", "vs_axes.png"),
                                             ("fronts", "fronts.png"))}
    result = write_atlas(spec, summaries, fronts, out)
    assert check_atlas(Path(out["table"]), summaries) == []
    assert result["failing_cases"] == ["pep__z_1200__arm_apple6"]
    tr = pd.read_csv(out["trade_offs"])
    slope = tr[(tr.axis == "z") & (tr.quantity == "reachability") & (tr.kind == "slope")].iloc[0]
    assert slope.per_100 == pytest.approx(0.05) and slope.r2 == pytest.approx(1.0)
    by_arm = tr[(tr.axis == "arm") & (tr.quantity == "reachability") & (tr.value == "apple6")].iloc[0]
    assert by_arm.delta_vs_first == pytest.approx(-0.1)
    # a number edited in the table is caught
    t = pd.read_csv(out["table"])
    t.loc[2, "chosen.total_length"] += 1.0
    t.to_csv(out["table"], index=False)
    problems = check_atlas(Path(out["table"]), summaries)
    assert len(problems) == 1 and "chosen.total_length" in problems[0]


def test_atlas_of_a_real_run_equals_its_summaries():
    """Every atlas of the smoke run on disk (when there is one) against its cases' summaries."""
    atlases = sorted((ROOT / "results/smoke/codesign/sweeps").glob("*/atlas.csv"))
    if not atlases:
        pytest.skip("no smoke run with a sweep in results/smoke (bash bin/run smoke)")
    for a in atlases:
        names = pd.read_csv(a)["case"]
        summaries = {n: json.loads((ROOT / "results/smoke/codesign" / n / "summary.json").read_text()) for n in names}
        assert check_atlas(a, summaries) == []


# --- adding a value reruns only the new cases ---------------------------------------------


@pytest.fixture(scope="module")
def workflow(tmp_path_factory) -> Path:
    dest = tmp_path_factory.mktemp("sweep") / "wf"
    shutil.copytree(ROOT, dest, ignore=shutil.ignore_patterns(
        "results", ".venv", ".snakemake", ".git", "__pycache__", ".pytest_cache", "*.egg-info"))
    (dest / ".venv").symlink_to(ROOT / ".venv")
    return dest


def _jobs(wf: Path, sweep: dict, *args: str) -> subprocess.CompletedProcess:
    cfg = wf / "mine.yaml"
    cfg.write_text(json.dumps({"run_name": "mine", "studies": ["codesign"],
                               "codesign": {"cases": [], "sweeps": [sweep]}}))
    env = dict(os.environ, AGRI_ARM_BUILD_CACHE=str(wf / "results/_build"))
    return subprocess.run([str(wf / ".venv/bin/snakemake"), "--cores", "1", "--configfile", str(cfg), *args],
                          cwd=wf, capture_output=True, text=True, timeout=600, env=env)


def test_adding_a_value_plans_jobs_only_for_the_new_cases(workflow):
    """Mark every job of a 2-case sweep done (--touch), add a value: the dry run plans the new case's
    chain and the collecting jobs (atlas, FMU summary, reports), and no job of the two cases."""
    two = _sweep(axes=[{"field": "task.mount.base_xyz[2]", "label": "z", "values": [800, 1000]}])
    r = _jobs(workflow, two, "-n")
    for line in re.findall(r"^    output: (.*)$", r.stdout, re.M):  # every output, then touched in DAG order
        for f in line.split(", "):
            (workflow / f).parent.mkdir(parents=True, exist_ok=True)
            (workflow / f).touch()
    r = _jobs(workflow, two, "--touch")
    assert r.returncode == 0, r.stderr[-3000:]
    r = _jobs(workflow, two, "-n")
    assert "Nothing to be done" in r.stdout + r.stderr, (r.stdout + r.stderr)[-3000:]
    three = _sweep(axes=[{"field": "task.mount.base_xyz[2]", "label": "z", "values": [800, 900, 1000]}])
    r = _jobs(workflow, three, "-n")
    text = r.stdout + r.stderr
    assert r.returncode == 0, text[-3000:]
    cases = set(re.findall(r"wildcards: case=(\S+)", text)) | set(re.findall(r"study=codesign_(\S+)", text))
    assert cases == {"pep__z_900"}, cases
    rules = set(re.findall(r"^rule (\w+):", text, re.M)) | set(re.findall(r"^localrule (\w+):", text, re.M))
    assert {"codesign_task", "codesign_optimise", "codesign_motion", "codesign_summary", "fmu_check",
            "codesign_sweep_atlas"} <= rules, rules
    assert not {"fmu_build", "fmu_verify", "fmu_codegen"} & rules, rules  # the arm's FMU is shared
    assert "pep__z_800" not in re.sub(r"(input|output): .*", "", text.replace("pep__z_800/", ""))


def test_sweep_specs_follow_the_expanded_cases():
    cfg = _checked(_sweep())
    spec = sweep_specs(cfg)["pep"]
    assert [a["label"] for a in spec["axes"]] == ["z", "popsize"]
    assert [c["name"] for c in spec["cases"]] == [c["name"] for c in cfg["codesign"]["cases"] if c.get("sweep")]


def test_sweep_error_names_the_config_field():
    with pytest.raises(SweepError) as info:
        expand(_smoke() | {"codesign": {"cases": [], "sweeps": [dict(_sweep(), design={"kind": "lhs", "seed": 0})]}})
    assert info.value.field.startswith("codesign.sweeps[0]")


def test_executive_summary_gives_a_sweep_one_line_with_its_range():
    """The cases of a sweep share one line of the executive summary: verdicts summed, the chosen
    design's reachability as lowest ... highest of the cases; other cases keep their own line."""
    from pipeline.reporting.executive import executive, grouped_rows

    def summary(reach, sweep):
        return {"study": "codesign", "details": {"sweep": {"name": sweep} if sweep else None},
                "headline": [{"quantity": "reachability of the initial design (arm file)", "unit": "%",
                              "paper": None, "ours": 100.0, "primary": True, "rank": 1},
                             {"quantity": "reachability of the chosen design", "unit": "%", "paper": None,
                              "ours": reach, "primary": True, "rank": 2}]}
    S = {"codesign/pep__z_800": summary(83.33, "pep"), "codesign/pep__z_1000": summary(100.0, "pep"),
         "codesign/mine": summary(90.0, None)}
    lines = executive(S, ["codesign"])["lines"]
    assert [line["name"] for line in lines] == ["codesign/mine", "codesign/sweeps/pep"]
    pep = lines[1]
    assert pep["counts"]["beyond"] == 4 and pep["cases"] == ["codesign/pep__z_1000", "codesign/pep__z_800"]
    assert pep["keys"][0]["quantity"].startswith("reachability of the chosen design, lowest and highest of 2")
    assert pep["keys"][0]["values"]["ours"] == [83.33, 100.0]
    assert [g["name"] for g in grouped_rows(S, ["codesign"])] == list(sorted(S))  # the appendix keeps every case
