"""Symbolic kinematics: DH transforms, forward kinematics and the geometric Jacobian.

Each Function is built once per arm with the joint vector ``q`` (rad or m) and the
design vector ``p`` (SI) as inputs, so one Function serves every candidate design.
Batches of N configurations are evaluated in one call through ``Function.map``; the tool
positions also through the same expression generated to C (:meth:`Kinematics.tool_positions`).
"""
from __future__ import annotations

import ctypes
from dataclasses import dataclass, field
from functools import lru_cache

import casadi as ca
import numpy as np

from .arm import Arm, Entry
from .arm_files import load_arm
from .codegen import compile_library, load_library

# a loop over postures around the generated tool-position Function (Kinematics.tool_positions)
POSITIONS_C = r"""
typedef long long casadi_int_t;
int tool_position(const double **arg, double **res, casadi_int_t *iw, double *w, int mem);
/* X (N, 3): tool position of posture Q[k] (NQ,) at design P (NP,) */
void positions_batch(long N, const double *Q, const double *P, double *X) {
    const double *arg[SZ_ARG > 2 ? SZ_ARG : 2];
    double *res[SZ_RES > 1 ? SZ_RES : 1];
    casadi_int_t iw[SZ_IW > 1 ? SZ_IW : 1];
    double w[SZ_W > 1 ? SZ_W : 1];
    for (long k = 0; k < N; ++k) {
        arg[0] = Q + k * NQ; arg[1] = P; res[0] = X + 3 * k;
        tool_position(arg, res, iw, w, 0);
    }
}
"""


def dh_standard(theta, d, a, alpha):
    """Standard DH link transform Rz(theta) Tz(d) Tx(a) Rx(alpha) (Guo et al. 2023, Eq. 1)."""
    ct, st, ca_, sa = ca.cos(theta), ca.sin(theta), ca.cos(alpha), ca.sin(alpha)
    return ca.vertcat(
        ca.horzcat(ct, -st * ca_, st * sa, a * ct),
        ca.horzcat(st, ct * ca_, -ct * sa, a * st),
        ca.horzcat(0, sa, ca_, d),
        ca.horzcat(0, 0, 0, 1),
    )


def dh_modified(theta, d, a_prev, alpha_prev):
    """Modified (Craig) DH transform Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta) Tz(d) (Peng et al. 2024, Eq. 5)."""
    ct, st, ca_, sa = ca.cos(theta), ca.sin(theta), ca.cos(alpha_prev), ca.sin(alpha_prev)
    return ca.vertcat(
        ca.horzcat(ct, -st, 0, a_prev),
        ca.horzcat(st * ca_, ct * ca_, -sa, -sa * d),
        ca.horzcat(st * sa, ct * sa, ca_, ca_ * d),
        ca.horzcat(0, 0, 0, 1),
    )


def _entry(arm: Arm, e: Entry, p: ca.SX):
    return p[arm.design_names.index(e)] if isinstance(e, str) else e


def joint_motion(jtype: str, axis, qi):
    """Motion of a general joint about/along the unit ``axis`` (Rodrigues; a translation for P)."""
    T = ca.SX.eye(4)
    u = [float(v) for v in axis]
    if jtype == "P":
        for k in range(3):
            T[k, 3] = u[k] * qi
        return T
    c, s = ca.cos(qi), ca.sin(qi)
    K = [[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]]
    for r in range(3):
        for k in range(3):
            # R = I + sin K + (1 - cos) K^2, written out so zero axis entries fold away
            K2 = sum(K[r][m] * K[m][k] for m in range(3))
            T[r, k] = (1.0 if r == k else 0.0) + s * K[r][k] + (1 - c) * K2
    return T


def general_transforms(arm: Arm, q: ca.SX) -> list[ca.SX]:
    """Link transforms of a general (URDF) arm: fixed origin, then the joint's motion."""
    return [ca.mtimes(ca.SX(o.matrix), joint_motion(j.type, o.axis, q[i]))
            for i, (j, o) in enumerate(zip(arm.joints, arm.origins))]


