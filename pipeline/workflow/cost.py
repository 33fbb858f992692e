"""What a run will cost before it starts, and which Snakemake calls run jobs at all (bin/run).

**Run mode.** :func:`run_mode` reads the Snakemake arguments with Snakemake's own parser:
``dry`` for any call that runs no job (``-n``, ``--summary``, ``--list-*``, ``--lint``, ``--dag``,
``--report``, ``--unlock``, ``--touch`` ...: bin/run then writes nothing and exits with
Snakemake's status), ``partial`` for a run restricted to some targets (``--until``, target
files, ...: the reports are left as they are), ``full`` for the default target (the reports are
rebuilt, both or neither, when it completes).

**Cost estimate.** The CPU time of the jobs a run is about to start: each job of the run's dry
run is priced from the same rule's jobs in a calibration run measured on this machine
(``pipeline/workflow/cost_rates.json``), scaled by the rule's *work*: a product of the config sizes
that its loops run over (:data:`WORK`, e.g. population x generations x targets for NSGA-II),

    cpu(job) = a + (c_ref - a) * W(config) / W_ref

where ``c_ref`` is the job's CPU time in the calibration run, ``W_ref`` its work there, and ``a``
the fixed part of a job (interpreter, imports, files; the cheapest job of the calibration run).
The calibration is the whole CPU time of every job (``job cpu time:`` the last line of each
job log, written by `pipeline.core.logs.redirect_log`), not Snakemake's benchmark files, which
sample the CPU time every 30 s and miss up to 30 s of every long job. Per-unit rates of the
speed benchmarks (IK solves/s, ...) were not used: they time the inner loop alone, while a
job also pays imports, set-up, figures and files, which are half the CPU time of the smoke run.

    python -m pipeline.workflow.cost mode -- SNAKEMAKE_ARGS...          # dry | partial | full
    python -m pipeline.workflow.cost estimate --dry-run-log FILE --configfiles A [B ...]
    python -m pipeline.workflow.cost check [--yes] --configfiles A [B ...] -- SNAKEMAKE_COMMAND...
    python -m pipeline.workflow.cost calibrate --configfiles A [B ...] [--configfiles A [C ...]] [--out FILE]

``check`` runs the command as a dry run, prints the estimate and, above ``CONFIRM_ABOVE_CPU_HOURS``
(default 1 CPU-hour), asks for confirmation on a terminal. Without a terminal it refuses (naming
``--yes``) unless ``CI=true``, where it proceeds: a CI job has nobody to ask and sets its sizes
on purpose; a script run by hand with a redirected stdin should not start hours of work unasked.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import re
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping

RATES_FILE = Path(__file__).with_name("cost_rates.json")
THRESHOLD_ENV = "CONFIRM_ABOVE_CPU_HOURS"
DEFAULT_THRESHOLD_H = 1.0
CPU_NOTE = "job cpu time:"  # the last line of every job log (pipeline.core.logs.cpu_note)

# ----------------------------------------------------------------------------- run mode

# Snakemake options that run no job: attribute of Snakemake's parsed arguments.
_NON_EXECUTING = (
    "dryrun", "summary", "detailed_summary", "list_rules", "list_target_rules", "list_changes",
    "list_input_changes", "list_params_changes", "list_untracked", "lint", "dag", "rulegraph",
    "filegraph", "d3dag", "report", "unlock", "cleanup_metadata", "cleanup_shadow", "print_compilation",
    "containerize", "export_cwl", "archive", "delete_all_output", "delete_temp_output", "touch",
    "generate_unit_tests", "conda_create_envs_only", "conda_cleanup_envs", "list_conda_envs",
    "draft_notebook", "edit_notebook",
)
# Options that restrict a run to part of the DAG.
_PARTIAL = ("targets", "until", "omit_from", "allowed_rules", "batch", "target_jobs")


def _parse(args: list[str]) -> tuple[argparse.Namespace, argparse.Namespace] | None:
    from snakemake.cli import get_argument_parser

    parser = get_argument_parser()
    try:
        import contextlib
        import io

        with contextlib.redirect_stderr(io.StringIO()), contextlib.redirect_stdout(io.StringIO()):
            return parser.parse_args(args), parser.parse_args([])
    except SystemExit:  # --help, --version, or an error Snakemake itself will report
        return None


def _given(a: argparse.Namespace, default: argparse.Namespace, key: str) -> bool:
    """Whether option ``key`` differs from Snakemake's default (some values cannot compare to None)."""
    va, vd = getattr(a, key, None), getattr(default, key, None)
    if va is vd:
        return False
    try:
        return bool(va != vd)
    except Exception:  # noqa: BLE001 - e.g. a --batch value against the default None
        return True


