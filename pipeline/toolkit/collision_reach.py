"""Collision-free reach: a target counts as reached without collision only with a posture whose
bodies clear every obstacle of the task by its margin (and each other, non-adjacent bodies).

After the kinematic reach of a design (:func:`pipeline.toolkit.tasks.evaluate_task_many`), the
postures of its reached targets are checked in one call of the generated C
(:class:`pipeline.toolkit.collision.BatchClearance`, the task's obstacles and each target's
own stem as a per-posture capsule). A reached target whose posture collides gets further
postures: ``tries`` rounds of one seeded random start each (turned about the arm's base axis
towards the target, :func:`pipeline.toolkit.reach.align_to_targets`), solved without restarts
in the target's own search; a new solution counts when it reaches the target (within its
acceptable bound) and is free. The kinematic outcome (phi, q, the reached share) is left as
it was; the Reach gets each target's clearance [m] (the best posture found; NaN if not
reached) and that posture (``q_free``).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from casadi_models.ik import IKOptions
from casadi_models.kinematics import Kinematics

from .collision import BatchClearance, RobotModel, Scene, arm_robot_model, closest
from .reach import DesignRun, Reach, align_to_targets
from .tasks import SampledTask, evaluate_task_many, sampled_stems


@dataclass
class CollisionCheck:
    """The collision model of a case: the arm's capsules at the task's base pose, the task's
    fixed obstacles, each target's own stem (N, 9) or None, further postures per colliding
    target (``tries``), and the compiled batch check."""

    robot: RobotModel
    scene: Scene
    stems: np.ndarray | None
    tries: int
    batch: BatchClearance
    own_name: str = "stem"

    def clearance(self, Q: np.ndarray, p, rows: np.ndarray) -> np.ndarray:
        """Smallest clearance [m] (environment and self) of postures Q (k, n) of targets ``rows`` (k,)."""
        env, own = self.batch(Q, p, None if self.stems is None else self.stems[rows])
        return np.minimum(env, own)

    def detail(self, Q: np.ndarray, p, rows: np.ndarray) -> dict:
        """:func:`pipeline.toolkit.collision.closest` of postures Q of targets ``rows``."""
        G = None if self.stems is None else self.stems[rows]
        return closest(self.robot, self.scene, Q, p, bool(self.robot.self_pairs), G, self.own_name)


def collision_check(kin: Kinematics, st: SampledTask, tries: int) -> CollisionCheck:
    """The check of the sampled task ``st`` for the arm of ``kin`` (arm file collision block)."""
    task = st.task
    robot = arm_robot_model(kin, task.base_pose)
    scene = task.scene()
    stems = sampled_stems(st)
    name = task.model_stems[0]["name"] if task.model_stems else "stem"
    return CollisionCheck(robot, scene, stems, int(tries), BatchClearance(robot, scene), name)


def collision_free_many(check: CollisionCheck, kin: Kinematics, st: SampledTask, reaches: Sequence[Reach],
                        P: Sequence[np.ndarray], seed: int, options: IKOptions) -> list[Reach]:
    """Each design's Reach (designs ``P``) with the clearance of its reached targets and further
    postures for the colliding ones (module docstring)."""
    return [_one(check, kin, st, r, np.asarray(p, float), seed, options) for r, p in zip(reaches, P)]


def _one(check: CollisionCheck, kin: Kinematics, st: SampledTask, r: Reach, p: np.ndarray, seed: int,
         options: IKOptions) -> Reach:
    N = len(st.T)
    clear = np.full(N, np.nan)
    q_free = np.where(r.reachable[:, None], r.q, np.nan)
    rows = np.flatnonzero(r.reachable)
    if rows.size:
        clear[rows] = check.clearance(r.q[rows], p, rows)
    lo, hi = kin.arm.joint_limits(p)
    once = dataclasses.replace(options, restarts=0)
    for k in range(check.tries):
        todo = np.flatnonzero(r.reachable & (clear < 0))
        if todo.size == 0:
            break
        rng = np.random.default_rng([seed, 0xC0111DE, k])
        q0 = align_to_targets(kin, p, rng.uniform(lo, hi, (todo.size, kin.n)), st.T[todo, :3, 3])
        extra = st.extra.iloc[todo].reset_index(drop=True) if len(st.extra) == N else st.extra
        sub = SampledTask(st.T[todo], st.set_index[todo], st.task, extra)
        s = int(np.random.SeedSequence([seed, 0xC0111DE, k]).generate_state(1, np.uint64)[0] & (2**63 - 1))
        rr = evaluate_task_many(kin, sub, [DesignRun(p, None, q0, None, None, None)], s, once)[0]
        got = np.flatnonzero(rr.reachable)
        if got.size == 0:
            continue
        c = check.clearance(rr.q[got], p, todo[got])
        better = c > clear[todo[got]]
        ids = todo[got[better]]
        clear[ids], q_free[ids] = c[better], rr.q[got[better]]
    return dataclasses.replace(r, clearance=clear, q_free=q_free)


def collision_report(check: CollisionCheck, r: Reach, p: np.ndarray) -> dict:
    """Both shares, the smallest clearance over the reached targets' best postures [m], and per
    obstacle (or ``self:<body>``) how many reached targets it keeps from being collision-free."""
    rows = np.flatnonzero(r.reachable)
    out = {"reachability": r.reachability, "collision_free_reachability": r.collision_free_reachability,
           "reached": int(rows.size), "collision_free": int(r.collision_free.sum()),
           "min_clearance_m": float(np.nanmin(r.clearance[rows])) if rows.size else None, "blocked_by": {}}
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
