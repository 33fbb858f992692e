"""Objectives and constraints of a design, chosen by name from a registry.

Every objective reads one posture-free evaluation of the design (:class:`Evaluator`, cached
per design) and returns a number in the unit it states; ``sense`` says whether it is
minimised or maximised (the optimiser negates maximised ones). Constraints are ``g <= 0``.

Registry (name: unit, sense):

* ``sigma``: mean deviation from the ideal tool frame, deg, min (Peng et al. 2024, Eq. 11).
* ``unreachability``: share of targets not reached, -, min (1 - reachability, Eq. 15).
* ``total_length``: sum of |a| + |d| over the DH rows (constant offsets), plus the stroke
  upper - lower of every prismatic joint (at the design: a design variable setting a limit
  counts), plus the tool offset, mm, min (Eq. 12 for tomato7, whose rows hold only d1, d3, d5,
  d7; :func:`total_length_mm`).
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

* ``peak_torque``: the largest |tau_i| / tau_limit_i over the design's motion set (-, the
  motors' peak or rated joint torque of the arm file, ``motion.torque_limits.which``), min.
  Dimensionless so that one number covers joints of different motors; > 1 means a motor is
  overloaded somewhere.
* ``energy``: mechanical energy of the motion set, sum over motions of
  int sum_i |tau_i qd_i| dt, J, min (braking counted as work: no regeneration).

The motion set of a design (:class:`MotionSet`): from home (zero posture clipped to the joint
limits) to each of the first K reached targets of one seeded order of the task's targets and
back, quintic segments timed by the kinematic limits only (joint speed and acceleration, the
case's motion margin), so that the torque numbers say what the design's motors must deliver
at the speed the kinematic limits allow. Torques: the arm file's inertial data, payload
included, batched generated C (:func:`pipeline.toolkit.motion.timing_dynamics`). A design that
reaches none of the targets has an empty set (peak_torque and energy 0): pair these with
``unreachability``, ``sigma`` or ``min_reachability`` (the codesign settings require it).

Constraints (g <= 0): ``min_reachability`` (value r): r - reachability; ``torque_feasible``
(value r, e.g. 1): peak_torque - r.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from casadi_models.kinematics import Kinematics
from casadi_models.minimax import design_limits, smallest_design_limits, smallest_limits

from pipeline.toolkit.trajectory import quintic

from .motion import Limits, TorqueSettings, segment_durations, timing_dynamics, torque_check
from .reach import Reach


@dataclass
class MotionSet:
    """The motion set of a design (see the module docstring): K = ``n_targets`` targets taken in
    ``order`` (a fixed permutation of the task's targets, so designs share targets where they
    reach them), segments of at least ``T_min`` s in whole ``dt`` steps within ``limits``,
    torques at ``torque.samples`` points per segment against ``torque.which`` limits."""

    kin: Kinematics
    order: np.ndarray
    n_targets: int
    T_min: float
    dt: float
    limits: Limits
    torque: TorqueSettings = TorqueSettings()
    dyn: object = None

    def waypoints(self, p: np.ndarray, r: Reach) -> np.ndarray:
        """Home, target, home, ... (2K+1, n) [rad or m]; (0, n) with no reached target."""
        lo, hi = self.kin.arm.joint_limits(p)
        home = np.clip(np.zeros(self.kin.n), lo, hi)
        picks = [i for i in self.order if r.reachable[i]][: self.n_targets]
        if not picks:
            return np.zeros((0, self.kin.n))
        return np.stack([home] + [q for i in picks for q in (np.clip(r.q[i], lo, hi), home)])

    def __call__(self, p: np.ndarray, r: Reach) -> dict:
        """Peak |tau| / limit (-), energy [J], number of motions and total duration [s].

        Without friction the way back (target -> home) is the way out reversed in time:
        q_back(u) = q_out(1 - u), q' flips sign, q'' does not, and tau = M q'' + C(q, q') q' + g
        is even in q', so its torques and |tau . qd| are the way out's mirrored; only the way
        out is evaluated then and its energy counted twice."""
        Q = self.waypoints(p, r)
        if len(Q) == 0:
            return {"peak_torque": 0.0, "energy": 0.0, "n_motions": 0, "duration_s": 0.0}
        tt = torque_check(self.kin.arm, self.torque, p, self.dyn or timing_dynamics(self.kin.arm))
        T = segment_durations(Q, self.T_min, self.dt, self.limits)
        seg = np.arange(len(T)) if tt.friction else np.arange(0, len(T), 2)  # all, or the ways out
        u = np.linspace(0.0, 1.0, self.torque.samples)
        parts = [quintic(Q[k], Q[k + 1], T[k], u * T[k]) for k in seg]
        q, qd, qdd = (np.concatenate([x[i] for x in parts]) for i in range(3))
        tau = np.atleast_2d(tt.dyn.inverse_dynamics(q, qd, qdd, tt.p))
        power = np.abs(tau * qd).sum(axis=1).reshape(len(seg), len(u))
        work = np.sum(0.5 * (power[:, 1:] + power[:, :-1]) * np.diff(u)[None, :], axis=1) * T[seg]
        return {"peak_torque": float(np.max(np.abs(tau) / tt.limit)),
                "energy": float(work.sum() * (len(T) / len(seg))),
                "n_motions": (len(Q) - 1) // 2, "duration_s": float(T.sum())}


@dataclass
class Evaluator:
    """Reach of designs on fixed targets, cached per design vector.

    ``reach(p, q0, hint)`` evaluates design ``p`` (SI) from first starts ``q0`` with the early-exit
    ``hint`` of :func:`pipeline.toolkit.reach.posture_free` (both None: the cold solve). With
    ``warm_start``, each new design starts every target from the postures of the nearest
    design evaluated so far (distance in the box-normalised design space) where that design
    solved it (the cold mid-range start elsewhere), and gives up early in the bands that
    design needed no solution in. With ``previous_postures`` (reach escalation on) the nearest
    evaluated design's :class:`Reach` (None for the first) is handed to ``reach`` as its fourth
    argument: its postures seed the escalation (cold), and the targets it escalated in vain get
    a short budget (warm, the early exit of :func:`pipeline.toolkit.reach.budgets`).
    """

    kin: Kinematics
    reach: Callable[..., Reach]
    warm_start: bool = False
    cache: dict = field(default_factory=dict)
    archive: list = field(default_factory=list)
    motion_set: MotionSet | None = None
    torque_cache: dict = field(default_factory=dict)
    previous_postures: bool = False
    reach_many: Callable[..., list[Reach]] | None = None

    def batch(self, ps: Sequence[np.ndarray]) -> list[Reach]:
        """The reach of designs ``ps`` (SI), the new ones evaluated together through
        ``reach_many(ps, q0s, hints, nears)`` (one engine call per band and escalation step for
        all of them; without it one by one). Warm starts and the escalation's previous design
        come from the designs evaluated before the chunk: the first chunks double in size
        (1, 1, 2, 4, ... designs) while the archive is smaller than the batch, then a whole
        batch (an NSGA-II generation) goes at once."""
        P = [self.kin.arm.design_vector(p) for p in ps]
        keys = [tuple(np.round(p, 12)) for p in P]
        if self.reach_many is None:
            return [self(p) for p in P]
        todo = list({k: p for k, p in zip(keys, P) if k not in self.cache}.items())
        nearby = self.warm_start or self.previous_postures
        while todo:
            size = max(1, len(self.archive)) if nearby else len(todo)
            chunk, todo = todo[:size], todo[size:]
            near = [self._nearest(p) if nearby else None for _, p in chunk]
            warm = [n if self.warm_start else None for n in near]
            rs = self.reach_many([p for _, p in chunk], [None if n is None else n.q for n in warm],
                                 [None if n is None else n.band for n in warm],
                                 near if self.previous_postures else [None] * len(chunk))
            for (k, p), r in zip(chunk, rs):
                self.cache[k] = r
                if nearby:
                    self.archive.append((p, r))
        return [self.cache[k] for k in keys]

    def torques(self, p: np.ndarray) -> dict:
        """The design's :class:`MotionSet` numbers (cached per design)."""
        if self.motion_set is None:
            raise ValueError("objectives peak_torque / energy / torque_feasible need a motion set: "
                             "the Evaluator was built without one (motion limits not given)")
        p = self.kin.arm.design_vector(p)
        key = tuple(np.round(p, 12))
        if key not in self.torque_cache:
            self.torque_cache[key] = self.motion_set(p, self(p))
        return self.torque_cache[key]

    def __call__(self, p: np.ndarray) -> Reach:
        p = self.kin.arm.design_vector(p)
        key = tuple(np.round(p, 12))
        if key not in self.cache:
            near = self._nearest(p) if self.warm_start or self.previous_postures else None
            if self.previous_postures:  # the reach escalation gets the nearest design's Reach
                r = self.reach(p, None if near is None or not self.warm_start else near.q,
                               None if near is None or not self.warm_start else near.band, near)
            elif near is None:
                r = self.reach(p, None, None)
            else:
                r = self.reach(p, near.q, near.band)
            self.cache[key] = r
            if self.warm_start or self.previous_postures:
                self.archive.append((p, r))
        return self.cache[key]

    def _nearest(self, p: np.ndarray) -> Reach | None:
        if not self.archive:
            return None
        lo, hi = self.kin.arm.design_bounds
        scale = np.where(hi > lo, hi - lo, 1.0)
        A = np.array([a for a, _ in self.archive])
        dist = np.linalg.norm((p - A) / scale, axis=1)
        return self.archive[int(np.argmin(dist))][1]


