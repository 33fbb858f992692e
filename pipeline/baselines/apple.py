"""apple_pick task (Guo et al. 2023): the study's orchard apples (same canopy and fruit
draws as ``apple_pick``, from the same seed and keys) for a commercial 6R arm beside apple6.

A fruit counts as reachable when, for at least one of the study's candidate approach
directions, both its pick pose and its pre-pick pose (backed off along the approach to
the study's clearance outside the crown) have an IK solution within the joint ranges,
with the roll about the approach axis free (:class:`AxisFreeTarget` about tool z). Every
arm stands at the study's base position (world frame lifted by the base height, no
rotation) and is solved by the same numeric engine.
"""
from __future__ import annotations

import math
from typing import Any, Mapping

import numpy as np

from casadi_models.ik import AxisFreeTarget, IKOptions, solve_ik
from casadi_models.kinematics import Kinematics
from pipeline.toolkit.orchard import (Apple, Canopy, Orchard, approach_directions, back_off, orchard_from_config,
                                    sample_apples, sample_canopy)
from pipeline.toolkit.geometry import frame_from_approach
from pipeline.toolkit.sampling import rng_from

Z_AXIS = (0.0, 0.0, 1.0)


def scene(section: Mapping[str, Any], seed: int, n_extra: int) -> tuple[Orchard, Canopy, list[Apple], list[Apple]]:
    """The study's orchard, canopy and apples (keys of ``apple_pick``), plus ``n_extra`` more
    fruits on the same canopy from the stream ``(seed, "baselines", "apples")``."""
    orchard = orchard_from_config(section["orchard"], section["base_height_m"])
    canopy = sample_canopy(orchard, rng_from(seed, "apple_pick", "canopy"))
    study = sample_apples(orchard, canopy, section["orchard"]["n_apples"], rng_from(seed, "apple_pick", "apples"))
    extra = sample_apples(orchard, canopy, n_extra, rng_from(seed, "baselines", "apples"))
    return orchard, canopy, study, extra


def pick_targets(apples: list[Apple], orchard: Orchard, canopy: Canopy) -> tuple[np.ndarray, np.ndarray]:
    """Pick and pre-pick world poses (A, D, 4, 4) [m] for every apple and approach direction."""
    dirs = approach_directions(orchard)
    R = frame_from_approach(dirs)
    pick = np.repeat(np.eye(4)[None, None], len(apples), axis=0).repeat(len(dirs), axis=1)
    pick[:, :, :3, :3] = R[None]
    pick[:, :, :3, 3] = np.array([a.position for a in apples])[:, None, :]
    pre = np.array([[back_off(T, orchard, canopy) for T in row] for row in pick])
    return pick, pre


def reachable(kin: Kinematics, pick: np.ndarray, pre: np.ndarray, base: np.ndarray, seed: int,
              options: IKOptions) -> dict[str, np.ndarray]:
    """Per apple: reachable flag, first reachable direction index (-1 if none)."""
    A, D = pick.shape[:2]
    T = np.concatenate([pick.reshape(-1, 4, 4), pre.reshape(-1, 4, 4)]).copy()
    T[:, :3, 3] -= base
    res = solve_ik(kin, AxisFreeTarget(T, Z_AXIS, -math.pi, math.pi), seed=seed, options=options)
    ok = (res.success[:A * D] & res.success[A * D:]).reshape(A, D)
    first = np.where(ok.any(axis=1), ok.argmax(axis=1), -1)
    return {"reachable": ok.any(axis=1), "direction": first, "pick_ok": res.success[:A * D].reshape(A, D)}


def arm_row(arm: str, r_study: Mapping[str, np.ndarray], r_extra: Mapping[str, np.ndarray]) -> dict[str, Any]:
    """Reachable share [%] of the study's apples and of all apples (study + extra)."""
    both = np.concatenate([r_study["reachable"], r_extra["reachable"]])
    nominal = np.concatenate([r_study["direction"], r_extra["direction"]]) == 0
    return {"task": "apple_pick", "arm": arm, "design": "as built", "n_targets": int(both.size),
            "n_study_apples": int(r_study["reachable"].size),
            "reachability_study_apples_pct": 100 * float(np.mean(r_study["reachable"])),
            "reachability_pct": 100 * float(np.mean(both)),
            "reachable_nominal_approach_pct": 100 * float(np.mean(nominal))}
