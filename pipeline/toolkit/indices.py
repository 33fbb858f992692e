"""Local and global translational manipulability and isotropy of an arm (or an arm section),
shared by vine_prune (Molaei & Ghatrehsamani 2022, Sections 5 and 7: Prubot's arm section),
baselines and the co-design objectives.

The translational Jacobian J_T (3 x n, m/rad) comes from the CasADi geometric Jacobian with
the design vector p as an input, so one Function serves every candidate design.
Local indices (Eq. 5, 7-9), with lambda_i the eigenvalues of J J^T (m^2):
  w     = sqrt(det(J J^T))                      [m^3]
  Delta = det(J J^T)^(1/3) / (trace(J J^T)/3)   [-], in [0, 1]
Global indices (Eq. 12-14): joint-box integrals over a Gauss-Legendre or Monte Carlo grid of
the chosen joints; the readings of them are explained in :mod:`pipeline.vine_prune.indices`.
"""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from typing import Mapping, Sequence

import casadi as ca
import numpy as np

from casadi_models.kinematics import Kinematics

log = logging.getLogger("pipeline.toolkit.indices")
CHUNK = 65536  # configurations per mapped CasADi call


def translational_jacobian_fn(kin: Kinematics) -> ca.Function:
    """CasADi Function (q, p) -> J_T, the 3 x n translational rows of the geometric Jacobian [m/rad]."""
    J = kin.jac_fn(kin.q, kin.p)
    return ca.Function(f"{kin.arm.name}_JT", [kin.q, kin.p], [J[:3, :]], ["q", "p"], ["JT"])


def gram_fn(kin: Kinematics, joints: Sequence[int] = (1, 2, 3)) -> ca.Function:
    """CasADi Function (q, p) -> [det(J J^T) (m^6), trace(J J^T) (m^2), det J_T[:, joints] (m^3)].

    The last entry is the Jacobian determinant of the map from the integrated ``joints``
    (0-based, three of them) to the tool position: Gosselin and Angeles' volume element,
    dW = |det J_joints| dq over the joints, the others held.
    """
    JT = translational_jacobian_fn(kin)(kin.q, kin.p)
    M = ca.mtimes(JT, JT.T)
    vol = ca.det(JT[:, list(joints)]) if len(joints) == 3 else ca.SX(0)
    return ca.Function(f"{kin.arm.name}_gram", [kin.q, kin.p], [ca.vertcat(ca.det(M), ca.trace(M), vol)],
                       ["q", "p"], ["det_trace_vol"])


def affine_basis_fn(kin: Kinematics) -> ca.Function | None:
    """CasADi Function q -> [J_T(q, 0), dJ_T/dp] when J_T is affine in the design vector p, else None.

    Lengths enter a DH table linearly, so J_T(q, p) = J_T(q, 0) + sum_k p_k dJ_T/dp_k exactly (up to
    round-off) for an arm whose design variables are lengths: one evaluation of the basis per
    posture then serves every design (:class:`Evaluator`).
    """
    JT = translational_jacobian_fn(kin)(kin.q, kin.p)
    H = ca.jacobian(ca.vec(JT), kin.p)                          # (3n, m), column-major vec of J_T
    if ca.depends_on(H, kin.p):
        return None
    J0 = ca.substitute(ca.vec(JT), kin.p, ca.DM.zeros(kin.p.shape))
    return ca.Function(f"{kin.arm.name}_JT_basis", [kin.q], [J0, ca.vec(H)], ["q"], ["J0", "H"])


def _det3(a, b, c, d, e, f, g, h, i):
    """Determinant of [[a, b, c], [d, e, f], [g, h, i]] (element arrays)."""
    return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)