@dataclass(frozen=True)
class Objective:
    name: str
    unit: str
    sense: str  # "min" or "max"
    fn: Callable[[Evaluator, np.ndarray], float]


def total_length_mm(kin: Kinematics, p: np.ndarray) -> float:
    """What a designer pays for in length [mm]: the sum over the DH rows of |a| + |d| (d the
    row's constant offset), plus each prismatic joint's stroke upper - lower (resolved at design
    ``p``, so a design variable that sets a limit counts through it), plus |tool d|. A lift of
    200-800 mm adds 600 mm; tomato7 (revolute only) keeps Eq. 12's d1 + d3 + d5 + d7."""
    arm = kin.arm
    lo, hi = arm.joint_limits(p)
    s = 0.0
    for i, j in enumerate(arm.joints):
        s += abs(arm.resolve(j.a, p)) + abs(arm.resolve(j.d, p))
        if j.type == "P":
            s += hi[i] - lo[i]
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
    Objective("peak_torque", "-", "min", lambda ev, p: ev.torques(p)["peak_torque"]),
    Objective("energy", "J", "min", lambda ev, p: ev.torques(p)["energy"]),
)}
TORQUE_NAMES = ("peak_torque", "energy", "torque_feasible")  # need a motion set


def has_motors(arm) -> bool:
    """True if ``arm`` has a ``dynamics`` block with motors (torques can be computed)."""
    return arm.dynamics is not None and bool(arm.dynamics.motors)