def run_mode(args: list[str], report_targets: Iterable[str] = ()) -> str:
    """``dry``, ``partial`` or ``full`` for Snakemake arguments ``args`` (see the module doc).

    Arguments Snakemake cannot parse (and ``--help``, ``--version``) are ``dry``: Snakemake
    is run as asked, reports its own error and nothing else happens. A target list holding
    one of ``report_targets`` (the PDF report) is a full run.
    """
    parsed = _parse(args)
    if parsed is None:
        return "dry"
    a, default = parsed
    if any(_given(a, default, k) for k in _NON_EXECUTING):
        return "dry"
    if getattr(a, "executor", None) in ("dryrun", "touch"):
        return "dry"
    targets = set(getattr(a, "targets", ()) or ())
    if targets and targets & {str(t) for t in report_targets} and not any(
            _given(a, default, k) for k in _PARTIAL if k != "targets"):
        return "full"
    if any(_given(a, default, k) for k in _PARTIAL):
        return "partial"
    return "full"


def is_dry_run(args: list[str]) -> bool:
    """Whether ``args`` hold ``-n`` / ``--dry-run`` (the dry run that lists jobs)."""
    parsed = _parse(args)
    return bool(parsed and parsed[0].dryrun)


# ----------------------------------------------------------------------------- jobs of a dry run

@dataclass(frozen=True)
class Job:
    """One job of a dry run: its rule, wildcards and log file."""

    rule: str
    wildcards: Mapping[str, str] = field(default_factory=dict)
    log: str = ""


_RULE_LINE = re.compile(r"^(?:local)?(?:rule|checkpoint) (\w+):\s*$")


def jobs_from_dry_run(text: str) -> list[Job]:
    """The jobs Snakemake's dry-run output lists (``rule NAME:`` blocks; ``all`` left out)."""
    jobs, cur = [], None
    for line in text.splitlines() + [""]:
        m = _RULE_LINE.match(line)
        if m or not line.startswith("    "):
            if cur is not None and cur["rule"] != "all":
                jobs.append(Job(cur["rule"], cur["wildcards"], cur["log"]))
            cur = {"rule": m.group(1), "wildcards": {}, "log": ""} if m else None
            continue
        key, _, value = line.strip().partition(": ")
        if key == "wildcards":
            cur["wildcards"] = dict(kv.split("=", 1) for kv in value.split(", ") if "=" in kv)
        elif key == "log":
            cur["log"] = value.split(", ")[0]
    return jobs


# ----------------------------------------------------------------------------- work of a job

def _get(cfg: Mapping[str, Any], dotted: str, default: Any = None) -> Any:
    node: Any = cfg
    for key in dotted.split("."):
        if not isinstance(node, Mapping) or key not in node:
            return default
        node = node[key]
    return node


def _n(cfg: Mapping[str, Any], dotted: str, default: float = 1.0) -> float:
    v = _get(cfg, dotted, default)
    try:
        return float(sum(v) if isinstance(v, (list, tuple)) else v)
    except (TypeError, ValueError):
        return float(default)


def _count(v: Any) -> float:
    return float(len(v)) if isinstance(v, (list, tuple, Mapping)) else 1.0


def _case(cfg: Mapping[str, Any], wc: Mapping[str, str]) -> Mapping[str, Any]:
    for c in _get(cfg, "codesign.cases", []) or []:
        if c.get("name") == wc.get("case"):
            return c
    return {}


def _set_size(g: Mapping[str, Any]) -> float:
    """Targets one task-file generator draws."""
    k = g.get("kind")
    if k == "stem_sectors":
        return float(g.get("n_models", 1)) * float(sum(g.get("sector_counts", [1])))
    if k == "plant_row":
        return float(g.get("n_plants", 1)) * float(g.get("per_plant", 1))
    if k == "explicit":
        return float(len(g.get("points", [[0]])))
    if k == "table":
        try:
            return float(sum(1 for _ in open(g["file"])) - 1)
        except OSError:
            return 1.0
    return float(g.get("n", 1))


