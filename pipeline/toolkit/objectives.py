"""Objectives and constraints of a design, chosen by name from a registry.

Every objective reads one posture-free evaluation of the design (:class:`Evaluator`, cached
per design) and returns a number in the unit it states; ``sense`` says whether it is
minimised or maximised (the optimiser negates maximised ones). Constraints are ``g <= 0``.

Registry (name: unit, sense):

* ``sigma``: mean deviation from the ideal tool frame, deg, min (Peng et al. 2024, Eq. 11).
* ``unreachability``: share of targets not reached, -, min (1 - reachability, Eq. 15).
* ``total_length``: sum of |a| + |d| over the DH rows plus the tool offset, mm, min (Eq. 12
  for tomato7, whose rows hold only d1, d3, d5, d7).
* ``manipulability``: mean translational manipulability sqrt(det(J J^T)) over the reached
  targets' postures, m^3 (3 x n linear Jacobian), max (Molaei & Ghatrehsamani 2022, Eq. 5).
* ``isotropy``: mean det(J J^T)^(1/3) / (trace(J J^T) / 3) over the same postures, -, max (Eq. 7-9).
* ``joint_travel``: the largest joint excursion any reached target needs, mm for prismatic
  joints (their extension) if the arm has any, else deg from mid-range; min. The epigraph LP
  of :func:`casadi_models.minimax.smallest_limits` over the reached targets' travel.
* ``minimax_limits``: Ma et al. 2024's minimax (Section 4, equal weights): the sum of the
  smallest values of the design variables that set upper joint limits (d1max + d4max for
  PRRPR) keeping every reached target's posture inside them, mm (deg for a revolute joint's
  limit), min; :func:`casadi_models.minimax.smallest_design_limits`. The arm must have such
  design variables.

Constraint ``min_reachability`` (value r): r - reachability <= 0.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from casadi_models.kinematics import Kinematics
from casadi_models.minimax import design_limits, smallest_design_limits, smallest_limits

from .reach import Reach


@dataclass
class Evaluator:
    """Reach of designs on fixed targets, cached per design vector.

    ``reach(p, q0, hint)`` evaluates design ``p`` (SI) from first starts ``q0`` with the early-exit
    ``hint`` of :func:`pipeline.toolkit.reach.posture_free` (both None: the cold solve). With
    ``warm_start``, each new design starts every target from the postures of the nearest
    design evaluated so far (distance in the box-normalised design space) where that design
    solved it (the cold mid-range start elsewhere), and gives up early in the bands that
    design needed no solution in.
    """

    kin: Kinematics
    reach: Callable[[np.ndarray, np.ndarray | None, np.ndarray | None], Reach]
    warm_start: bool = False
    cache: dict = field(default_factory=dict)
    archive: list = field(default_factory=list)

    def __call__(self, p: np.ndarray) -> Reach:
        p = self.kin.arm.design_vector(p)
        key = tuple(np.round(p, 12))
        if key not in self.cache:
            near = self._nearest(p) if self.warm_start else None
            r = self.reach(p, None, None) if near is None else self.reach(p, near.q, near.band)
            self.cache[key] = r
            if self.warm_start:
                self.archive.append((p, r))
        return self.cache[key]

    def _nearest(self, p: np.ndarray) -> Reach | None:
        if not self.archive:
            return None
        lo, hi = self.kin.arm.design_bounds
        scale = np.where(hi > lo, hi - lo, 1.0)
        dist = [float(np.linalg.norm((p - a) / scale)) for a, _ in self.archive]
        return self.archive[int(np.argmin(dist))][1]


@dataclass(frozen=True)
class Objective:
    name: str
    unit: str
    sense: str  # "min" or "max"
    fn: Callable[[Evaluator, np.ndarray], float]


def total_length_mm(kin: Kinematics, p: np.ndarray) -> float:
    """Sum of |a| + |d| over the DH rows plus |tool d| [mm] (prismatic joints at zero)."""
    arm = kin.arm
    s = 0.0
    for j in arm.joints:
        s += abs(arm.resolve(j.a, p)) + abs(arm.resolve(j.d, p))
    s += abs(arm.tool_d)
    return float(s * 1e3)


def _gram(ev: Evaluator, p: np.ndarray) -> np.ndarray:
    r = ev(p)
    q = r.q[r.reachable]
    if len(q) == 0:
        return np.zeros((0, 3, 3))
    J = ev.kin.jacobian(q, p)
    J = J[None] if J.ndim == 2 else J
    Jt = J[:, :3, :]
    return Jt @ Jt.transpose(0, 2, 1)


def manipulability(ev: Evaluator, p: np.ndarray) -> float:
    G = _gram(ev, p)
    return float(np.mean(np.sqrt(np.clip(np.linalg.det(G), 0, None)))) if len(G) else 0.0


def isotropy(ev: Evaluator, p: np.ndarray) -> float:
    G = _gram(ev, p)
    if not len(G):
        return 0.0
    det, tr = np.clip(np.linalg.det(G), 0, None), np.trace(G, axis1=1, axis2=2)
    return float(np.mean(np.where(tr > 0, np.cbrt(det) / (tr / 3), 0.0)))


def joint_travel(ev: Evaluator, p: np.ndarray) -> float:
    r = ev(p)
    q = r.q[r.reachable]
    arm = ev.kin.arm
    prismatic = np.array([j.type == "P" for j in arm.joints])
    if len(q) == 0:
        lo, hi = arm.joint_limits(p)
        return float(np.max(hi[prismatic]) * 1e3) if prismatic.any() else math.degrees(float(np.max(hi - lo)) / 2)
    if prismatic.any():
        return float(np.max(smallest_limits(np.abs(q[:, prismatic]))) * 1e3)
    lo, hi = arm.joint_limits(p)
    return float(np.degrees(np.max(smallest_limits(np.abs(q - (lo + hi) / 2)))))


def minimax_limits(ev: Evaluator, p: np.ndarray) -> float:
    """Sum of the smallest design limits keeping the reached targets' postures inside, mm (deg);
    the design's own limits if nothing is reached."""
    r = ev(p)
    arm = ev.kin.arm
    q = r.q[r.reachable]
    lim = smallest_design_limits(arm, q) if len(q) else {v: float(arm.design_vector(p)[arm.design_names.index(v)])
                                                      for _, v in design_limits(arm)}
    rev = {v for i, v in design_limits(arm) if arm.joints[i].type == "R"}
    return float(sum(math.degrees(x) if v in rev else 1e3 * x for v, x in lim.items()))


OBJECTIVES: dict[str, Objective] = {o.name: o for o in (
    Objective("sigma", "deg", "min", lambda ev, p: ev(p).sigma_deg),
    Objective("unreachability", "-", "min", lambda ev, p: 1.0 - ev(p).reachability),
    Objective("total_length", "mm", "min", lambda ev, p: total_length_mm(ev.kin, p)),
    Objective("manipulability", "m^3", "max", manipulability),
    Objective("isotropy", "-", "max", isotropy),
    Objective("joint_travel", "mm or deg", "min", joint_travel),
    Objective("minimax_limits", "mm or deg", "min", minimax_limits),
)}

CONSTRAINTS: dict[str, Callable[[Evaluator, np.ndarray, float], float]] = {
    "min_reachability": lambda ev, p, v: v - ev(p).reachability,
}


def objective(name: str) -> Objective:
    if name not in OBJECTIVES:
        raise ValueError(f"objective {name!r}: allowed {sorted(OBJECTIVES)}")
    return OBJECTIVES[name]
