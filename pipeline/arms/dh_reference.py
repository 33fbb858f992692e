"""An independent numpy DH product, used to check the CasADi kinematics.

Written from the papers' matrices directly (Guo et al. 2023 Eq. 1 for the standard
convention, Peng et al. 2024 Eq. 5 for the modified one), with no code shared with
``casadi_models``.
"""
from __future__ import annotations

import numpy as np

from casadi_models.arm import Arm


def _standard(theta: float, d: float, a: float, alpha: float) -> np.ndarray:
    ct, st, cal, sal = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st * cal, st * sal, a * ct],
                     [st, ct * cal, -ct * sal, a * st],
                     [0.0, sal, cal, d],
                     [0.0, 0.0, 0.0, 1.0]])


def _modified(theta: float, d: float, a: float, alpha: float) -> np.ndarray:
    rx = np.array([[1, 0, 0, 0], [0, np.cos(alpha), -np.sin(alpha), 0],
                   [0, np.sin(alpha), np.cos(alpha), 0], [0, 0, 0, 1.0]])
    tx = np.eye(4); tx[0, 3] = a
    rz = np.array([[np.cos(theta), -np.sin(theta), 0, 0], [np.sin(theta), np.cos(theta), 0, 0],
                   [0, 0, 1, 0], [0, 0, 0, 1.0]])
    tz = np.eye(4); tz[2, 3] = d
    return rx @ tx @ rz @ tz


def dh_product(arm: Arm, q: np.ndarray, p: np.ndarray | None = None) -> np.ndarray:
    """Tool pose (4x4, metres) of ``arm`` at joints ``q`` by a plain matrix product."""
    if arm.convention not in ("standard", "modified"):
        raise ValueError(f"arm {arm.name}: dh_product needs a DH table, got convention {arm.convention!r}")
    p = arm.p0 if p is None else np.asarray(p, dtype=float)
    T = np.eye(4)
    for qi, j in zip(np.asarray(q, dtype=float), arm.joints):
        theta, d = arm.resolve(j.theta, p), arm.resolve(j.d, p)
        a, alpha = arm.resolve(j.a, p), arm.resolve(j.alpha, p)
        if j.type == "R":
            theta += qi
        else:
            d += qi
        link = _standard if arm.convention == "standard" else _modified
        T = T @ link(theta, d, a, alpha)
    tool = np.eye(4); tool[2, 3] = arm.tool_d
    return T @ tool


def apple6_closed_form_position(q: np.ndarray) -> np.ndarray:
    """Tool position in mm of the apple arm by Guo et al. 2023, Eq. 3 (as printed)."""
    t1, t2, t3, t4, t5, _ = np.asarray(q, dtype=float)
    c1, s1, c2, s2, c5, s5 = np.cos(t1), np.sin(t1), np.cos(t2), np.sin(t2), np.cos(t5), np.sin(t5)
    c23, s23 = np.cos(t2 + t3), np.sin(t2 + t3)
    c234, s234 = np.cos(t2 + t3 + t4), np.sin(t2 + t3 + t4)
    px = 90 * c1 * s234 + 110 * s1 + 80 * (c5 * s1 - s5 * c1 * c234) + 425 * c1 * c2 + 390 * c1 * c23
    py = 90 * s1 * s234 - 110 * c1 - 80 * (s5 * s1 * c234 + c1 * c5) + 425 * c2 * s1 + 390 * s1 * c23
    pz = 90 - 90 * c234 + 425 * s2 + 390 * s23 - 80 * s5 * s234
    return np.array([px, py, pz])
