"""Run what the config asks for: the ``studies`` list, the FMU plan, reports of partial runs.

The fixture arm ``tests/fixtures/selection/mushroom5.yaml`` is our own kinematics-only arm
(no ``dynamics`` block) and ``mushroom_shelf.yaml`` its task; the DAG tests plan a real
Snakemake dry run of configs written to a temporary folder.
"""
from __future__ import annotations

import copy
import json
import re
import subprocess
import sys
from collections import Counter
from pathlib import Path

import pytest
import yaml

from pipeline.core.config import ROOT, ConfigError
from pipeline.workflow.precheck import check_config, load_config
from pipeline.fmu.workflow import check_dynamics_arms
from pipeline.workflow.fmu_plan import fmu_plan
from pipeline.workflow.selection import STUDIES, run_figures, selected_studies, selection_hint

FIXTURES = Path(__file__).parent / "fixtures" / "selection"
ARM = str((FIXTURES / "mushroom5.yaml").relative_to(ROOT))
TASK = str((FIXTURES / "mushroom_shelf.yaml").relative_to(ROOT))
SNAKEMAKE = [sys.executable, "-m", "snakemake"]


def case(name="mushroom", arm=ARM, **extra):
    c = {"name": name, "arm": arm, "task": TASK, "objectives": ["unreachability", "total_length"],
         "choice": {"weights": [0.7, 0.3]}, "optimiser": {"pop_size": 8, "n_gen": 2}, "motion": {"n_targets": 2}}
    c.update(extra)
    return c


def user_config(*cases, studies=("codesign",), run="mine"):
    cfg = {"run_name": run, "codesign": {"cases": list(cases)}}
    if studies is not None:
        cfg["studies"] = list(studies)
    return cfg


def merged(over: dict) -> dict:
    base = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    base.update(copy.deepcopy(over))
    return check_config(base, ["config/config.yaml", "mine.yaml"])


# --- the studies field -------------------------------------------------------------------


def test_default_is_every_study_and_the_schema_lists_them_all():
    cfg = load_config(ROOT / "config" / "config.yaml")
    assert cfg["studies"] == list(STUDIES) and selected_studies(cfg) == frozenset(STUDIES)
    schema = yaml.safe_load((ROOT / "config" / "schema" / "config.schema.yaml").read_text())
    assert schema["properties"]["studies"]["items"]["enum"] == list(STUDIES)


def test_unknown_study_is_refused_with_the_allowed_names():
    with pytest.raises(ConfigError) as info:
        merged({"studies": ["codesign", "tomato_harvests"]})
    msg = str(info.value)
    assert "mine.yaml" in msg and "field 'studies[1]'" in msg and "tomato_harvest" in msg


def test_hint_for_a_config_with_cases_but_no_studies(tmp_path):
    mine = tmp_path / "mycrop.yaml"
    mine.write_text(yaml.safe_dump(user_config(case(), studies=None)))
    hint = selection_hint(["config/config.yaml", str(mine)])
    assert hint and str(mine) in hint and "studies: [codesign]" in hint
    mine.write_text(yaml.safe_dump(user_config(case())))  # explicit studies: no hint
    assert selection_hint(["config/config.yaml", str(mine)]) is None
    assert selection_hint(["config/config.yaml", "config/smoke.yaml"]) is None  # a full run at small sizes
    assert selection_hint(["config/config.yaml"]) is None


# --- the FMU plan ------------------------------------------------------------------------


def test_full_config_plans_the_fmus_of_today():
    cfg = load_config(ROOT / "config" / "config.yaml")
    plan = fmu_plan(cfg, selected_studies(cfg), "results/full")
    cases = [c["arm"] for c in cfg["codesign"]["cases"]]
    assert plan.servo_arms == list(dict.fromkeys(cfg["arms"] + cases))
    assert plan.dynamics_arms == list(dict.fromkeys(cfg["fmu_check"]["dynamics"]["arms"] + cases))
    assert set(plan.manifests) == {"apple_pick", "tomato_harvest", "tomato_prune", "vine_prune",
                                   *(f"codesign_{c['name']}" for c in cfg["codesign"]["cases"])}
    assert plan.arms["apple_pick"] == "apple6" and plan.arms["vine_prune"] == "prubot7"
    assert plan.reference and plan.torque_skipped == {} and set(plan.torque_arms) == set(plan.manifests)


