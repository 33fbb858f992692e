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
from dataclasses import dataclass

import numpy as np

from casadi_models.ik import AxisFreeTarget, IKOptions, PoseTarget, solve_ik
from casadi_models.kinematics import Kinematics

from .settings import Picking
from .task_space import acceptable_poses

Y_AXIS = (0.0, 1.0, 0.0)


@dataclass(frozen=True)
class DesignEval:
    """Per-pose outcome for one design: achieved eps [rad] (NaN if unsolved) and joint postures."""

    eps: np.ndarray
    q: np.ndarray
    picking: Picking

    @property
    def solved(self) -> np.ndarray:
        return np.isfinite(self.eps)

    @property
    def reachable(self) -> np.ndarray:
        """Eq. 15: angle tool Z - peduncle = 90 deg - eps within the acceptable band."""
        return self.solved & (np.abs(np.nan_to_num(self.eps, nan=np.inf)) <= self.picking.half_width + 1e-9)

    @property
    def alpha_deg(self) -> np.ndarray:
        """alpha_n = 90 - |eps_n| [deg]; 0 for unsolved poses."""
        return np.where(self.solved, 90.0 - np.degrees(np.abs(np.nan_to_num(self.eps))), 0.0)

    @property
    def sigma_deg(self) -> float:
        """Eq. 11 [deg]."""
        return float(np.mean(90.0 - self.alpha_deg))

    @property
    def reachability(self) -> float:
        return float(np.mean(self.reachable))


def arm_length_mm(d: np.ndarray) -> float:
    """Eq. 12: L = d1 + d3 + d5 + d7 [mm] of a design (d1, d3, d5, d7) [m]."""
    return float(np.sum(d) * 1e3)


def wrist_feasible(T: np.ndarray, d: np.ndarray, band: float, elbow_limit: float, step: float = math.radians(1.0)) -> np.ndarray:
    """Necessary condition for an IK solution with |eps| <= ``band`` (a rigorous pre-filter).

    For tomato7's spherical shoulder (at z = d1) and wrist, the wrist centre is
    W = O - d7 z_tool and |W - S|^2 = d3^2 + d5^2 + 2 d3 d5 cos(theta4) with |theta4| <= the
    elbow limit. ``z_tool(eps)`` is sampled every ``step``; the margin d7 * step / 2 bounds
    what |W - S| can do between samples, so no pose with a solution is rejected.
    """
    d1, d3, d5, d7 = d
    rmax = d3 + d5
    rmin = math.sqrt(max(d3 * d3 + d5 * d5 + 2 * d3 * d5 * math.cos(min(elbow_limit, math.pi)), 0.0))
    n = max(1, int(math.ceil(2 * band / step)))
    eps = np.linspace(-band, band, n + 1)
    margin = d7 * (2 * band / n if band > 0 else 0.0) / 2
    X, Z, O = T[:, :3, 0], T[:, :3, 2], T[:, :3, 3] - [0.0, 0.0, d1]
    a = np.sin(eps)[None, :, None] * X[:, None] + np.cos(eps)[None, :, None] * Z[:, None]  # tool Z (Eq. 3)
    r = np.linalg.norm(O[:, None] - d7 * a, axis=2)
    return np.any((r >= rmin - margin) & (r <= rmax + margin), axis=1)


def _elbow_limit(kin: Kinematics, p: np.ndarray) -> float:
    lo, hi = kin.arm.joint_limits(p)
    return float(max(abs(lo[3]), abs(hi[3])))


def ik_options(pk: Picking, threads: int = 0) -> IKOptions:
    return IKOptions(tol_pos_m=pk.tol_pos_m, tol_rot_rad=pk.tol_rot_rad, max_iter=pk.max_iter,
                     restarts=pk.restarts, threads=threads)


def evaluate_design(kin: Kinematics, T: np.ndarray, d: np.ndarray, pk: Picking, seed: int,
                    threads: int = 0) -> DesignEval:
    """Banded posture-free IK of ideal picking poses ``T`` (N, 4, 4) [m] for design ``d`` [m].

    One batched engine call per band, each on the poses no narrower band solved and
    that pass :func:`wrist_feasible` (poses failing it have no solution in the band).
    """
    p = kin.arm.design_vector(d)
    eps, Q = np.full(len(T), np.nan), np.full((len(T), kin.n), np.nan)
    todo = np.arange(len(T))
    opts, elbow = ik_options(pk, threads), _elbow_limit(kin, p)
    for band in pk.bands:
        try_ = todo[wrist_feasible(T[todo], d, band, elbow)]
        if try_.size == 0:
            continue
        res = solve_ik(kin, AxisFreeTarget(T[try_], Y_AXIS, -band, band), p=p, seed=seed, options=opts)
        ok = res.success
        eps[try_[ok]], Q[try_[ok]] = res.free[ok, 0], res.q[ok]
        todo = np.setdiff1d(todo, try_[ok])
    return DesignEval(eps, Q, pk)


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
    return DesignEval(eps, Q, pk)


def picking_angle_deg(kin: Kinematics, ev: DesignEval, d: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Eq. 15 from the solved postures: angle between the FK tool Z axis and the peduncle
    direction ``u`` (N, 3) [deg]; NaN where unsolved (an independent check of ``ev.eps``)."""
    out = np.full(len(u), np.nan)
    ok = ev.solved
    if ok.any():
        Z = kin.fk(ev.q[ok], kin.arm.design_vector(d))[:, :3, 2]
        out[ok] = np.degrees(np.arccos(np.clip(np.einsum("ni,ni->n", Z, u[ok]), -1.0, 1.0)))
    return out