def link_transforms(arm: Arm, q: ca.SX, p: ca.SX) -> list[ca.SX]:
    """The n link transforms ^{i-1}T_i as symbolic 4x4 matrices."""
    if arm.convention == "general":
        return general_transforms(arm, q)
    out = []
    for i, j in enumerate(arm.joints):
        a, alpha = _entry(arm, j.a, p), _entry(arm, j.alpha, p)
        d, theta = _entry(arm, j.d, p), _entry(arm, j.theta, p)
        if j.type == "R":
            theta = theta + q[i]
        else:
            d = d + q[i]
        dh = dh_standard if arm.convention == "standard" else dh_modified
        out.append(dh(theta, d, a, alpha))
    return out


def frames(arm: Arm, q: ca.SX, p: ca.SX) -> list[ca.SX]:
    """Base frame, every joint frame and the tool frame, all relative to the base."""
    T = ca.SX.eye(4)
    out = [T]
    for A in link_transforms(arm, q, p):
        T = ca.mtimes(T, A)
        out.append(T)
    if arm.convention == "general":
        tool = ca.SX(arm.origins[-1].matrix)
    else:
        tool = ca.SX.eye(4)
        tool[2, 3] = arm.tool_d
    out.append(ca.mtimes(T, tool))
    return out


def geometric_jacobian(arm: Arm, Ts: list[ca.SX]) -> ca.SX:
    """6 x n geometric Jacobian [v; w] of the tool frame in base coordinates.

    Joint i moves about/along z_{i-1} in the standard convention and z_i in the
    modified one (the frame whose z axis is the joint axis); a general (URDF) joint
    about/along its axis through the origin of its frame.
    """
    p_tool = Ts[-1][:3, 3]
    cols = []
    for i, j in enumerate(arm.joints):
        T = Ts[i] if arm.convention == "standard" else Ts[i + 1]
        z, o = T[:3, 2], T[:3, 3]
        if arm.convention == "general":
            z = ca.mtimes(T[:3, :3], ca.DM(arm.origins[i].axis))
        if j.type == "R":
            cols.append(ca.vertcat(ca.cross(z, p_tool - o), z))
        else:
            cols.append(ca.vertcat(z, ca.SX.zeros(3)))
    return ca.horzcat(*cols)


