"""Local and global translational manipulability and isotropy of the Prubot arm section.

Molaei & Ghatrehsamani 2022, Sections 5 and 7. For the 4R arm of Table 2 the translational
Jacobian J'_T (3 x 4, m/rad) comes from the CasADi geometric Jacobian with the design
vector p = (l2, l3) as an input, so one Function serves every candidate design.

Local indices (Eq. 5, 7-9), with lambda_i the eigenvalues of J J^T (m^2):
  w     = sqrt(det(J J^T))                      [m^3]
  Delta = det(J J^T)^(1/3) / (trace(J J^T)/3)   [-], in [0, 1]

Global indices (Eq. 12-14): G[P] = int P |Det J| dq / int |Det J| dq over the joint box.
For the 3 x 4 J'_T, |Det J| is read as sqrt(det(J J^T)) = w, the factor by which the arm
maps joint-space volume to workspace volume (for a square J it is |det J|). Joint 1 turns
the whole arm about the base axis, which rotates J'_T's rows and leaves its singular
values unchanged, so the integrals run over joints 2-4 (joint 1 would only multiply
numerator and denominator by its range).

Eq. 15 is a polynomial of degree 6 in the lengths, which no ratio of Eq. 13-14 with P = w
and |Det J| = w can be (that ratio is of degree 3 and not polynomial). The degree-6
polynomial is Eq. 13's numerator with P = w, int w^2 dq, divided by the joint-box volume:
the joint-box mean of det(J J^T) (``manipulability_form = "paper"``). The Gosselin-Angeles
ratio int w^2 / int w is kept as ``"gosselin"``.

The printed coefficients come from a third globalisation (``"workspace_mean"``, a named
reading, issue 13): Gosselin and Angeles' workspace mean with the volume element of the
square map (q2, q3, q4) -> tool position, dW = |det J_T[:, 2:4]| dq = l2 l3^2 |cos q3|
cos^2 q4 dq. It is length-free after normalisation, so int det(J J^T) dW / int dW keeps
Eq. 15's form, and its a, b are exactly twice the printed ones (all 15 digits, see
``symbolic.py`` and config/paper_notes.yaml).

Why Eq. 15 has the form l2^2 l3^2 (a l2^2 + b l3^2): every column of J'_T is linear in
(l2, l3) and the elbow column is l3 (z3 x v). By Cauchy-Binet det(J J^T) is the sum of the
squared 3 x 3 minors. The minor of joints 1-3 vanishes (rotations about axes through the
shoulder move the tool perpendicular to the shoulder-tool vector p), so every minor holds
the elbow column (a factor l3) and vanishes at l2 = 0 (then all four axes meet at the
elbow): det(J J^T) = l2^2 l3^2 (A(q) l2^2 + C(q) l2 l3 + B(q) l3^2). C(q) is odd in q3 and
q4 (it carries u.v = sin q4 and sin q3 terms), so it integrates to zero over the symmetric
ranges. Every index is homogeneous in the lengths (w of degree 3, det of degree 6, Delta
of degree 0), so the global isotropy depends on l3/l2 only (Eq. 16) and any global index
is l2^k g(l3/l2): tabulating g over the ratio gives every design's value.
"""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from typing import Mapping, Sequence

import casadi as ca
import numpy as np

from casadi_models.kinematics import Kinematics
from pipeline.toolkit.indices import (  # noqa: F401  the shared index code, under the study's name
    _intervals,
    CHUNK,
    Evaluator,
    affine_basis_fn,
    Grid,
    gauss_legendre_grid,
    global_indices,
    gram_fn,
    local_indices,
    monte_carlo_grid,
    monte_carlo_stderr,
    translational_jacobian_fn,
)

log = logging.getLogger("pipeline.vine_prune")


def fit_eq15(ev: Evaluator, grid: Grid, lengths: np.ndarray, key: str = "w2_mean") -> dict:
    """Fit index ``key`` (l2, l3) = l2^2 l3^2 (a l2^2 + c l2 l3 + b l3^2) on the grid lengths x lengths [m].

    Returns a, b, c, the largest relative residual and the evaluated points. The free
    cross coefficient c tests the structural claim that it vanishes.
    """
    rows, y, pts = [], [], []
    for l2 in lengths:
        for l3 in lengths:
            v = global_indices(ev, grid, (l2, l3))[key]
            rows.append([l2**4 * l3**2, l2**2 * l3**4, l2**3 * l3**3]); y.append(v); pts.append((l2, l3, v))
    X, y = np.array(rows), np.array(y)
    coef, *_ = np.linalg.lstsq(X, y, rcond=None)
    rel = np.abs(X @ coef - y) / np.abs(y)
    return {"a": float(coef[0]), "b": float(coef[1]), "c_cross": float(coef[2]),
            "max_rel_residual": float(rel.max()), "points": [list(map(float, t)) for t in pts]}


