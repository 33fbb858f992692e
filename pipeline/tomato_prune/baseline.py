"""The paper's posture-IK solver (Ma et al. 2024, Section 3.4), one form at a time, as a baseline.

Penalty function method: the constrained problem max alpha(d1, theta2, theta3) with
theta2 = f(d1), theta3 = f(d1) and the joint limits becomes the unconstrained
f = -beta + mu * (violations^2), beta the line angle [rad] between the branch and the
tool axis Z = (D - O4') / |D - O4'| (Section 3.2). Then (1) the advance-retreat
("boundary phase") method brackets a minimum along d1, (2) golden section shrinks the
bracket, (3) Powell's conjugate-direction method (scipy) starts from the bracket's
middle, (4) Powell also starts from the initial values and the better result is kept.
The slide position found is substituted into the closed form (Eq. 8/10) for the joints.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.optimize import minimize

from .geometry import PrrprGeometry, posture_family


def _penalised(x: np.ndarray, g: PrrprGeometry, D: np.ndarray, l: np.ndarray, d1max: float, d4max: float,
               mu: float) -> float:
    """f = -beta + mu * sum(violations^2) at x = (d1, theta2, theta3) [m, rad].

    Scalar arithmetic (``math``): Powell calls this millions of times, and NumPy's per-call
    overhead on 3-vectors was 3-4 times the arithmetic (tests/test_tomato_prune.py checks it
    against the vector form to round-off).
    """
    d1, t2, t3 = float(x[0]), float(x[1]), float(x[2])
    c2, s2, c3, s3 = math.cos(t2), math.sin(t2), math.cos(t3), math.sin(t3)
    v0 = D[0] - (g.d3 * -s2 + g.a3 * (c3 * c2))                       # v = D - O4'
    v1 = D[1] - ((d1 + g.d3 * c2) + g.a3 * (c3 * s2))
    v2 = D[2] - (g.d2 + g.a3 * -s3)
    dist = math.sqrt(v0 * v0 + v1 * v1 + v2 * v2)
    Z0, Z1, Z2 = v0 / dist, v1 / dist, v2 / dist
    beta = math.pi / 2 - math.acos(min(1.0, abs(Z0 * l[0] + Z1 * l[1] + Z2 * l[2])))
    e0, e1, e2 = s3 * c2 - Z0, s3 * s2 - Z1, c3 - Z2                   # z4 - Z
    d4 = dist - g.d5
    viol = (e0 * e0 + e1 * e1 + e2 * e2, max(0.0, -d1), max(0.0, d1 - d1max), max(0.0, g.theta2[0] - t2),
            max(0.0, t2 - g.theta2[1]), max(0.0, g.theta3[0] - t3), max(0.0, t3 - g.theta3[1]),
            max(0.0, -d4), max(0.0, d4 - d4max))
    return -beta + mu * sum(v * v for v in viol)


def penalised_vector(x, g: PrrprGeometry, D, l, d1max: float, d4max: float, mu: float) -> float:
    """The same penalty written with NumPy 3-vectors (the form before the scalar one): kept as the
    reference the tests check :func:`_penalised` against and ``benchmarks/hot_spots.py`` times."""
    d1, t2, t3 = x
    c2, s2, c3, s3 = np.cos(t2), np.sin(t2), np.cos(t3), np.sin(t3)
    o4 = np.array([0.0, d1, g.d2]) + g.d3 * np.array([-s2, c2, 0.0]) + g.a3 * np.array([c3 * c2, c3 * s2, -s3])
    v = np.asarray(D) - o4
    dist = np.linalg.norm(v)
    Z = v / dist
    beta = np.pi / 2 - np.arccos(min(1.0, abs(float(Z @ np.asarray(l)))))
    z4 = np.array([s3 * c2, s3 * s2, c3])
    d4 = dist - g.d5
    viol = [np.sum((z4 - Z) ** 2), max(0.0, -d1), max(0.0, d1 - d1max), max(0.0, g.theta2[0] - t2),
            max(0.0, t2 - g.theta2[1]), max(0.0, g.theta3[0] - t3), max(0.0, t3 - g.theta3[1]),
            max(0.0, -d4), max(0.0, d4 - d4max)]
    return -beta + mu * float(np.sum(np.square(viol)))


def _on_family(d1: float, g: PrrprGeometry, D: np.ndarray) -> np.ndarray:
    f = posture_family(g, D, np.asarray(d1))
    return np.array([d1, float(f.theta2), float(f.theta3)])


def _bracket(phi, x0: float, h: float, lo: float, hi: float, grow: float = 2.0, n_max: int = 60) -> tuple[float, float]:
    """Advance-retreat bracketing of a minimum of phi on [lo, hi]."""
    a, fa = x0, phi(x0)
    b = min(hi, a + h)
    if phi(b) > fa:
        h, b = -h, max(lo, a - h)
    fb = phi(b)
    for _ in range(n_max):
        c = float(np.clip(b + grow * (b - a), lo, hi))
        fc = phi(c)
        if fc >= fb or c in (lo, hi):
            return (min(a, c), max(a, c))
        a, b, fb = b, c, fc
    return (min(a, b), max(a, b))


def _golden(phi, a: float, b: float, tol: float) -> tuple[float, float]:
    r = (np.sqrt(5.0) - 1.0) / 2.0
    x1, x2 = b - r * (b - a), a + r * (b - a)
    f1, f2 = phi(x1), phi(x2)
    while b - a > tol:
        if f1 <= f2:
            b, x2, f2 = x2, x1, f1
            x1 = b - r * (b - a)
            f1 = phi(x1)
        else:
            a, x1, f1 = x1, x2, f2
            x2 = a + r * (b - a)
            f2 = phi(x2)
    return a, b


def paper_posture(g: PrrprGeometry, D: np.ndarray, l: np.ndarray, d1max: float, d4max: float,
                  mu: float = 1e3, tol: float = 1e-4) -> float:
    """Slide position d1 [m] chosen by the paper's method for one form (D [m], unit l)."""
    Dt, lt = tuple(map(float, D)), tuple(map(float, l))   # Python floats: scalar arithmetic without NumPy

    def f(x):
        return _penalised(x, g, Dt, lt, d1max, d4max, mu)

    def phi(d1):
        return f(_on_family(d1, g, D))

    x0 = np.array([d1max / 2, 0.0, np.pi / 4])  # initial values: mid slide, waist 0, shoulder 45 deg
    a, b = _bracket(phi, x0[0], 0.05 * d1max, 0.0, d1max)
    a, b = _golden(phi, a, b, tol)
    starts = [_on_family(0.5 * (a + b), g, D), x0]
    runs = [minimize(f, s, method="Powell", options={"xtol": tol, "ftol": 1e-10}) for s in starts]
    best = min(runs, key=lambda r: r.fun)
    return float(np.clip(best.x[0], 0.0, d1max))