def _case_targets(case: Mapping[str, Any]) -> float:
    """Targets of a codesign case: its task file's sets with the case's task_sizes."""
    try:
        from pipeline.toolkit.tasks import load_task, resolve_task_path

        task = load_task(resolve_task_path(case["task"]))
    except Exception:  # noqa: BLE001 - the pre-check reports a bad task file; an estimate goes on
        return 1.0
    sizes = case.get("task_sizes") or {}
    return max(1.0, sum(_set_size({**s.generator, **(sizes.get(s.name) or {})}) for s in task.sets))


def _vine_cut_points(cfg: Mapping[str, Any]) -> float:
    sides = _get(cfg, "vine_prune.planning.cut_points", {}) or {}
    return float(sum(sum(v.values()) for v in sides.values() if isinstance(v, Mapping))) or 1.0


def _grid(extent: float, step: float) -> float:
    return max(1.0, extent / step) if step > 0 else 1.0


# Work of a job in arbitrary units: only ratios between two configs of the same rule matter.
# Each is the product (or sum) of the config sizes the rule's loops run over.
WORK: dict[str, Callable[[Mapping[str, Any], Mapping[str, str]], float]] = {}


def _ik(c: Mapping[str, Any], w: Mapping[str, str]) -> float:
    # PSO iterations of 60 particles (the Table 3 runs, along paths too) and per-target solves
    # of the baselines (a PSO / IPOPT solve ~ 100 iterations' worth, measured in the smoke log).
    ik = _get(c, "ik", {})
    arms = _count(ik.get("arms", []))
    path = ik.get("table3_path") or {}
    iters = _n(c, "ik.table3_poses") * _n(c, "ik.table3_iterations")
    iters += _n(c, "ik.table3_poses") * float(path.get("steps", 0)) * float(sum(path.get("iterations", []))) \
        * _count(path.get("starts", []))
    solves = arms * (_n(c, "ik.pso_targets") + _n(c, "ik.ipopt_targets") + 0.01 * _n(c, "ik.rtb_targets")
                     + 1e-3 * _n(c, "ik.n_targets") * _n(c, "ik.repeats"))
    return iters + 100.0 * solves


def _apple_workspace(c, w):
    hyp = _count(_get(c, "apple_pick.workspace.hypotheses", []))
    dex = _grid(2.0, _n(c, "apple_pick.dexterous.grid_step_m", 0.05)) ** 3 * _n(c, "apple_pick.dexterous.min_directions", 9)
    return _n(c, "apple_pick.workspace.n_samples") + hyp * _n(c, "apple_pick.workspace.n_samples_hypothesis") + dex


def _tomato_targets(c) -> float:
    return _n(c, "tomato_harvest.task_space.n_models") * _n(c, "tomato_harvest.task_space.region_counts", 16)


def _tomato_prune_forms(c, section="task_space") -> float:
    t = _get(c, "tomato_prune.task_space", {})
    return _n(c, f"tomato_prune.{section}.n_points") * float(t.get("n_opening", 7)) * float(t.get("n_azimuth", 30))


def _prune_grid(c, key="posture") -> float:
    # d1 x d4 grid of the reach map (d1 up to ~1 m, d4 up to ~0.7 m)
    return _grid(1000.0, _n(c, f"tomato_prune.{key}.d1_step_mm", 1.0)) * _grid(700.0, _n(c, f"tomato_prune.{key}.d4_step_mm", 1.0))


def _prune_sensitivity(c, w):
    v = _count(_get(c, "tomato_prune.sensitivity.variants", {}))
    forms = _tomato_prune_forms(c, "sensitivity")
    return v * (forms * _grid(1000.0, _n(c, "tomato_prune.sensitivity.d1_step_mm", 2.0))
                + 2e4 * _n(c, "tomato_prune.sensitivity.paper_solver_forms"))


