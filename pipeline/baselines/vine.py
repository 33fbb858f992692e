"""vine_prune task (Molaei & Ghatrehsamani 2022): the study's vine cut-points for commercial
7R arms beside prubot7, with the study's own reach rule
(:func:`pipeline.vine_prune.evaluation.reach_cut_points`: cut pose in the approach cone,
roll free, then the straight segment to the pre-pruning point), and the global
translational indices of the arm sections (:mod:`pipeline.vine_prune.indices`).

Each arm carries the paper's 0.44 m pruning end-effector on its flange and is placed like
Prubot: shoulder R from the trunk at the shoulder height, base on the platform wall d1
(the arm's own base-to-shoulder length) behind the shoulder.
"""
from __future__ import annotations

from typing import Any, Mapping, Sequence

import numpy as np
import pandas as pd

from casadi_models.arm import Arm
from casadi_models.kinematics import build_kinematics
from pipeline.toolkit.sampling import rng_from
from pipeline.toolkit import indices as ix
from pipeline.toolkit.row_reach import KINDS, reach_cut_points

from .mounting import arm_section

# joints integrated by the vine study (joint 1 turns the whole arm and leaves the indices unchanged)
INDEX_JOINTS = (1, 2, 3)


def read_cut_points(path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cut-points (N, 3) [m, world], kind indices (N,), prubot7's reached flags (N,) from the study's CSV."""
    df = pd.read_csv(path)
    missing = {"kind", "x_m", "y_m", "z_m", "reached"} - set(df.columns)
    if missing:
        raise ValueError(f"{path}: missing column(s) {sorted(missing)}")
    bad = sorted(set(df["kind"]) - set(KINDS))
    if bad:
        raise ValueError(f"{path}: column 'kind' has {bad}; allowed {list(KINDS)}")
    kinds = np.array([KINDS.index(k) for k in df["kind"]])
    return df[["x_m", "y_m", "z_m"]].to_numpy(float), kinds, df["reached"].to_numpy(bool)


def arm_row(arm: str, design: str, success: np.ndarray, kinds: np.ndarray, **extra) -> dict[str, Any]:
    """Cut-points reached [%], overall and per kind (trunk, head, cane)."""
    row = {"task": "vine_prune", "arm": arm, "design": design, "n_targets": int(success.size),
           "reachability_pct": 100 * float(np.mean(success))}
    for i, k in enumerate(KINDS):
        row[f"{k}_pct"] = 100 * float(np.mean(success[kinds == i])) if np.any(kinds == i) else None
    row.update(extra)
    return row


def reach(evaluation: Mapping[str, Any], arm_file: str, X: np.ndarray, seed: int) -> np.ndarray:
    """Success flags of the study's reach rule for the arm file ``arm_file`` (path)."""
    return reach_cut_points(evaluation, arm_file, X, seed)["success"]


def section_indices(arm: Arm, n_joints: int, p: Sequence[float], n: int, seed: int) -> dict[str, float]:
    """Global translational indices (:func:`pipeline.vine_prune.indices.global_indices`) of the
    point at the origin of frame ``n_joints`` of ``arm`` (the wrist centre), over a seeded
    Monte Carlo grid of joints 2-4 (other joints at 0) for design ``p`` [m].

    With ``n_joints = 5`` the point lies on the axis of joint 5 (the origin of frame 5 does
    not move with q5, in either DH convention), so joint 5 adds a zero column to J_T and the
    indices are those of joints 1-4: the arm section, also for Panda's offset elbow.
    """
    kin = build_kinematics(arm if n_joints == arm.n else arm_section(arm, n_joints, 0.0))
    lo, hi = kin.arm.joint_limits(np.asarray(p, dtype=float) if len(p) else None)
    grid = ix.monte_carlo_grid(lo, hi, INDEX_JOINTS, n, rng_from(seed, "baselines", "indices", arm.name))
    return ix.global_indices(ix.Evaluator(kin), grid, p)
