"""The hot spots of issue 26, new path against the old one on the full config's data, in one process.

* vine_indices: global indices of ``--designs`` designs on the default reading's Gauss-Legendre grid
  (48,000 nodes) through the affine Jacobian basis (:class:`pipeline.toolkit.indices.Evaluator`)
  and through the CasADi Gram Function (``affine=False``, the path before): seconds per design,
  ratio, largest relative difference of any index.
* tomato_prune_posture: the slide-grid cost of ``--forms`` forms at the paper's design, once per
  distinct cut point (:func:`pipeline.tomato_prune.posture.grid_cost`) against once per form
  (:func:`~pipeline.tomato_prune.posture.axis_cost`): seconds, ratio, identical or not.
* tomato_prune_sensitivity: the paper's solver (:func:`pipeline.tomato_prune.baseline.paper_posture`)
  on ``--paper-forms`` seeded forms with the scalar penalty and with the NumPy-vector penalty it had
  before: seconds, ratio, largest slide difference.

CPU seconds (``time.process_time``) are printed beside wall seconds: on a shared machine they are
the number to compare.

    .venv/bin/python benchmarks/hot_spots.py
    .venv/bin/python benchmarks/hot_spots.py --designs 5 --forms 2000 --paper-forms 20
"""
from __future__ import annotations

import argparse
import time

import numpy as np

import pipeline.tomato_prune.baseline as baseline
from casadi_models.arm_files import load_arm
from pipeline.tomato_prune.geometry import prrpr_geometry
from pipeline.tomato_prune.posture import axis_cost, d1_grid, grid_cost
from pipeline.tomato_prune.study import forms, paper_design, study_settings, task_space_study
from pipeline.toolkit import indices as ix
from pipeline.toolkit.sampling import rng_from
from pipeline.vine_prune.study import grids
from pipeline.workflow.precheck import load_config


def clock(fn):
    """(result, wall s, CPU s) of fn()."""
    t, c = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - t, time.process_time() - c


def report(name: str, new: tuple, old: tuple, agreement: str) -> None:
    print(f"{name}: new {new[1]:.3f} s wall / {new[2]:.3f} s CPU, old {old[1]:.3f} s / {old[2]:.3f} s; "
          f"CPU ratio {old[2] / max(new[2], 1e-9):.1f}x; {agreement}", flush=True)


def vine(cfg: dict, n: int) -> None:
    ev, gl, _ = grids(cfg["vine_prune"], cfg["seed"])
    ref = ix.Evaluator(ev.kin, affine=False)
    designs = [(1.0, float(r)) for r in np.geomspace(0.1, 10.0, n)]
    ix.global_indices(ev, gl, designs[0]), ix.global_indices(ref, gl, designs[0])   # basis and maps built
    new = clock(lambda: [ix.global_indices(ev, gl, p) for p in designs])
    old = clock(lambda: [ix.global_indices(ref, gl, p) for p in designs])
    rel = max(abs(a[k] - b[k]) / abs(b[k]) for a, b in zip(new[0], old[0]) for k in a if b[k])
    report(f"vine_indices, {n} designs x {len(gl.W)} nodes", new, old, f"largest relative difference {rel:.1e}")


def posture(cfg: dict, n: int) -> None:
    s = study_settings(cfg["tomato_prune"])
    g = prrpr_geometry(load_arm(s.arm))
    D, l = forms(task_space_study(cfg["tomato_prune"], cfg["seed"]))
    D, l = D[:n], l[:n]
    d1max, d4max = paper_design(s)
    grid = d1_grid(d1max, s.d1_step)
    new = clock(lambda: grid_cost(g, D, l, grid, d4max))
    old = clock(lambda: axis_cost(g, D[:, None, :], l[:, None, :], grid[None, :], d4max))
    report(f"tomato_prune_posture grid cost, {n} forms x {grid.size} slide positions", new, old,
           "identical" if np.array_equal(new[0], old[0]) else "DIFFERENT")


def paper_solver(cfg: dict, n: int) -> None:
    s = study_settings(cfg["tomato_prune"])
    g = prrpr_geometry(load_arm(s.arm))
    D, l = forms(task_space_study(cfg["tomato_prune"], cfg["seed"]))
    idx = np.sort(rng_from(cfg["seed"], "hot_spots").choice(len(D), size=n, replace=False))
    design = paper_design(s)

    def run():
        return np.array([baseline.paper_posture(g, D[i], l[i], *design, s.baseline_penalty) for i in idx])

    new = clock(run)
    scalar, baseline._penalised = baseline._penalised, baseline.penalised_vector
    try:
        old = clock(run)
    finally:
        baseline._penalised = scalar
    report(f"tomato_prune paper solver, {n} forms", new, old,
           f"largest slide difference {np.abs(new[0] - old[0]).max():.1e} m")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--designs", type=int, default=20, help="vine_indices designs")
    ap.add_argument("--forms", type=int, default=8400, help="tomato_prune forms of the slide-grid cost")
    ap.add_argument("--paper-forms", type=int, default=100, help="forms solved by the paper's solver")
    args = ap.parse_args()
    cfg = load_config("config/config.yaml")
    vine(cfg, args.designs)
    posture(cfg, args.forms)
    paper_solver(cfg, args.paper_forms)


if __name__ == "__main__":
    main()
