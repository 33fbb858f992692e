"""Picking reachability of one arm design under posture freedom (Peng et al. 2024, Eq. 2-3,
11, 12, 15 and Algorithm 1's inner loop).

For each ideal picking pose T_s the tool may take any acceptable posture
T_s Rot(y_e, eps), eps = 90 deg - alpha. Algorithm 1 tries alpha = 90 deg and then
alternately further away in 2-degree steps until the IK succeeds; we replace the discrete
steps by the continuous free angle of the IK engine (:class:`casadi_models.ik.AxisFreeTarget`
about the target's own y axis) within widening bands |eps| <= b_1 < b_2 < ...: a pose is
solved in the first band that admits a solution (from the same seeds), so the achieved
|eps| is at most that band's bound. :func:`evaluate_discrete` is the discrete version.

alpha_n = 90 deg - |eps_n| in [0, 90] deg is the paper's picking angle (Eq. 11 needs
alpha_n in [0, 90] for 90 deg - |alpha_n| >= 0); a pose no band solves gets alpha_n = 0
(Algorithm 1's loop ends at alpha = 0). sigma = mean(90 deg - alpha_n) [deg] (Eq. 11);
L = d1 + d3 + d5 + d7 [mm] (Eq. 12); reachability = share of poses solved with the tool Z
axis at 60-120 deg to the peduncle (Eq. 15).
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from casadi_models.ik import IKOptions, PoseTarget, solve_ik
from casadi_models.kinematics import Kinematics
from pipeline.toolkit.reach import (DesignRun, PostureFree, Reach, elbow_limit, posture_free, posture_free_many,
                                    spherical_wrist_filter)

from .settings import Picking
from .task_space import acceptable_poses

Y_AXIS = (0.0, 1.0, 0.0)
ELBOW_JOINT = 4  # tomato7's elbow (joint 4) bounds the shoulder-wrist distance

DesignEval = Reach


def design_eval(eps: np.ndarray, q: np.ndarray, pk: Picking) -> Reach:
    """Per-pose outcome: achieved eps [rad] (NaN if unsolved) and joint postures."""
    return Reach(eps, q, pk.half_width)


def arm_length_mm(d: np.ndarray) -> float:
    """Eq. 12: L = d1 + d3 + d5 + d7 [mm] of a design (d1, d3, d5, d7) [m]."""
    return float(np.sum(d) * 1e3)


def wrist_feasible(T: np.ndarray, d: np.ndarray, band: float, elbow_limit: float, step: float = math.radians(1.0)) -> np.ndarray:
    """Necessary condition for an IK solution with |eps| <= ``band`` (a rigorous pre-filter,
    :func:`pipeline.toolkit.reach.spherical_wrist_filter` with tomato7's d1, d3, d5, d7)."""
    d1, d3, d5, d7 = d
    return spherical_wrist_filter(d1, d3, d5, d7, elbow_limit, step)(T, band)


def ik_options(pk: Picking, threads: int = 0) -> IKOptions:
    return IKOptions(tol_pos_m=pk.tol_pos_m, tol_rot_rad=pk.tol_rot_rad, max_iter=pk.max_iter,
                     restarts=pk.restarts, threads=threads)


def posture_free_spec(pk: Picking, threads: int = 0) -> PostureFree:
    """The banded free-angle search of the study (about the target's y axis)."""
    return PostureFree(Y_AXIS, pk.bands, pk.half_width, ik_options(pk, threads))


def evaluate_design(kin: Kinematics, T: np.ndarray, d: np.ndarray, pk: Picking, seed: int,
                    threads: int = 0) -> Reach:
    """Banded posture-free IK of ideal picking poses ``T`` (N, 4, 4) [m] for design ``d`` [m]
    (:func:`pipeline.toolkit.reach.posture_free` with tomato7's wrist pre-filter)."""
    p = kin.arm.design_vector(d)
    d1, d3, d5, d7 = d
    pre = spherical_wrist_filter(d1, d3, d5, d7, elbow_limit(kin, p, ELBOW_JOINT))
    return posture_free(kin, T, p, posture_free_spec(pk, threads), seed, prefilter=pre)


def evaluate_designs(kin: Kinematics, T: np.ndarray, ds: Sequence[np.ndarray], pk: Picking, seed: int,
                     threads: int = 0) -> list[Reach]:
    """:func:`evaluate_design` of several designs [m] at once: their batches share engine calls
    (:func:`pipeline.toolkit.reach.posture_free_many`); each result equals its own call."""
    runs = []
    for d in ds:
        p = kin.arm.design_vector(d)
        d1, d3, d5, d7 = d
        runs.append(DesignRun(p, spherical_wrist_filter(d1, d3, d5, d7, elbow_limit(kin, p, ELBOW_JOINT))))
    return posture_free_many(kin, T, runs, posture_free_spec(pk, threads), seed)


def discrete_angles(step: float, limit: float) -> np.ndarray:
    """Algorithm 1's order of eps: 0, +step, -step, +2 step, ... up to |eps| <= limit [rad]."""
    k = np.arange(1, int(math.floor(limit / step + 1e-9)) + 1)
    return np.concatenate([[0.0], np.stack([k * step, -k * step], axis=1).reshape(-1)])


def evaluate_discrete(kin: Kinematics, T: np.ndarray, d: np.ndarray, pk: Picking, seed: int,
                      limit: float | None = None, threads: int = 0) -> DesignEval:
    """Algorithm 1's inner loop: full-pose IK at eps = 0, +-step, +-2 step, ... (|eps| <= limit,
    default the last band); each pose keeps the first eps that solves."""
    p = kin.arm.design_vector(d)
    eps, Q = np.full(len(T), np.nan), np.full((len(T), kin.n), np.nan)
    todo = np.arange(len(T))
    opts = ik_options(pk, threads)
    for e in discrete_angles(pk.discrete_step, pk.bands[-1] if limit is None else limit):
        if todo.size == 0:
            break
        res = solve_ik(kin, PoseTarget(acceptable_poses(T[todo], e)), p=p, seed=seed, options=opts)
        ok = res.success
        eps[todo[ok]], Q[todo[ok]] = e, res.q[ok]
        todo = todo[~ok]
    return design_eval(eps, Q, pk)


def picking_angle_deg(kin: Kinematics, ev: DesignEval, d: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Eq. 15 from the solved postures: angle between the FK tool Z axis and the peduncle
    direction ``u`` (N, 3) [deg]; NaN where unsolved (an independent check of ``ev.eps``)."""
    out = np.full(len(u), np.nan)
    ok = ev.solved
    if ok.any():
        Z = kin.fk(ev.q[ok], kin.arm.design_vector(d))[:, :3, 2]
        out[ok] = np.degrees(np.arccos(np.clip(np.einsum("ni,ni->n", Z, u[ok]), -1.0, 1.0)))
    return out