def torque_requests(c: Mapping[str, Any]) -> list[tuple[str, Any]]:
    """(field, value) of every part of case ``c`` (a config mapping) that needs joint torques:
    torque objectives, the torque_feasible constraint, torque-aware motion timing."""
    out = [("objectives", n) for n in c.get("objectives", []) if n in TORQUE_NAMES]
    out += [(f"constraints[{k}].name", g["name"]) for k, g in enumerate(c.get("constraints", []))
            if g.get("name") in TORQUE_NAMES]
    if (c.get("motion", {}).get("torque_limits") or {}).get("use"):
        out.append(("motion.torque_limits.use", True))
    return out


def torque_check_runs(c: Mapping[str, Any]) -> bool:
    """Whether the FMU torque check (arm_dynamics FMU) of case ``c`` runs: its arm has inertial
    data and motors. A kinematics-only arm runs every kinematic part of the loop and the servo
    FMU check; its torque numbers are skipped with that reason in the summary (a case asking
    for torques with such an arm is refused by :func:`pipeline.codesign.settings.case`)."""
    from casadi_models.arm_files import load_arm

    return has_motors(load_arm(c["arm"]))


# why a case's torque numbers are skipped (the summary's and the FMU summary's wording)
TORQUE_SKIPPED = "no torques: arm {arm} has no dynamics block with motors (kinematics-only arm file {path})"


CONSTRAINTS: dict[str, Callable[[Evaluator, np.ndarray, float], float]] = {
    "min_reachability": lambda ev, p, v: v - ev(p).reachability,
    "torque_feasible": lambda ev, p, v: ev.torques(p)["peak_torque"] - v,
}


def objective(name: str) -> Objective:
    if name not in OBJECTIVES:
        raise ValueError(f"objective {name!r}: allowed {sorted(OBJECTIVES)}")
    return OBJECTIVES[name]
