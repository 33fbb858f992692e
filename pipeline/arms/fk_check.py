"""FK spot checks: the CasADi Functions against the independent numpy DH product."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from casadi_models import build_kinematics, load_arm
from pipeline.arms.dh_reference import dh_product
from pipeline.toolkit.sampling import rng_from, sample_joints


def check_fk(arm_file: str | Path, n_random: int, tolerance_m: float, seed: int) -> dict[str, Any]:
    """Compare CasADi FK with :func:`dh_product` at zero and ``n_random`` random postures.

    Random joints are drawn within the limits of the nominal design and the design
    vector is drawn within its bounds, so the design-parameter input is exercised too.
    Returns a JSON-ready dict with the largest pose-entry difference (metres for the
    translation, dimensionless for the rotation).
    """
    arm = load_arm(arm_file)
    kin = build_kinematics(arm)
    rng = rng_from(seed, "fk_check", arm.name)
    Q = np.vstack([np.zeros(arm.n), sample_joints(arm, n_random, rng)])
    lo, hi = arm.design_bounds
    designs = [arm.p0] + ([lo + (hi - lo) * rng.random(lo.size)] if lo.size else [])
    worst = 0.0
    for p in designs:
        T = kin.fk(Q, p)
        ref = np.stack([dh_product(arm, q, p) for q in Q])
        worst = max(worst, float(np.abs(T - ref).max()))
    zero = kin.fk(np.zeros(arm.n))
    return {
        "arm": arm.name,
        "convention": arm.convention,
        "joint_types": arm.joint_types,
        "n_checked": int(Q.shape[0] * len(designs)),
        "max_error": worst,
        "tolerance_m": tolerance_m,
        "passed": bool(worst <= tolerance_m),
        "zero_posture_tool_position_m": zero[:3, 3].round(12).tolist(),
        "design_variables": {v.name: v.value for v in arm.design_variables},
    }