def _prune_casadi(c, w):
    nlp = _n(c, "tomato_prune.casadi.nlp_points", 0) or _n(c, "tomato_prune.task_space.n_points")
    forms = nlp * 210.0
    return forms * _n(c, "tomato_prune.casadi.n_cold_starts", 2) * _n(c, "tomato_prune.casadi.sweeps", 2) \
        + 2e3 * _n(c, "tomato_prune.casadi.ipopt_points") * 210.0 \
        + 20.0 * _n(c, "tomato_prune.casadi.minimax_forms") * _n(c, "tomato_prune.casadi.minimax_starts", 8) \
        * _n(c, "tomato_prune.casadi.minimax_grid", 8)


def _vine_indices(c, w):
    npi = _n(c, "vine_prune.indices.nodes_per_interval")
    designs = _n(c, "vine_prune.indices.fit_grid") ** 2 + _n(c, "vine_prune.indices.n_ratios")
    readings = 1.0 + _count(_get(c, "vine_prune.readings", []))
    return npi ** 3 * designs * readings + 10.0 * _n(c, "vine_prune.indices.n_monte_carlo")


def _codesign_optimise(c, w):
    case = _case(c, w)
    opt = case.get("optimiser", {}) or {}
    restarts = float((case.get("reach") or {}).get("restarts", 3))
    return _case_targets(case) * float(opt.get("pop_size", 100)) * float(opt.get("n_gen", 10)) * restarts


def _vine_planning(c, w):
    p = _get(c, "vine_prune.planning", {})
    queries = _vine_cut_points(c) * _count(p.get("planners", [])) * float(p.get("test1_runs", 1))
    return queries * float(p.get("max_checks", 1e5))


WORK.update({
    "ik_benchmark": _ik,
    "apple_workspace": _apple_workspace,
    "apple_ik_check": lambda c, w: _n(c, "apple_pick.ik_check.n_poses") + 200.0 * _n(c, "apple_pick.ik_check.n_numeric"),
    "apple_trajectories": lambda c, w: _n(c, "apple_pick.orchard.n_apples"),
    "apple_checks": lambda c, w: _n(c, "apple_pick.orchard.n_apples"),
    "tomato_harvest_task_space": lambda c, w: _n(c, "tomato_harvest.task_space.n_models"),
    "tomato_harvest_optimise": lambda c, w: _tomato_targets(c) * _n(c, "tomato_harvest.nsga2.pop_size")
    * _n(c, "tomato_harvest.nsga2.n_gen") * _n(c, "tomato_harvest.picking.restarts", 3),
    "tomato_harvest_validate": lambda c, w: _tomato_targets(c) * (
        4 * _n(c, "tomato_harvest.validation.sweep_points")) + 16 * _n(c, "tomato_harvest.validation.sphere_vectors")
    + 16 * _grid(400, _n(c, "tomato_harvest.validation.traversal_step_mm")) * _grid(200, _n(
        c, "tomato_harvest.validation.traversal_step_mm")) * _grid(480, _n(c, "tomato_harvest.validation.traversal_step_mm")),
    "tomato_harvest_compare": lambda c, w: _tomato_targets(c),
    "tomato_harvest_motions": lambda c, w: _n(c, "tomato_harvest.motions.n_bunches") * _n(c, "tomato_harvest.motions.picks_per_bunch"),
    "tomato_prune_task_space": lambda c, w: _tomato_prune_forms(c),
    "tomato_prune_reach": lambda c, w: _tomato_prune_forms(c) * _grid(1000.0, _n(c, "tomato_prune.posture.d1_step_mm")),
    "tomato_prune_posture": lambda c, w: _tomato_prune_forms(c) * _grid(1000.0, _n(c, "tomato_prune.posture.d1_step_mm"))
    + 2e4 * _n(c, "tomato_prune.baseline.n_forms"),
    "tomato_prune_optimise": lambda c, w: _prune_grid(c),
    "tomato_prune_casadi": _prune_casadi,
    "tomato_prune_sensitivity": _prune_sensitivity,
    "tomato_prune_motions": lambda c, w: _n(c, "tomato_prune.motions.n_trajectories") * _n(c, "tomato_prune.motions.branches_per_trajectory"),
    "vine_indices": _vine_indices,
    "vine_optimisation": lambda c, w: _n(c, "vine_prune.optimisation.n_feasible")
    + 100.0 * _n(c, "vine_prune.optimisation.pop_size") * _n(c, "vine_prune.optimisation.n_gen"),
    "vine_evaluation": lambda c, w: _n(c, "vine_prune.evaluation.n_workspace")
    + 1e3 * _n(c, "vine_prune.evaluation.n_vines") * _n(c, "vine_prune.evaluation.ik_restarts"),
    "vine_readings_evaluation": lambda c, w: _n(c, "vine_prune.evaluation.n_workspace")
    + 1e3 * _n(c, "vine_prune.evaluation.n_vines") * _n(c, "vine_prune.evaluation.ik_restarts"),
    "vine_planning": _vine_planning,
    "vine_motions": lambda c, w: _vine_cut_points(c),
    "baselines_tomato_harvest": lambda c, w: _n(c, "baselines.tomato_harvest.base_search.n_candidates")
    * _n(c, "baselines.tomato_harvest.base_search.n_poses") + _tomato_targets(c),
    "baselines_apple_pick": lambda c, w: _n(c, "baselines.apple_pick.extra_apples") * _n(c, "baselines.apple_pick.ik_restarts"),
    "baselines_vine_prune": lambda c, w: _n(c, "baselines.vine_prune.n_monte_carlo"),
    "codesign_task": lambda c, w: _case_targets(_case(c, w)),
    "codesign_optimise": _codesign_optimise,
    "codesign_motion": lambda c, w: float((_case(c, w).get("motion") or {}).get("n_targets", 5)),
    "fmu_verify": lambda c, w: _n(c, "fmu_check.verify.n_fk"),
    "fmu_dynamics_verify": lambda c, w: _n(c, "fmu_check.dynamics.verify.n_static")
    + 100.0 * _n(c, "fmu_check.dynamics.verify.energy_duration_s"),
})