def test_kinematics_only_case_gets_its_servo_fmu_only_and_a_stated_skip():
    cfg = merged(user_config(case()))
    plan = fmu_plan(cfg, selected_studies(cfg), "results/mine")
    assert plan.servo_arms == [ARM] and plan.dynamics_arms == [] and not plan.reference
    assert list(plan.manifests) == ["codesign_mushroom"] and plan.torque_arms == {}
    reason = plan.torque_skipped["codesign_mushroom"]
    assert "no dynamics block with motors" in reason and f"arm file {ARM})" in reason  # relative path


def test_case_with_a_dynamics_arm_gets_that_arms_dynamics_fmu_only():
    cfg = merged(user_config(case(arm="tomato7", task="config/tasks/sweet_pepper.yaml",
                                  objectives=["unreachability", "total_length"])))
    plan = fmu_plan(cfg, selected_studies(cfg), "results/mine")
    assert plan.servo_arms == ["tomato7"] and plan.dynamics_arms == ["tomato7"]
    assert plan.torque_arms == {"codesign_mushroom": "tomato7"} and plan.torque_skipped == {}


def test_fmu_check_of_selected_studies_only():
    cfg = merged({"studies": ["tomato_prune", "fmu_check"]})
    plan = fmu_plan(cfg, selected_studies(cfg), "results/full")
    assert list(plan.manifests) == ["tomato_prune"] and plan.arms == {"tomato_prune": "prrpr"}
    assert plan.servo_arms == cfg["arms"] and plan.reference  # fmu_check verifies every configured arm


def test_kinematics_only_arm_is_refused_only_when_the_case_asks_for_torques():
    check_dynamics_arms(["apple6"], [case()], "mine.yaml")  # no torque asked: skipped, not refused
    asking = case(motion={"n_targets": 2, "torque_limits": {"use": True}})
    with pytest.raises(ConfigError) as info:
        check_dynamics_arms(["apple6"], [asking], "mine.yaml")
    msg = str(info.value)
    assert "codesign.cases[0].motion.torque_limits.use" in msg and "no motors" in msg
    with pytest.raises(ConfigError, match=r"fmu_check.dynamics.arms\[1\]"):
        check_dynamics_arms(["apple6", ARM], [], "mine.yaml")


# --- figures and summaries of a partial run ----------------------------------------------


FIGS = [{"path": f"results/r/{p}", "caption": "c.rst", "category": "x", "subcategory": "y", "labels": {}}
        for p in ("arms/{arm}/arm.png", "tomato_harvest/pareto.png", "codesign/{case}/front.png",
                  "fmu_check/reference.png", "fmu_check/pass_fail.csv", "fmu_check/{study}/joints.png",
                  "fmu_check/{study}/torque_ratio.png", "demo/plot.png")]


def test_run_figures_keeps_what_the_selection_builds():
    parts = {"summary": True, "reference": False, "servo": ["codesign_a"], "torques": []}
    kept = {f["path"][len("results/r/"):]: f.get("only") for f in
            run_figures(FIGS, "results/r", {"codesign"}, parts, {"arm": ["apple6"], "case": ["a"]})}
    assert kept == {"codesign/{case}/front.png": {"case": ["a"]}, "fmu_check/pass_fail.csv": None,
                    "fmu_check/{study}/joints.png": {"study": ["codesign_a"]}, "demo/plot.png": None}
    everything = run_figures(FIGS, "results/r", STUDIES, None, {})
    assert [f["path"] for f in everything] == [f["path"] for f in FIGS]
    # a wildcard with no value in the run (no design sweep): no job makes the figure, it is left out
    sweep = [dict(FIGS[0], path="results/r/codesign/sweeps/{sweep}/fronts.png")]
    assert run_figures(sweep, "results/r", STUDIES, None, {"sweep": []}) == []
    assert run_figures(sweep, "results/r", STUDIES, None, {"sweep": ["pep"]})[0]["only"] == {"sweep": ["pep"]}