@dataclass
class Evaluator:
    """Batched det/trace of J_T J_T^T and the volume element of one arm at many postures and designs.

    When J_T is affine in the design (:func:`affine_basis_fn`), the basis is evaluated once per
    posture set (cached per grid array) and each design costs a few NumPy passes; otherwise one
    mapped Function per batch size evaluates :func:`gram_fn` (``affine=False`` forces that path).
    """

    kin: Kinematics
    joints: tuple[int, ...] = (1, 2, 3)
    affine: bool = True

    def __post_init__(self):
        self.fn = gram_fn(self.kin, self.joints)
        self._maps: dict[int, ca.Function] = {}
        self.basis_fn = affine_basis_fn(self.kin) if self.affine else None
        self._bases: dict[int, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}

    def _mapped(self, fn: ca.Function, N: int) -> ca.Function:
        key = (fn.name(), N)
        if key not in self._maps:
            self._maps[key] = fn.map(N)
        return self._maps[key]

    def basis(self, Q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """J_T(q, 0) as (3, n, N) and dJ_T/dp as (m, 3, n, N) at postures Q (N, n), cached per array Q."""
        hit = self._bases.get(id(Q))
        if hit is not None and hit[0] is Q:          # the array itself is kept, so its id is not reused
            return hit[1], hit[2]
        n, m, N = self.kin.n, self.kin.p.numel(), len(Q)
        J0, H = np.empty((3 * n, N)), np.empty((3 * n * m, N))
        for s in range(0, N, CHUNK):
            Qc = Q[s:s + CHUNK]
            j0, h = self._mapped(self.basis_fn, len(Qc))(Qc.T)
            J0[:, s:s + len(Qc)], H[:, s:s + len(Qc)] = np.asarray(j0), np.asarray(h)
        # vec is column-major: entry (i, k) of J_T at row i + 3 k; H's columns are stacked per design variable
        J0 = J0.reshape(n, 3, N).transpose(1, 0, 2).copy()
        H = H.reshape(m, n, 3, N).transpose(0, 2, 1, 3).copy()
        self._bases[id(Q)] = (Q, J0, H)
        return J0, H

    def evaluate(self, Q: np.ndarray, p: Sequence[float]) -> np.ndarray:
        """(3, N): det(J J^T) [m^6], trace(J J^T) [m^2], det J_T[:, joints] [m^3] at postures Q (N, n)."""
        p = np.asarray(p, dtype=float).reshape(-1)
        if self.basis_fn is None:
            return self._evaluate_casadi(Q, p)
        J0, H = self.basis(Q)
        J = J0 + np.tensordot(p, H, axes=1) if len(p) else J0   # (3, n, N)
        M = {(i, j): np.einsum("kn,kn->n", J[i], J[j]) for i in range(3) for j in range(i, 3)}
        det = _det3(M[0, 0], M[0, 1], M[0, 2], M[0, 1], M[1, 1], M[1, 2], M[0, 2], M[1, 2], M[2, 2])
        tr = M[0, 0] + M[1, 1] + M[2, 2]
        if len(self.joints) == 3:
            a, b, c = self.joints
            vol = _det3(J[0, a], J[0, b], J[0, c], J[1, a], J[1, b], J[1, c], J[2, a], J[2, b], J[2, c])
        else:
            vol = np.zeros(len(Q))
        return np.stack([det, tr, vol])

    def _evaluate_casadi(self, Q: np.ndarray, p: np.ndarray) -> np.ndarray:
        p = p.reshape(-1, 1)
        out = []
        for s in range(0, len(Q), CHUNK):
            Qc = Q[s:s + CHUNK]
            out.append(np.asarray(self._mapped(self.fn, len(Qc))(Qc.T, p)))
        return np.concatenate(out, axis=1)

    def det_trace(self, Q: np.ndarray, p: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
        """det(J J^T) [m^6] and trace(J J^T) [m^2] for postures Q (N, n) and one design p."""
        M = self.evaluate(Q, p)
        return M[0], M[1]


def local_indices(det: np.ndarray, trace: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """w = sqrt(det J J^T) [m^3] (Eq. 5) and Delta = M / Psi [-] (Eq. 7-9), m = 3."""
    d = np.maximum(det, 0.0)  # round-off makes singular postures slightly negative
    with np.errstate(invalid="ignore", divide="ignore"):
        delta = np.where(trace > 0, np.cbrt(d) / (trace / 3.0), 0.0)
    return np.sqrt(d), delta


@dataclass(frozen=True)
class Grid:
    """Integration nodes over the joint box: postures Q (N, n) [rad], weights W (N,) [rad^k]."""

    Q: np.ndarray
    W: np.ndarray
    kind: str

    @property
    def volume(self) -> float:
        return float(self.W.sum())


def _intervals(lo: float, hi: float, breaks_rad: Sequence[float]) -> list[tuple[float, float]]:
    cuts = [lo] + [b for b in breaks_rad if lo < b < hi] + [hi]
    return list(zip(cuts[:-1], cuts[1:]))


def gauss_legendre_grid(lower: np.ndarray, upper: np.ndarray, joints: Sequence[int], nodes: int,
                        breakpoints_deg: Mapping[str, Sequence[float]]) -> Grid:
    """Tensor composite Gauss-Legendre rule over ``joints`` (0-based), other joints at 0.

    Each joint range is split at its breakpoints [deg] and gets ``nodes`` nodes per piece.
    """
    x, w = np.polynomial.legendre.leggauss(nodes)
    axes, weights = [], []
    for j in joints:
        br = np.radians(breakpoints_deg.get(str(j + 1), []))
        xs, ws = [], []
        for a, b in _intervals(float(lower[j]), float(upper[j]), br):
            xs.append((b - a) / 2 * x + (a + b) / 2)
            ws.append((b - a) / 2 * w)
        axes.append(np.concatenate(xs)); weights.append(np.concatenate(ws))
    mesh = np.meshgrid(*axes, indexing="ij")
    Wm = weights[0]
    for wk in weights[1:]:
        Wm = np.multiply.outer(Wm, wk)
    Q = np.zeros((mesh[0].size, len(lower)))
    for j, m in zip(joints, mesh):
        Q[:, j] = m.ravel()
    return Grid(Q, Wm.ravel(), "gauss_legendre")


def monte_carlo_grid(lower: np.ndarray, upper: np.ndarray, joints: Sequence[int], n: int,
                     rng: np.random.Generator) -> Grid:
    """n uniform postures over ``joints`` (others at 0), equal weights summing to the box volume."""
    Q = np.zeros((n, len(lower)))
    vol = 1.0
    for j in joints:
        Q[:, j] = rng.uniform(lower[j], upper[j], n)
        vol *= float(upper[j] - lower[j])
    return Grid(Q, np.full(n, vol / n), "monte_carlo")


def global_indices(ev: Evaluator, grid: Grid, p: Sequence[float]) -> dict[str, float]:
    """Global indices of design p = (l2, l3) [m] on one integration grid (Eq. 12-14).

    Returns ``w2_mean`` (joint-box mean of det J J^T, m^6: the form of Eq. 15),
    ``w_gosselin`` (int w^2 / int w, m^3), ``w_mean`` (m^3), ``iso_volume`` (int Delta w /
    int w) and ``iso_uniform`` (joint-box mean of Delta), and ``B`` = int w dq (Eq. 14).
    The Gosselin-Angeles workspace means, with dW = |det J_joints| dq (the map from the
    integrated joints to the tool position): ``w2_workspace`` = int det(J J^T) dW / int dW
    (m^6), ``iso_workspace`` = int Delta dW / int dW and ``V_workspace`` = int dW (m^3 rad^k-3).
    """
    det, tr, vol = ev.evaluate(grid.Q, p)
    w, delta = local_indices(det, tr)
    u = np.abs(vol)
    W, V = grid.W, grid.volume
    B, U = float(W @ w), float(W @ u)
    d = np.maximum(det, 0)
    return {"w2_mean": float(W @ d) / V, "w_gosselin": float(W @ (w * w)) / B,
            "w_mean": B / V, "iso_volume": float(W @ (delta * w)) / B, "iso_uniform": float(W @ delta) / V,
            "B": B, "w2_workspace": float(W @ (d * u)) / U if U > 0 else float("nan"),
            "iso_workspace": float(W @ (delta * u)) / U if U > 0 else float("nan"), "V_workspace": U}


def monte_carlo_stderr(ev: Evaluator, grid: Grid, p: Sequence[float]) -> dict[str, float]:
    """Standard errors of the Monte Carlo means of det J J^T and Delta (uniform)."""
    det, tr = ev.det_trace(grid.Q, p)
    _, delta = local_indices(det, tr)
    n = len(det)
    return {"w2_mean": float(np.std(np.maximum(det, 0)) / math.sqrt(n)),
            "iso_uniform": float(np.std(delta) / math.sqrt(n))}