def work(rule: str, cfg: Mapping[str, Any], wildcards: Mapping[str, str]) -> float:
    """Work of one job of ``rule`` under ``cfg`` (1 for rules whose work the config does not size)."""
    fn = WORK.get(rule)
    if fn is None:
        return 1.0
    try:
        return max(float(fn(cfg, wildcards)), 1e-12)
    except (TypeError, ValueError, KeyError, ZeroDivisionError):
        return 1.0


# ----------------------------------------------------------------------------- estimate

@dataclass(frozen=True)
class Estimate:
    """CPU seconds of the jobs of a run, in total and per rule (with job counts)."""

    total_s: float
    by_rule: Mapping[str, tuple[int, float]]
    unpriced: tuple[str, ...] = ()   # rules the calibration run has no job of

    def lines(self, top: int = 5) -> list[str]:
        n = sum(c for c, _ in self.by_rule.values())
        head = f"[run] cost estimate: {n} jobs, about {fmt_cpu(self.total_s)}"
        biggest = sorted(self.by_rule.items(), key=lambda kv: -kv[1][1])[:top]
        parts = [f"{r} {fmt_cpu(s)}" + (f" ({c} jobs)" if c > 1 else "") for r, (c, s) in biggest if s > 0]
        out = [head + (f"; largest: {', '.join(parts)}" if parts else "")]
        if self.unpriced:
            out.append(f"[run] cost estimate: no calibration for {', '.join(self.unpriced)} (priced as a median job)")
        return out


def fmt_cpu(seconds: float) -> str:
    if seconds < 90:
        return f"{seconds:.0f} CPU-s"
    if seconds < 5400:
        return f"{seconds / 60:.1f} CPU-min"
    return f"{seconds / 3600:.1f} CPU-h"


def load_rates(path: str | Path = RATES_FILE) -> dict[str, Any]:
    """The calibration (``calibrate``'s output): per rule, the jobs of a measured run."""
    return json.loads(Path(path).read_text())


def _line(points: list[tuple[float, float]], w: float, fixed: float) -> float:
    """CPU seconds at work ``w`` from calibration points (work, cpu) of one job.

    Two or more points: the straight line through the two nearest in log-work (slope >= 0,
    intercept >= 0), so that a config between two calibration runs interpolates and one beyond
    them extrapolates from the nearer two. One point: ``fixed`` seconds plus the rest in
    proportion to the work.
    """
    pts = sorted(set(points))
    if len({p[0] for p in pts}) < 2:
        wr, cr = pts[0]
        a = min(fixed, cr)
        return a + (cr - a) * w / max(wr, 1e-12)
    near = sorted(pts, key=lambda p: abs(math.log(max(p[0], 1e-12) / w)))
    (w1, c1) = near[0]
    (w2, c2) = next(p for p in near[1:] if p[0] != w1)
    b = max(0.0, (c2 - c1) / (w2 - w1))
    a = c1 - b * w1
    if a < 0:  # a line through the origin's side: keep the slope of the larger point alone
        wl, cl = max((w1, c1), (w2, c2))
        a, b = 0.0, cl / wl
    return a + b * w