def test_pdf_figures_and_summaries_leave_out_files_of_another_selection(tmp_path):
    from pipeline.reporting.pdf import load_summaries, resolve_figures

    res = tmp_path / "results" / "r"
    for case_name in ("a", "stale"):
        (res / "codesign" / case_name).mkdir(parents=True)
        (res / "codesign" / case_name / "summary.json").write_text(json.dumps({"headline": []}))
    (res / "tomato_harvest").mkdir()
    (res / "tomato_harvest" / "summary.json").write_text(json.dumps({"headline": []}))
    assert set(load_summaries(res)) == {"codesign/a", "codesign/stale", "tomato_harvest"}
    assert set(load_summaries(res, only=[str(res / "codesign" / "a" / "summary.json")])) == {"codesign/a"}
    assert set(load_summaries(res, only=["codesign/a"])) == {"codesign/a"}
    (tmp_path / "c.rst").write_text("Front of {{ snakemake.wildcards.case }}.\n")
    for case_name in ("a", "stale"):
        (res / "codesign" / case_name / "front.csv").write_text("x,y\n1,2\n")
    fig = {"path": "results/r/codesign/{case}/front.csv", "caption": "c.rst", "category": "codesign/{case}",
           "subcategory": "case", "labels": {}}
    cfg = {"report": {}}
    assert len(resolve_figures([fig], tmp_path, cfg)) == 2
    only = resolve_figures([dict(fig, only={"case": ["a"]})], tmp_path, cfg)
    assert [f["path"] for f in only] == ["results/r/codesign/a/front.csv"]


def test_fmu_summary_without_reference_states_the_skipped_torque_check(tmp_path):
    from pipeline.fmu.summarise import summarise

    check = {"study": "codesign_m", "arm": "mushroom5", "trajectories": [
        {"name": "m", "status": "ok", "passed": True, "reason": "", "duration_s": 2.0, "max_joint_error_rad": 1e-3,
         "max_joint_error_m": 1e-4, "max_tool_position_error_m": 2e-3, "max_pick_position_error_m": 1e-4}],
             "runtime_s": 0.5}
    verify = {"arm": "mushroom5", "fmu": "x.fmu", "validate_fmu_problems": [], "fk_max_error": 1e-12, "passed": True}
    (tmp_path / "c.json").write_text(json.dumps(check))
    (tmp_path / "v.json").write_text(json.dumps(verify))
    reason = "arm 'mushroom5' has no dynamics block"
    out = summarise([str(tmp_path / "c.json")], [str(tmp_path / "v.json")], None, [], str(tmp_path / "s.json"),
                    str(tmp_path / "t.csv"), config_name="mine", seed=1, out_torques=str(tmp_path / "tq.csv"),
                    torque_skipped={"codesign_m": reason})
    s = json.loads((tmp_path / "s.json").read_text())
    assert s["details"]["skipped_torque_checks"] == {"codesign_m": reason} and "reference" not in s["details"]
    rows = {h["quantity"]: h for h in s["headline"]}
    assert "FMU vs scipy reference, max joint difference" not in rows
    assert rows["trajectories passed"]["ours"] == 1
    assert reason in rows["trajectories within motor torque and speed limits (dynamics FMU)"]["note"]
    assert out is not None


# --- the DAG of a config -----------------------------------------------------------------


