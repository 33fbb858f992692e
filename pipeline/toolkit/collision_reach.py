"""Collision-free reach: a target counts as reached without collision only with a posture whose
bodies clear every obstacle of the task by its margin (and each other, non-adjacent bodies).

After the kinematic reach of a design (:func:`pipeline.toolkit.tasks.evaluate_task_many`), the
postures of its reached targets are checked in one call of the generated C
(:class:`pipeline.toolkit.collision.BatchClearance`, the task's obstacles and each target's
own stem as a per-posture capsule). A reached target whose posture collides gets further
postures: ``tries`` rounds of one seeded random start each (turned about the arm's base axis
towards the target, :func:`pipeline.toolkit.reach.align_to_targets`), solved without restarts
for the target within its acceptable bound (:func:`pipeline.toolkit.tasks.acceptable_target`);
the posture with the largest clearance is kept, and a target counts as collision-free once it
is >= 0. The kinematic outcome (phi, q, the reached share) is left as
it was; the Reach gets each target's clearance [m] (the best posture found; NaN if not
reached) and that posture (``q_free``).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from casadi_models.ik import IKOptions
from casadi_models.kinematics import Kinematics

from .collision import (BatchClearance, BatchSelfPairs, RobotModel, Scene, at_design, closest, self_pair_candidates,
                        structural_pairs_many)
from .reach import Reach, align_to_targets, solve_parts
from .tasks import SampledTask, acceptable_target, sampled_stems


@dataclass
class CollisionCheck:
    """The collision model of a case: the arm's capsules at the task's base pose with every
    candidate self pair, the task's fixed obstacles, each target's own stem (N, 9) or None,
    further postures per colliding target (``tries``), the compiled batch checks, and per
    design which self pairs are structural there (:func:`pipeline.toolkit.collision.
    structural_pairs_many`, computed once per design: :meth:`prepare`)."""

    robot: RobotModel
    scene: Scene
    stems: np.ndarray | None
    tries: int
    batch: BatchClearance
    own_name: str = "stem"
    pairs_batch: BatchSelfPairs | None = None
    _designs: dict = field(default_factory=dict, repr=False)

    @staticmethod
    def _key(p) -> bytes:
        return b"" if p is None else np.asarray(p, float).tobytes()

    def prepare(self, P: Sequence) -> None:
        """Decide the checked self pairs of every design of ``P`` not seen yet, in one compiled call."""
        new = {self._key(p): p for p in P if self._key(p) not in self._designs}
        if not new:
            return
        if self.robot.self_pairs and self.pairs_batch is None:
            self.pairs_batch = BatchSelfPairs(self.robot)
        for k, (mask, why) in zip(new, structural_pairs_many(self.robot, list(new.values()), self.pairs_batch)):
            self._designs[k] = (mask, at_design(self.robot, mask, why))

    def robot_at(self, p) -> RobotModel:
        """The capsule model at design ``p``: the self pairs checked there (``ignored``: the others)."""
        self.prepare([p])
        return self._designs[self._key(p)][1]

    def clearance(self, Q: np.ndarray, p, rows: np.ndarray) -> np.ndarray:
        """Smallest clearance [m] (environment and self) of postures Q (k, n) of targets ``rows`` (k,)."""
        self.prepare([p])
        env, own = self.batch(Q, p, None if self.stems is None else self.stems[rows], self._designs[self._key(p)][0])
        return np.minimum(env, own)

    def detail(self, Q: np.ndarray, p, rows: np.ndarray) -> dict:
        """:func:`pipeline.toolkit.collision.closest` of postures Q of targets ``rows``."""
        G = None if self.stems is None else self.stems[rows]
        robot = self.robot_at(p)
        return closest(robot, self.scene, Q, p, bool(robot.self_pairs), G, self.own_name)


def collision_check(kin: Kinematics, st: SampledTask, tries: int) -> CollisionCheck:
    """The check of the sampled task ``st`` for the arm of ``kin`` (arm file collision block)."""
    task = st.task
    robot = self_pair_candidates(kin, task.base_pose)
    scene = task.scene()
    stems = sampled_stems(st)
    name = task.model_stems[0]["name"] if task.model_stems else "stem"
    return CollisionCheck(robot, scene, stems, int(tries), BatchClearance(robot, scene), name)


def collision_free_many(check: CollisionCheck, kin: Kinematics, st: SampledTask, reaches: Sequence[Reach],
                        P: Sequence[np.ndarray], seed: int, options: IKOptions) -> list[Reach]:
    """Each design's Reach (designs ``P``) with the clearance of its reached targets and further
    postures for the colliding ones (module docstring). Each round is one engine call per
    target set for all designs together (:func:`pipeline.toolkit.reach.solve_parts`)."""
    N, D = len(st.T), len(reaches)
    P = [np.asarray(p, float) for p in P]
    check.prepare(P)
    clear = [np.full(N, np.nan) for _ in range(D)]
    q_free = [np.where(r.reachable[:, None], r.q, np.nan) for r in reaches]
    for d, r in enumerate(reaches):
        rows = np.flatnonzero(r.reachable)
        if rows.size:
            clear[d][rows] = check.clearance(r.q[rows], P[d], rows)
    once = dataclasses.replace(options, restarts=0)
    limits = [kin.arm.joint_limits(p) for p in P]
    for k in range(check.tries):
        todo = [np.flatnonzero(r.reachable & (clear[d] < 0)) for d, r in enumerate(reaches)]
        if not any(t.size for t in todo):
            break
        rng = np.random.default_rng([seed, 0xC0111DE, k])
        starts = [align_to_targets(kin, P[d], rng.uniform(*limits[d], (t.size, kin.n)), st.T[t, :3, 3])
                  for d, t in enumerate(todo)]
        s_k = int(np.random.SeedSequence([seed, 0xC0111DE, k]).generate_state(1, np.uint64)[0] & (2**63 - 1))
        for i, s in enumerate(st.task.sets):
            parts, q0s, who = [], [], []
            for d, t in enumerate(todo):
                m = st.set_index[t] == i
                if m.any():
                    parts.append((P[d], t[m])), q0s.append(starts[d][m]), who.append(d)
            if not parts:
                continue
            results = solve_parts(kin, lambda rows, s=s: acceptable_target(s, st.T[rows]), parts, q0s,
                                  [s_k] * len(parts), once)
            for d, (_, rows), res in zip(who, parts, results):
                got = rows[res.success]
                if got.size == 0:
                    continue
                c = check.clearance(res.q[res.success], P[d], got)
                better = c > clear[d][got]
                clear[d][got[better]], q_free[d][got[better]] = c[better], res.q[res.success][better]
    return [dataclasses.replace(r, clearance=clear[d], q_free=q_free[d]) for d, r in enumerate(reaches)]


def collision_report(check: CollisionCheck, r: Reach, p: np.ndarray) -> dict:
    """Both shares, the smallest clearance over the reached targets' best postures [m], and per
    obstacle (or ``self:<body>``) how many reached targets it keeps from being collision-free."""
    rows = np.flatnonzero(r.reachable)
    out = {"reachability": r.reachability, "collision_free_reachability": r.collision_free_reachability,
           "reached": int(rows.size), "collision_free": int(r.collision_free.sum()),
           "min_clearance_m": float(np.nanmin(r.clearance[rows])) if rows.size else None, "blocked_by": {},
           "self_pairs_checked": len(check.robot_at(p).self_pairs),
           "self_pairs_ignored": [f"{a}-{b}: {why}" for a, b, why in check.robot_at(p).ignored]}
    bad = rows[r.clearance[rows] < 0]
    if bad.size:
        d = check.detail(r.q_free[bad], p, bad)
        for o in d["obstacle"]:
            out["blocked_by"][str(o)] = out["blocked_by"].get(str(o), 0) + 1
    return out


def min_clearance(r: Reach) -> float:
    """Smallest clearance [m] over the reached targets' best postures (0 when none is reached)."""
    if r.clearance is None:
        raise ValueError("min_clearance needs the collision check (codesign reach.collision.check: true)")
    rows = np.flatnonzero(r.reachable)
    return float(np.nanmin(r.clearance[rows])) if rows.size else 0.0
