"""Picking task planning (Guo et al. 2023, Fig. 7-9): via points and quintic sequences.

The first fruit runs H0 -> Pr0 -> P0; each later fruit i runs
P(i-1) -> Pr(i-1) -> H(i) -> Pr(i) -> P(i). Every segment is a joint-space quintic as
MATLAB's ``jtraj`` makes it (zero velocity and acceleration at both ends). IK at each
via point takes the admissible closed-form branch nearest the previous posture.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from casadi_models.arm import Arm
from casadi_models.kinematics import Kinematics
from pipeline.toolkit.motion import Motion, Waypoint

from .analytic_ik import admissible, analytic_ik, nearest_branch
from .orchard import (Apple, Canopy, Orchard, approach_directions, back_off, pick_pose, pre_pick_pose,
                      safe_poses)


class UnreachableViaPoint(ValueError):
    """A via point without an IK branch inside the joint ranges; names the point."""


@dataclass(frozen=True)
class ViaPoint:
    """A named via point: world pose (4, 4), joint vector [rad], IK branch index."""

    label: str
    T: np.ndarray
    q: np.ndarray
    branch: int


@dataclass
class Plan:
    """Via points of one sequence and the fruit skipped."""

    via: list[ViaPoint] = field(default_factory=list)
    skipped: list[dict] = field(default_factory=list)

    @property
    def Q(self) -> np.ndarray:
        return np.stack([v.q for v in self.via])

    def motion(self, name: str, description: str, T) -> Motion:
        """The toolkit motion through the via points, ``T`` s per segment (or one each);
        pick poses P_i (not pre-picks Pr_i) are its events."""
        if len(self.via) < 2:
            raise ValueError(f"{name}: the plan has fewer than two via points (no fruit reachable)")
        wps = [Waypoint(v.label, v.q, event=v.label.startswith("P") and not v.label.startswith("Pr"),
                        info={"branch": v.branch, "position_world_m": np.round(v.T[:3, 3], 12).tolist()})
               for v in self.via]
        return Motion(name, description, tuple(wps), T)


def solve_via(arm: Arm, label: str, T_world: np.ndarray, base: np.ndarray, q_prev: np.ndarray) -> ViaPoint:
    """IK of one world pose (roll about the approach free), nearest ``q_prev``.

    Raises :class:`UnreachableViaPoint` naming the via point.
    """
    Tb = T_world.copy()
    Tb[:3, 3] = T_world[:3, 3] - base
    try:
        q, b = nearest_branch(arm, Tb, q_prev, roll_free=True)
    except ValueError as exc:
        p = np.round(T_world[:3, 3], 3).tolist()
        raise UnreachableViaPoint(f"via point {label} at {p} m (world): {exc}") from None
    return ViaPoint(label, T_world, q, b)


def safe_via(arm: Arm, label: str, candidates: np.ndarray, base: np.ndarray, q_prev: np.ndarray) -> ViaPoint:
    """The first candidate world pose (K, 4, 4) with an admissible IK branch, nearest ``q_prev``."""
    Tb = candidates.copy()
    Tb[:, :3, 3] -= base
    Q, _ = analytic_ik(arm, Tb)
    _, ok = admissible(arm, Q, free_joints=(5,))
    hit = np.flatnonzero(ok.any(axis=1))
    if hit.size == 0:
        p = np.round(candidates[0, :3, 3], 3).tolist()
        raise UnreachableViaPoint(f"via point {label} near {p} m (world): no reachable safe point within "
                                  f"the candidate square")
    return solve_via(arm, label, candidates[hit[0]], base, q_prev)


def home(kin: Kinematics, base: np.ndarray) -> ViaPoint:
    """H0: the zero posture (Guo et al. 2023: the arm starts at zero, its tool at H)."""
    T = kin.fk(np.zeros(kin.n))
    T[:3, 3] += base
    return ViaPoint("H0", T, np.zeros(kin.n), -1)


def fruit_via_points(arm: Arm, apple: Apple, i: int, prev: ViaPoint, orchard: Orchard, canopy: Canopy,
                     directions: np.ndarray) -> list[ViaPoint]:
    """Via points that bring the arm from ``prev`` (the last pick P(i-1), or H0) to fruit ``i``.

    The approach is the first of ``directions`` (nearest the nominal first) for which
    every via point has an admissible IK branch and Pr and P share their branch; failing
    that, the one with the smallest joint motion Pr -> P; raises :class:`UnreachableViaPoint`.
    """
    base = orchard.base_offset
    head, q_prev = [], prev.q
    if prev.label != "H0":
        pr_prev = back_off(prev.T, orchard, canopy)
        head.append(solve_via(arm, f"Pr{prev.label[1:]}", pr_prev, base, q_prev))
        q_prev = head[-1].q
    found = []
    for a in directions:
        target = replace(apple, approach=a)
        Pr = pre_pick_pose(target, orchard, canopy)
        try:
            tail = []
            if head:
                tail.append(safe_via(arm, f"H{i}", safe_poses(head[0].T, Pr, orchard, canopy), base, q_prev))
            tail.append(solve_via(arm, f"Pr{i}", Pr, base, tail[-1].q if tail else q_prev))
            tail.append(solve_via(arm, f"P{i}", pick_pose(target), base, tail[-1].q))
        except UnreachableViaPoint as exc:
            found.append(exc)
            continue
        # Pr -> P should be a short approach: prefer a direction that keeps the IK branch.
        if tail[-1].branch == tail[-2].branch:
            return head + tail
        found.append(head + tail)
    plans = [f for f in found if isinstance(f, list)]
    if plans:
        return min(plans, key=lambda f: float(np.linalg.norm(f[-1].q - f[-2].q)))
    raise UnreachableViaPoint(f"apple {i}: none of the {len(directions)} approach directions works "
                              f"(last: {found[-1]})")


def plan_picks(arm: Arm, kin: Kinematics, apples: list[Apple], orchard: Orchard, canopy: Canopy,
               skip_unreachable: bool = False) -> Plan:
    """Plan the sequence over ``apples`` in the given order.

    With ``skip_unreachable`` a fruit whose via points have no admissible IK branch is
    recorded in ``Plan.skipped`` (index, reason) and the sequence goes on without it;
    otherwise :class:`UnreachableViaPoint` is raised.
    """
    plan = Plan(via=[home(kin, orchard.base_offset)])
    directions = approach_directions(orchard)
    for i, apple in enumerate(apples):
        try:
            new = fruit_via_points(arm, apple, i, plan.via[-1], orchard, canopy, directions)
        except UnreachableViaPoint as exc:
            if not skip_unreachable:
                raise
            plan.skipped.append({"apple": i, "position_m": np.round(apple.position, 4).tolist(), "reason": str(exc)})
            continue
        plan.via.extend(new)
    return plan


def order_greedy(apples: list[Apple], start: np.ndarray) -> list[int]:
    """Visiting order: always the nearest remaining fruit (task space, m) from ``start``."""
    left, order, here = list(range(len(apples))), [], np.asarray(start, dtype=float)
    while left:
        d = [np.linalg.norm(apples[k].position - here) for k in left]
        k = left.pop(int(np.argmin(d)))
        order.append(k)
        here = apples[k].position
    return order