def dry_run(tmp_path: Path, *configs: dict | str) -> list[dict]:
    """Jobs of ``snakemake -n --forceall`` with these configs: rule, wildcards, outputs."""
    files = []
    for i, c in enumerate(configs):
        if isinstance(c, str):
            files.append(c)
        else:
            f = tmp_path / f"config_{i}.yaml"
            f.write_text(yaml.safe_dump(c))
            files.append(str(f))
    args = ["-n", "--forceall", "--cores", "2"] + (["--configfile", *files] if files else [])
    r = subprocess.run(SNAKEMAKE + args, cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, (r.stdout + r.stderr)[-3000:]
    jobs, cur = [], None
    for line in r.stdout.splitlines():
        m = re.match(r"^(?:local)?rule (\S+):$", line)
        if m:
            cur = {"rule": m.group(1)}
            jobs.append(cur)
        elif cur is not None and (m := re.match(r"^    (output|wildcards): (.*)$", line)):
            cur[m.group(1)] = m.group(2)
        elif not line.startswith("    "):
            cur = None
    return jobs


CASE_RULES = {"codesign_task", "codesign_optimise", "codesign_motion", "codesign_summary", "codesign_urdf",
              "design_card"}
FMU_RULES = {"fmu_codegen", "fmu_build", "fmu_build_fmi3", "fmu_verify", "fmu_check", "fmu_summary"}
REPORT_RULES = {"report_overview", "report_pdf", "speed_record", "all"}


def test_codesign_only_config_plans_only_its_cases(tmp_path):
    jobs = dry_run(tmp_path, user_config(case("one"), case("two", task="config/tasks/sweet_pepper.yaml")))
    rules = Counter(j["rule"] for j in jobs)
    tables = {r for r in rules if r.startswith("table_html_")}
    assert set(rules) - tables == CASE_RULES | FMU_RULES | REPORT_RULES
    assert len(tables) == 3  # the FMU pass/fail and torque tables, the speed record
    assert all(rules[r] == 2 for r in CASE_RULES) and rules["fmu_check"] == 2
    # one arm: its servo FMU once (FMI 2.0 and 3.0), verified; no dynamics FMU of any arm
    assert rules["fmu_build"] == rules["fmu_build_fmi3"] == rules["fmu_verify"] == 1
    built = [j["output"] for j in jobs if j["rule"] == "fmu_build"]
    assert built == [f"results/_build/fmus/arm_servo_{ARM}.fmu"]
    assert sum(rules.values()) == 26  # 2 cases x 6 (a designed-arm card each), 6 FMU, 3 tables, 4 report


def test_codesign_only_with_a_dynamics_arm_adds_that_arms_torque_check(tmp_path):
    jobs = dry_run(tmp_path, user_config(case(arm="tomato7", task="config/tasks/sweet_pepper.yaml")))
    rules = Counter(j["rule"] for j in jobs)
    dyn = {"fmu_dynamics_codegen", "fmu_dynamics_build", "fmu_dynamics_verify", "fmu_torques"}
    assert all(rules[r] == 1 for r in dyn)
    assert {j["wildcards"] for j in jobs if j["rule"] in dyn - {"fmu_torques"}} == {"arm=tomato7"}
    assert [j["output"] for j in jobs if j["rule"] == "fmu_build"] == ["results/_build/fmus/arm_servo_tomato7.fmu"]
    assert not {j["rule"] for j in jobs} & {"fk_check", "ik_engine", "ik_benchmark", "fmu_reference", "baselines_summary",
                                            "tomato_harvest_summary", "apple_summary"}


def test_smoke_config_plans_every_study_as_before(tmp_path):
    """The default selection plans what the smoke config planned before `studies` existed:
    the counts below follow from the config (and were checked job by job against the DAG
    of the commit before it)."""
    cfg = load_config(ROOT / "config" / "config.yaml", ROOT / "config" / "smoke.yaml")
    jobs = dry_run(tmp_path, "config/smoke.yaml")
    rules = Counter(j["rule"] for j in jobs)
    cases = cfg["codesign"]["cases"]
    case_arms = [c["arm"] for c in cases]
    servo = set(cfg["arms"]) | set(case_arms)
    dyn = set(cfg["fmu_check"]["dynamics"]["arms"]) | set(case_arms)
    fmu_studies = len(cfg["fmu_check"]["manifests"]) + len(cases)
    assert rules["fk_check"] == rules["urdf_export"] == len(cfg["arms"])
    assert rules["fmu_build"] == rules["fmu_build_fmi3"] == rules["fmu_verify"] == len(servo)
    assert rules["fmu_dynamics_build"] == rules["fmu_dynamics_verify"] == len(dyn)
    assert rules["fmu_check"] == rules["fmu_torques"] == fmu_studies
    assert rules["codesign_summary"] == rules["codesign_urdf"] == len(cases)
    assert rules["design_urdf"] == len(cfg["urdf_check"]["designs"]) and rules["fmu_reference"] == 1
    for summary in ("tomato_harvest_summary", "tomato_prune_summary", "apple_summary", "vine_summary",
                    "baselines_summary", "ik_engine", "ik_benchmark", "fmu_summary", "report_pdf", "speed_record"):
        assert rules[summary] == 1, summary
    sweeps = cfg["codesign"]["sweeps"]
    assert rules["codesign_sweep_atlas"] == len(sweeps)
    # six tables of the studies, the speed record, two per design sweep (its atlas and its trade-offs)
    assert sum(1 for r in rules if r.startswith("table_html_")) == 7 + 2 * len(sweeps)


# --- reports of a partial run, from a real Snakemake run ---------------------------------

STUDY_RULES = '''
rule {study}_plot:
    output:
        figure=figure("results/part/{study}/plot.png", "demo.rst", category="{study}", subcategory="plots"),
    run:
        import matplotlib; matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(3, 2))
        ax.plot([0, 1], [0, 1]); ax.set_xlabel("t [s]"); ax.set_ylabel("q [rad]")
        from pipeline.core.plotting import save
        save(fig, output.figure)


rule {study}_summary:
    input:
        "results/part/{study}/plot.png",
    output:
        "results/part/{study}/summary.json",
    run:
        from pipeline.core.summary import Headline, write_summary
        write_summary(output[0], study="{study}", config_name=config["run_name"], seed=config["seed"],
                      runtime_s=0.5, headline=[Headline("answer of {study}", "1", None, 42.0, "", primary=True)],
                      details={{}}, assumptions=["one"], method="A line.")


if "{study}" in STUDIES:
    TARGETS += ["results/part/{study}/summary.json"]
'''


@pytest.mark.skipif(__import__("shutil").which("pdftotext") is None, reason="needs poppler-utils (bin/system-deps)")
def test_partial_run_builds_both_reports_from_its_own_summaries(tmp_path):
    """Two selectable studies (as rule files), one selected; files of the other one left by
    an earlier run are on disk: the overview, the PDF and the HTML report show only the
    selected study, and their checks pass."""
    import shutil

    from pipeline.reporting.check import check_reports, html_report_files, parse_report_html

    shutil.copy(ROOT / "Snakefile", tmp_path)
    shutil.copytree(ROOT / "config", tmp_path / "config")
    shutil.copytree(ROOT / "pipeline" / "reporting", tmp_path / "pipeline" / "reporting")
    shutil.copytree(ROOT / "pipeline" / "envs", tmp_path / "pipeline" / "envs")
    for d in ("rules", "scripts"):
        (tmp_path / "pipeline" / d).mkdir()
    for f in ("rules/common.smk", "rules/report.smk", "rules/tables.smk", "scripts/report_pdf.py",
              "scripts/report_overview.py", "scripts/table_html.py", "scripts/speed_record.py"):
        shutil.copy(ROOT / "pipeline" / f, tmp_path / "pipeline" / f)
    for study in ("ik", "baselines"):  # two names `studies` allows
        (tmp_path / "pipeline" / "rules" / f"{study}.smk").write_text(STUDY_RULES.format(study=study))
    (tmp_path / "pipeline" / "reporting" / "captions" / "demo.rst").write_text("A demo plot.\n")
    stale = tmp_path / "results" / "part" / "baselines"  # left by an earlier run of both
    stale.mkdir(parents=True)
    (stale / "summary.json").write_text(json.dumps({"headline": [{"quantity": "stale", "unit": "1", "paper": None,
                                                                  "ours": 1.0, "note": ""}], "config": "part"}))
    shutil.copy(ROOT / "pipeline" / "reporting" / "templates" / "report.css", stale / "plot.png")  # any file
    (tmp_path / "part.yaml").write_text("run_name: part\nstudies: [ik]\n")
    args = ["--cores", "2", "--configfile", "part.yaml"]
    for extra in ([], ["--report", "results/part/report/report.html"]):
        r = subprocess.run(SNAKEMAKE + args + extra, cwd=tmp_path, capture_output=True, text=True, timeout=600)
        assert r.returncode == 0, (r.stdout + r.stderr)[-3000:]
    out = tmp_path / "results" / "part"
    # the selected study and the run's speed record (ik measures rates)
    assert parse_report_html(out / "report" / "report_pdf.html").sections == ["ik", "speed"]
    assert json.loads((out / "report" / "figures.json").read_text())["summaries"] == ["ik"]
    overview = (out / "report" / "overview.html").read_text()
    assert "answer of ik" in overview and "stale" not in overview and "baselines" not in overview
    assert html_report_files(out / "report" / "report.html") == {"results/part/ik/plot.png",
                                                                 "results/part/speed/speed.png",
                                                                 "results/part/speed/speed.csv.html"}
    assert check_reports(out) == []


def test_arm_file_outside_the_repository_plans_with_its_absolute_path(tmp_path):
    """An arm file of the user's own elsewhere (an absolute path): the URDF and FMU jobs read it
    where it is (rule inputs outside the workflow root stay absolute)."""
    mine = tmp_path / "arms" / "mushroom5.yaml"
    mine.parent.mkdir()
    mine.write_text((ROOT / ARM).read_text())
    jobs = dry_run(tmp_path, user_config(case(arm=str(mine))))
    rules = Counter(j["rule"] for j in jobs)
    assert rules["codesign_urdf"] == rules["fmu_check"] == rules["fmu_build"] == 1
