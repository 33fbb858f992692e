# Shared helpers for the rule files.
from pathlib import Path

from casadi_models.arm_files import arm_path
from pipeline.workflow.selection import selected_studies

ENV = "../envs/pipeline.yaml"  # conda environment file, relative to pipeline/rules

# Named runs: every output of this run lives under results/<run_name>/, so a smoke run never
# overwrites a full run. Rule files write paths as f"{RESULTS}/<study>/..." (wildcards in
# doubled braces). Compiled code (results/_build) is a content-keyed cache shared by all runs.
RUN = config["run_name"]
RESULTS = f"results/{RUN}"

# What this run builds (config `studies`, default all; pipeline/workflow/selection.py): a rule file
# appends its final outputs to TARGETS only for a selected study. Every rule stays defined,
# so a selected study still gets the inputs it needs from another study's rules.
STUDIES = selected_studies(config)
# For the reports (pipeline.workflow.selection.run_figures), each set by its step's .smk file: the
# values the wildcards of the registered figures take in this run, and the parts of the FMU
# check that run.
FIGURE_VALUES = {}
FMU_PARTS = None
DESIGN_CARDS = {}  # designed-arm cards (report_designs.smk): none unless that rule file finds designs

# Scheduling: the jobs that head long chains start first (longest first), the many short ones
# fill the gaps beside them and at the end. Snakemake's scheduler picks, among the jobs that are
# ready, those of the highest `priority:` first (then the most cores busy); with every priority 0
# it started the co-design NSGA-II (80 s) late in a full run, and its chain of motion, FMU check
# and card then ran alone on one core. Each value is about the seconds of wall time from the
# job's start to the end of its chain, measured on the full run (2 cores, 2026-12-22); a rule not
# listed has priority 0. Only the order matters; no result depends on it.
# ik_engine first of all: it holds every core (pipeline/workflow/threads.py), so it must start
# while they are all free, above any pair of one-core jobs.
PRIORITY = {
    "ik_engine": 1000, "ik_benchmark": 107,
    "codesign_task": 105, "codesign_optimise": 100, "codesign_motion": 25,
    "tomato_harvest_task_space": 95, "tomato_harvest_optimise": 90,
    "tomato_harvest_compare": 25, "tomato_harvest_validate": 20,
    "vine_indices": 95, "vine_optimisation": 80, "vine_planning": 50,
    "tomato_prune_sensitivity": 80,
    "tomato_prune_task_space": 75, "tomato_prune_reach": 70, "tomato_prune_posture": 65,
    "tomato_prune_optimise": 55, "tomato_prune_casadi": 46, "tomato_prune_motions": 35,
    "apple_workspace": 30,
}


# Every figure and table registered for the reports: path pattern (may hold wildcards),
# caption file (relative to the workflow root), category (study) and subcategory (step).
# The HTML report gets them through report(); the PDF report reads this list.
FIGURES = []


TABLE_SUFFIXES = (".csv", ".tsv")


def figure(path, caption, category, subcategory, **labels):
    """Register an output for both reports (call it inside an output section).

    ``caption`` is the caption file name in pipeline/reporting/captions/ (e.g. "arm_figure.rst").
    A CSV/TSV table is shown in the HTML report as ``<path>.html`` (rendered by the
    rules of pipeline/rules/tables.smk, so it displays instead of downloading).
    """
    entry = dict(path=path, caption=f"pipeline/reporting/captions/{caption}", category=category,
                 subcategory=subcategory, labels=labels)
    FIGURES.append(entry)
    if path.endswith(TABLE_SUFFIXES):
        entry["html"] = f"{path}.html"
        return path
    return report(path, caption=f"../reporting/captions/{caption}", category=category,
                  subcategory=subcategory, labels=labels or None)


def arm_file_relpath(name):
    """The arm YAML of an arm name or path: relative to the workflow root where it lies inside
    it, else absolute (an arm file of the user's own elsewhere)."""
    path, root = Path(arm_path(name)).resolve(), Path(workflow.basedir).resolve()
    return str(path.relative_to(root)) if path.is_relative_to(root) else str(path)


# Inputs of the collecting rules, evaluated when the DAG is built (after every rule file).
def run_summaries():
    """Every summary.json among the final outputs: the studies and cases this run builds
    (config `studies`), whatever else is on disk (rules report_overview, report_pdf)."""
    return [t for t in TARGETS if t.endswith("summary.json")]


def torque_studies():
    """FMU studies with a torque verdict whose manifest is produced (rule fmu_summary;
    FMU_PLAN and FMU_MANIFESTS of fmu_check.smk)."""
    from pipeline.fmu.workflow import available_studies

    return [s for s in available_studies(FMU_MANIFESTS, workflow.rules) if s in FMU_PLAN.torque_arms]