def job_cpu(job: Job, cfg: Mapping[str, Any], rates: Mapping[str, Any]) -> float | None:
    """Estimated CPU seconds of ``job`` (None: no job of its rule in the calibration)."""
    records = rates["rules"].get(job.rule)
    if not records:
        return None
    same = [r for r in records if r.get("wildcards", {}) == dict(job.wildcards)] or records
    w = work(job.rule, cfg, job.wildcards)
    if not any(r.get("wildcards", {}) == dict(job.wildcards) for r in records):
        # another wildcard value of the rule (a new arm, case, study): the mean job of each run
        by_work: dict[float, list[float]] = {}
        for r in records:
            by_work.setdefault(r["work"], []).append(r["cpu_s"])
        same = [{"work": k, "cpu_s": sum(v) / len(v)} for k, v in by_work.items()]
    return _line([(r["work"], r["cpu_s"]) for r in same], w, rates["fixed_s"])


def estimate(jobs: Iterable[Job], cfg: Mapping[str, Any], rates: Mapping[str, Any] | None = None) -> Estimate:
    """CPU seconds of ``jobs`` under the merged, validated config ``cfg``."""
    rates = load_rates() if rates is None else rates
    by_rule: dict[str, list[float]] = {}
    unpriced = []
    for job in jobs:
        c = job_cpu(job, cfg, rates)
        if c is None:
            unpriced.append(job.rule)
            c = rates["median_job_s"]
        by_rule.setdefault(job.rule, []).append(c)
    summed = {r: (len(v), float(sum(v))) for r, v in by_rule.items()}
    return Estimate(sum(s for _, s in summed.values()), summed, tuple(sorted(set(unpriced))))


# ----------------------------------------------------------------------------- calibration

def job_log_cpu(path: str | Path) -> float | None:
    """The ``job cpu time:`` of a job log (None if the job did not finish or wrote no log)."""
    try:
        text = Path(path).read_text(errors="replace")
    except OSError:
        return None
    found = re.findall(re.escape(CPU_NOTE) + r" ([0-9.]+) s", text)
    return float(found[-1]) if found else None


def dry_run_all(config_files: list[str], root: str | Path = ".") -> list[Job]:
    """Every job of a config (``snakemake -n -F``), with its log file."""
    cmd = [sys.executable, "-m", "snakemake", "--profile", "profiles/local", "--cores", "2", "-n", "-F", "--nolock",
           "--configfile", *config_files]
    r = subprocess.run(cmd, cwd=root, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"dry run failed:\n{r.stdout[-2000:]}{r.stderr[-2000:]}")
    return jobs_from_dry_run(r.stdout + "\n" + r.stderr)