def ratio_table(ev: Evaluator, grid: Grid, ratios: np.ndarray) -> dict[str, np.ndarray]:
    """Global indices at l2 = 1 m, l3 = r [m] for each ratio r: the g(r) of G = l2^k g(l3/l2)."""
    cols: dict[str, list[float]] = {}
    for i, r in enumerate(ratios):
        for k, v in global_indices(ev, grid, (1.0, float(r))).items():
            cols.setdefault(k, []).append(v)
        if i % max(1, len(ratios) // 10) == 0:
            log.info("ratio table: %d/%d (l3/l2 = %.3f)", i + 1, len(ratios), r)
    return {"ratio": np.asarray(ratios, dtype=float), **{k: np.array(v) for k, v in cols.items()}}


DEGREE = {"w2_mean": 6, "w_gosselin": 3, "w_mean": 3, "iso_volume": 0, "iso_uniform": 0, "B": 3,
          "w2_workspace": 6, "iso_workspace": 0, "V_workspace": 3}


@dataclass(frozen=True)
class Surrogate:
    """Any global index at any design from its ratio table and homogeneity degree.

    G(l2, l3) = l2^k g(l3 / l2), g interpolated by a cubic spline in log(l3/l2). Exact for
    the structure derived above; ``check`` measures the interpolation error.
    """

    table: Mapping[str, np.ndarray]

    def __call__(self, name: str, l2: np.ndarray, l3: np.ndarray) -> np.ndarray:
        from scipy.interpolate import CubicSpline

        l2, l3 = np.asarray(l2, dtype=float), np.asarray(l3, dtype=float)
        r = l3 / l2
        lr = np.log(self.table["ratio"])
        if np.any(np.log(r) < lr[0] - 1e-12) or np.any(np.log(r) > lr[-1] + 1e-12):
            raise ValueError(f"Surrogate: l3/l2 outside the tabulated range [{math.exp(lr[0]):.4g}, "
                             f"{math.exp(lr[-1]):.4g}]")
        g = CubicSpline(lr, self.table[name])(np.log(r))
        return l2 ** DEGREE[name] * g


def eq15(a: float, b: float, l2: np.ndarray, l3: np.ndarray) -> np.ndarray:
    """w'_T,Global = l2^2 l3^2 (a l2^2 + b l3^2) [m^6] (Eq. 15 with fitted or printed a, b)."""
    return l2**2 * l3**2 * (a * l2**2 + b * l3**2)


def exact_a(lower_q2: float, upper_q2: float, lower_q4: float, upper_q4: float) -> float:
    """Closed form of a: the l2^6-type term is sin^2 q2 cos^2 q4, so a = mean(sin^2 q2) mean(cos^2 q4).

    Ranges in rad. (The squared (z0 x z1).u factor gives sin^2 q2; the elbow column's
    component along p gives cos^2 q4; see the module docstring.)
    """
    def mean_sin2(lo, hi):
        return 0.5 - (math.sin(2 * hi) - math.sin(2 * lo)) / (4 * (hi - lo))
    return mean_sin2(lower_q2, upper_q2) * (1.0 - mean_sin2(lower_q4, upper_q4))


def _integral(f, lo: float, hi: float, kinks: Sequence[float] = (), nodes: int = 48) -> float:
    """int_lo^hi f(x) dx by Gauss-Legendre on the pieces between ``kinks`` (exact to round-off
    for the trigonometric polynomials of degree < 2 nodes used here)."""
    x, w = np.polynomial.legendre.leggauss(nodes)
    total = 0.0
    for a, b in _intervals(lo, hi, kinks):
        total += float((b - a) / 2 * w @ f((b - a) / 2 * x + (a + b) / 2))
    return total


def eq15_closed_form(lower: np.ndarray, upper: np.ndarray) -> dict[str, dict[str, float]]:
    """Eq. 15's a and b in closed form for Table 2's joint box (ranges of joints 2-4 in rad).

    With c_i = cos q_i, s_i = sin q_i of Table 2's joints (q4 = 0 at the 90-deg elbow):
    det(J J^T) = l2^4 l3^2 s2^2 c4^2 + 2 l2^3 l3^3 c4^2 s2 (c2 c3 c4 - s2 s4)
                 + l2^2 l3^4 c4^2 (s2^2 + 2 c2^2 c3^2 c4^2 - 2 c2 c3 c4 s2 s4),
    det dp/d(q2, q3, q4) = -l2 l3^2 c3 c4^2 (sympy derivation in config/paper_notes.yaml).
    The odd terms vanish over ranges symmetric about 0. With <f> the mean over a range and
    [f] its integral:
      joint-box mean ("paper"):  a = <s2^2><c4^2>,  b = a + 2 <c2^2><c3^2><c4^4>;
      workspace mean (dW = |det dp/dq| dq):  a = <s2^2>[c4^4]/[c4^2],
                                             b = a + 2 <c2^2> [|c3|^3]/[|c3|] [c4^6]/[c4^2].
    """
    (l2, l3, l4), (h2, h3, h4) = lower[1:4], upper[1:4]
    k3 = (-math.pi / 2, math.pi / 2)

    def mean(f, lo, hi, kinks=()):
        return _integral(f, lo, hi, kinks) / (hi - lo)

    s2 = mean(lambda x: np.sin(x) ** 2, l2, h2)
    c2 = 1.0 - s2
    c3 = mean(lambda x: np.cos(x) ** 2, l3, h3)
    i4 = {k: _integral(lambda x, k=k: np.cos(x) ** k, l4, h4) for k in (2, 4, 6)}
    a_box = s2 * i4[2] / (h4 - l4)
    b_box = a_box + 2 * c2 * c3 * i4[4] / (h4 - l4)
    r3 = _integral(lambda x: np.abs(np.cos(x)) ** 3, l3, h3, k3) / _integral(lambda x: np.abs(np.cos(x)), l3, h3, k3)
    a_ws = s2 * i4[4] / i4[2]
    b_ws = a_ws + 2 * c2 * r3 * i4[6] / i4[2]
    return {"paper": {"a": a_box, "b": b_box}, "workspace_mean": {"a": a_ws, "b": b_ws}}