@dataclass
class Kinematics:
    """CasADi Functions of one arm, with numpy batch wrappers.

    Functions (inputs ``q`` n x 1 and ``p`` m x 1):
    ``fk`` -> ``T`` (4x4 tool pose), ``frames`` -> ``F`` (4 x 4(n+2): base, joint
    frames, tool), ``jacobian`` -> ``J`` (6 x n), ``pose`` -> ``x`` (12 x 1: position
    then the rotation matrix column by column).
    """

    arm: Arm
    q: ca.SX
    p: ca.SX
    fk_fn: ca.Function
    frames_fn: ca.Function
    jac_fn: ca.Function
    pose_fn: ca.Function
    _maps: dict = field(default_factory=dict, repr=False)

    @property
    def n(self) -> int:
        return self.arm.n

    def _p(self, p) -> np.ndarray:
        return self.arm.p0 if p is None else self.arm.design_vector(p)

    def _batch(self, fn: ca.Function, Q: np.ndarray, p) -> np.ndarray:
        """Evaluate ``fn`` on each row of Q (N x n); returns the horizontally stacked DM."""
        N = Q.shape[0]
        key = (fn.name(), N)
        if key not in self._maps:
            self._maps[key] = fn.map(N)
        return np.asarray(self._maps[key](Q.T, np.repeat(self._p(p)[:, None], N, axis=1)))

    def _rows(self, q) -> tuple[np.ndarray, bool]:
        Q = np.asarray(q, dtype=float)
        single = Q.ndim == 1
        Q = np.atleast_2d(Q)
        if Q.shape[1] != self.n:
            raise ValueError(f"arm {self.arm.name}: joint array has {Q.shape[1]} columns, expected {self.n}")
        return Q, single

    def fk(self, q, p=None) -> np.ndarray:
        """Tool pose(s): q (n,) -> (4, 4); q (N, n) -> (N, 4, 4). Metres."""
        Q, single = self._rows(q)
        M = self._batch(self.fk_fn, Q, p).reshape(4, Q.shape[0], 4).transpose(1, 0, 2)
        return M[0] if single else M

    def frames(self, q, p=None) -> np.ndarray:
        """All frames: (n+2, 4, 4) or (N, n+2, 4, 4): base, joints 1..n, tool."""
        Q, single = self._rows(q)
        k = self.n + 2
        M = self._batch(self.frames_fn, Q, p).reshape(4, Q.shape[0], k, 4).transpose(1, 2, 0, 3)
        return M[0] if single else M

    def jacobian(self, q, p=None) -> np.ndarray:
        """Geometric Jacobian(s): (6, n) or (N, 6, n); linear part in m/(rad or m)."""
        Q, single = self._rows(q)
        M = self._batch(self.jac_fn, Q, p).reshape(6, Q.shape[0], self.n).transpose(1, 0, 2)
        return M[0] if single else M

    def positions(self, q, p=None) -> np.ndarray:
        """Tool positions (N, 3) in metres."""
        Q, _ = self._rows(q)
        X = self._batch(self.pose_fn, Q, p)
        return X[:3].T.copy()

    def tool_positions(self, q, p=None) -> np.ndarray:
        """:meth:`positions` (N, 3) [m], the same values bit for bit, from the tool-position rows
        of ``pose_fn`` generated to C with a loop over the postures (compiled once into the
        content-keyed build cache, :func:`casadi_models.codegen.compile_library`): no mapped
        Function per batch size, ~30x faster per posture, for many small batches."""
        Q, _ = self._rows(q)
        fn = self._maps.get("tool_positions")
        if fn is None:
            f = ca.Function("tool_position", [self.q, self.p], [self.pose_fn(self.q, self.p)[:3]], ["q", "p"], ["x"])
            cg = ca.CodeGenerator("tool_position.c", {"with_header": False})
            cg.add(f)
            defines = {"NQ": self.n, "SZ_ARG": f.sz_arg(), "SZ_RES": f.sz_res(), "SZ_IW": f.sz_iw(), "SZ_W": f.sz_w()}
            head = "".join(f"#define {k} {v}\n" for k, v in defines.items())
            src = {"tool_position.c": cg.dump(), "batch.c": head + '#include "tool_position.c"\n' + POSITIONS_C}
            lib = compile_library(src, "batch.c", group="positions")
            fn = load_library(str(lib)).positions_batch
            dp = np.ctypeslib.ndpointer(np.float64, flags="C_CONTIGUOUS")
            fn.argtypes, fn.restype = [ctypes.c_long, dp, dp, dp], None
            self._maps["tool_positions"] = fn
        pv = np.ascontiguousarray(self._p(p), dtype=np.float64)
        X = np.empty((len(Q), 3))
        if len(Q):
            fn(len(Q), np.ascontiguousarray(Q, dtype=np.float64), pv if pv.size else np.zeros(1), X)
        return X


def build_kinematics(arm: Arm | str) -> Kinematics:
    """Build the symbolic FK, frames and Jacobian Functions of an arm."""
    arm = load_arm(arm) if isinstance(arm, str) else arm
    q = ca.SX.sym("q", arm.n)
    p = ca.SX.sym("p", len(arm.design_variables))
    Ts = frames(arm, q, p)
    T = Ts[-1]
    J = geometric_jacobian(arm, Ts)
    pose = ca.vertcat(T[:3, 3], ca.reshape(T[:3, :3], 9, 1))
    name = arm.name
    return Kinematics(
        arm=arm, q=q, p=p,
        fk_fn=ca.Function(f"{name}_fk", [q, p], [T], ["q", "p"], ["T"]),
        frames_fn=ca.Function(f"{name}_frames", [q, p], [ca.horzcat(*Ts)], ["q", "p"], ["F"]),
        jac_fn=ca.Function(f"{name}_jacobian", [q, p], [J], ["q", "p"], ["J"]),
        pose_fn=ca.Function(f"{name}_pose", [q, p], [pose], ["q", "p"], ["x"]),
    )


@lru_cache(maxsize=None)
def kinematics(name: str) -> Kinematics:
    """Cached :func:`build_kinematics` for a shipped arm name or path."""
    return build_kinematics(load_arm(name))