def calibrate(runs: Iterable[tuple[Iterable[Job], Mapping[str, Any]]], root: str | Path = ".",
              source: str = "") -> dict[str, Any]:
    """The calibration file's content from the job logs of finished runs, each given as
    (its jobs, its merged config)."""
    rules: dict[str, list[dict]] = {}
    cpus, names, totals = [], [], {}
    for jobs, cfg in runs:
        name, total = cfg.get("run_name"), 0.0
        for job in jobs:
            c = job_log_cpu(Path(root, job.log)) if job.log else None
            if c is None:
                continue
            cpus.append(c)
            total += c
            rules.setdefault(job.rule, []).append({"run": name, "wildcards": dict(job.wildcards),
                                                   "work": work(job.rule, cfg, job.wildcards), "cpu_s": round(c, 3)})
        names.append(name)
        totals[name] = round(total, 1)
    if not cpus:
        raise ValueError("no job log with a 'job cpu time:' line: run the configs first")
    cpus.sort()
    return {"source": source, "runs": names, "jobs_cpu_s": totals, "fixed_s": cpus[0],
            "median_job_s": cpus[len(cpus) // 2], "rules": dict(sorted(rules.items()))}


# ----------------------------------------------------------------------------- confirmation

def threshold_s() -> float:
    try:
        return 3600.0 * float(os.environ.get(THRESHOLD_ENV, DEFAULT_THRESHOLD_H))
    except ValueError:
        return 3600.0 * DEFAULT_THRESHOLD_H


def confirm(est: Estimate, yes: bool, stdin=None, out=sys.stderr) -> bool:
    """Whether to start a run of estimated cost ``est`` (see the module doc for the rules)."""
    stdin = sys.stdin if stdin is None else stdin
    limit = threshold_s()
    if est.total_s <= limit:
        return True
    over = (f"[run] the estimate exceeds {fmt_cpu(limit)} ({THRESHOLD_ENV}="
            f"{os.environ.get(THRESHOLD_ENV, DEFAULT_THRESHOLD_H)} CPU-hours)")
    if yes:
        print(f"{over}: running, as --yes asks", file=out)
        return True
    if stdin is not None and stdin.isatty():
        print(f"{over}. Start it? [y/N] ", end="", file=out, flush=True)
        return stdin.readline().strip().lower() in ("y", "yes")
    if os.environ.get("CI", "").lower() == "true":
        print(f"{over}: running without asking (CI=true)", file=out)
        return True
    print(f"{over}; no terminal to ask on: not started. Pass --yes to run it "
          f"(or raise {THRESHOLD_ENV}).", file=out)
    return False


# ----------------------------------------------------------------------------- command line

def _config(files: list[str]) -> dict[str, Any]:
    from pipeline.workflow.precheck import load_config

    return load_config(*files)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    rest: list[str] = []
    if "--" in argv:
        i = argv.index("--")
        argv, rest = argv[:i], argv[i + 1:]
    p = argparse.ArgumentParser(prog="python -m pipeline.workflow.cost")
    sub = p.add_subparsers(dest="cmd", required=True)
    m = sub.add_parser("mode")
    m.add_argument("--report-target", action="append", default=[])
    sub.add_parser("is-dry-run")
    e = sub.add_parser("estimate")
    e.add_argument("--dry-run-log", required=True)
    e.add_argument("--configfiles", nargs="+", required=True)
    c = sub.add_parser("check")
    c.add_argument("--yes", action="store_true")
    c.add_argument("--configfiles", nargs="+", required=True)
    k = sub.add_parser("calibrate")
    k.add_argument("--configfiles", nargs="+", action="append", required=True, help="one run's config files (repeat)")
    k.add_argument("--source", default="")
    k.add_argument("--out", default=str(RATES_FILE))
    a = p.parse_args(argv)
    if a.cmd in ("estimate", "check") and not RATES_FILE.exists():
        print(f"[run] cost estimate: no calibration ({RATES_FILE.name} missing; python -m pipeline.workflow.cost "
              "calibrate makes it): not estimated", file=sys.stderr)
        return 0
    if a.cmd == "mode":
        print(run_mode(rest, a.report_target))
        return 0
    if a.cmd == "is-dry-run":
        return 0 if is_dry_run(rest) else 1
    if a.cmd == "estimate":
        est = estimate(jobs_from_dry_run(Path(a.dry_run_log).read_text(errors="replace")), _config(a.configfiles))
        print("\n".join(est.lines()))
        return 0
    if a.cmd == "check":
        r = subprocess.run(rest + ["--dry-run"], capture_output=True, text=True)
        if r.returncode != 0:  # the pre-check's or Snakemake's own refusal: shown as it is
            sys.stderr.write(r.stdout + r.stderr)
            return r.returncode
        est = estimate(jobs_from_dry_run(r.stdout + "\n" + r.stderr), _config(a.configfiles))
        print("\n".join(est.lines()), flush=True)
        return 0 if confirm(est, a.yes) else 1
    if a.cmd == "calibrate":
        rates = calibrate([(dry_run_all(files), _config(files)) for files in a.configfiles], source=a.source)
        Path(a.out).write_text(json.dumps(rates, indent=1) + "\n")
        print(f"{a.out}: runs {', '.join(map(str, rates['runs']))}; CPU time of their jobs: "
              + ", ".join(f"{k} {fmt_cpu(v)}" for k, v in rates["jobs_cpu_s"].items()))
        return 0
    return 2


if __name__ == "__main__":
    sys.exit(main())
