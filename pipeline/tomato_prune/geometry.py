"""Closed-form reduction of the PRRPR arm (Ma et al. 2024, Table 1, modified DH).

With joints q = (d1, theta2, theta3, d4, theta5), the DH product gives (SI units)::

    z5 = z4 = (s3 c2, s3 s2, c3)                       tool axis = telescope axis
    O5 = (0, d1, d2) + d3 (-s2, c2, 0) + a3 x3 + (d4 + d5) z4,   x3 = (c3 c2, c3 s2, -s3)

so the tool point lies on the telescope line, which passes through the telescope base
O4' = O3 + a3 x3 (the paper's O4, Section 3.2: "vector O4D is the Z axis"). For a cut
point D and a slide position d1 the rest is unique (the paper: "only one set of inverse
solutions"): the horizontal part fixes theta2 and the radial reach r, the vertical
part fixes theta3 and d4. The free variable of the posture optimisation is therefore d1
(Eq. 13: theta2 = f(d1), theta3 = f(d1)). The wrist roll theta5 only turns the shear plane.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from casadi_models.arm import Arm

# The structure this reduction assumes: joint types and the twist angles (deg) of Table 1.
TYPES = "PRRPR"
ALPHAS_DEG = (-90.0, 90.0, -90.0, 90.0, 0.0)


@dataclass(frozen=True)
class PrrprGeometry:
    """Constant lengths of the PRRPR arm [m] and its fixed joint limits [rad].

    ``d2`` waist height, ``d3`` shoulder offset, ``a3`` link offset to the telescope,
    ``d5`` wrist-to-shear-point length; limits of theta2, theta3 and theta5.
    """

    d2: float
    d3: float
    a3: float
    d5: float
    theta2: tuple[float, float]
    theta3: tuple[float, float]
    theta5: tuple[float, float]


def prrpr_geometry(arm: Arm) -> PrrprGeometry:
    """Read the constants from the arm file; ValueError if it is not the Table 1 structure."""
    alphas = tuple(round(float(np.degrees(arm.resolve(j.alpha))), 6) for j in arm.joints)
    offsets = [arm.resolve(arm.joints[i].theta) for i in (1, 2, 4)] + [arm.resolve(arm.joints[i].d) for i in (0, 3)]
    if arm.joint_types != TYPES or alphas != ALPHAS_DEG or arm.convention != "modified" or any(offsets):
        raise ValueError(f"arm {arm.name} ({arm.path}): the closed-form posture IK needs the modified-DH PRRPR "
                         f"structure of Ma et al. Table 1 (types {TYPES}, alpha {ALPHAS_DEG} deg, zero joint "
                         f"offsets); got types {arm.joint_types}, alpha {alphas}")
    lo, hi = arm.joint_limits()
    j = arm.joints
    return PrrprGeometry(d2=arm.resolve(j[1].d), d3=arm.resolve(j[2].d), a3=arm.resolve(j[3].a),
                         d5=arm.resolve(j[4].d), theta2=(float(lo[1]), float(hi[1])),
                         theta3=(float(lo[2]), float(hi[2])), theta5=(float(lo[4]), float(hi[4])))


@dataclass(frozen=True)
class Family:
    """The postures reaching cut points D for slide positions d1 (arrays broadcast together).

    ``ok`` is False where D is out of reach or theta2/theta3/d4 >= 0 limits are violated
    (the upper d4 limit is the design's and is applied by the caller).
    """

    theta2: np.ndarray
    theta3: np.ndarray
    d4: np.ndarray
    axis: np.ndarray  # (..., 3) unit tool axis z5
    ok: np.ndarray


def posture_family(g: PrrprGeometry, D: np.ndarray, d1: np.ndarray) -> Family:
    """Joint values reaching cut points ``D`` (..., 3) [m] at slide positions ``d1`` [m].

    ``D[..., 0]`` etc. broadcast against ``d1``; e.g. ``D[:, None, :]`` with ``d1[None, :]``
    gives every (point, slide position) pair.
    """
    x, dy, h = D[..., 0], D[..., 1] - d1, D[..., 2] - g.d2
    r2 = x * x + dy * dy - g.d3 ** 2          # horizontal: (x, dy) = Rz(theta2) (r, d3)
    r = np.sqrt(np.maximum(r2, 0.0))
    theta2 = np.arctan2(dy, x) - np.arctan2(g.d3, r)
    s2 = r * r + h * h - g.a3 ** 2            # vertical plane: (r, h) = Ry(theta3) (a3, s)
    s = np.sqrt(np.maximum(s2, 0.0))
    theta3 = np.arctan2(r, h) - np.arctan2(g.a3, s)
    d4 = s - g.d5
    ok = ((r2 > 0) & (s2 > 0) & (theta2 >= g.theta2[0]) & (theta2 <= g.theta2[1])
          & (theta3 >= g.theta3[0]) & (theta3 <= g.theta3[1]) & (d4 >= 0))
    s3 = np.sin(theta3)
    axis = np.stack([s3 * np.cos(theta2), s3 * np.sin(theta2), np.cos(theta3)], axis=-1)
    return Family(theta2, theta3, d4, axis, ok)


def wrist_roll(g: PrrprGeometry, theta2: np.ndarray, theta3: np.ndarray, l: np.ndarray) -> np.ndarray:
    """theta5 [rad] putting X5 along l x Z5 (Section 2.4), folded into the theta5 range.

    X5 and -X5 give the same shear plane, so a roll outside [0, pi] is turned by pi.
    Where l is parallel to Z5 the plane is undefined and theta5 = 0.
    """
    c2, s2, c3, s3 = np.cos(theta2), np.sin(theta2), np.cos(theta3), np.sin(theta3)
    z = np.stack([s3 * c2, s3 * s2, c3], axis=-1)
    x4 = np.stack([c3 * c2, c3 * s2, -s3], axis=-1)    # x4 = x3
    y4 = np.stack([-s2, c2, np.zeros_like(s2)], axis=-1)  # y4 = z3
    X = np.cross(l, z)
    t5 = np.arctan2(np.sum(X * y4, -1), np.sum(X * x4, -1))
    t5 = np.where(t5 < g.theta5[0], t5 + np.pi, t5)
    t5 = np.where(t5 > g.theta5[1], t5 - np.pi, t5)
    return np.where(np.linalg.norm(X, axis=-1) < 1e-12, 0.0, t5)
