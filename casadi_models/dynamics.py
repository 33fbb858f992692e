"""Symbolic rigid-body dynamics: RNEA, mass matrix, Coriolis and gravity terms as CasADi Functions.

    M(q, p) qdd + C(q, qd, p) qd + g(q, p) + tau_f(qd) = tau

Our own recursive Newton-Euler algorithm (Featherstone, "Rigid Body Dynamics Algorithms",
2008, Table 5.1) in body coordinates, written with 3-vectors so that CasADi's SX folds
every zero of the DH geometry. Design parameters ``p`` are symbolic inputs (link
lengths move the frames and, through the construction model of
:mod:`casadi_models.inertia`, the masses), so one Function serves every candidate design
and is batched with ``Function.map`` and generated as C like the kinematics.

Why our own RNEA rather than pinocchio or ADAM: pinocchio's CasADi interface is not in the
PyPI wheel (``pin`` 4.1.0 has no ``pinocchio.casadi``; it needs a conda build) and both
libraries take numeric models (pinocchio a ``Model``, ADAM a URDF), so a design variable
that changes a length and a mass at once cannot stay symbolic without rebuilding the model
per design. The RNEA is about 60 lines; pinocchio's C++ RNEA is the check (tests) and the
speed baseline (benchmarks/dynamics.py).

Body i is moved by joint i and given in the frame that moves with it (see inertia.py).
Outputs (all SI): ``rnea``: rigid-body torques (payload and gravity included);
``inverse_dynamics``: plus reflected rotor inertia G^2 J_m qdd and joint friction
B qd + F_c sign(qd) from the motors; ``M`` (reflected rotor inertia on the diagonal),
``C`` (Christoffel-symbol Coriolis matrix, so Mdot - 2C is skew), ``g``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import casadi as ca
import numpy as np

from .arm import Arm
from .arm_files import load_arm
from .codegen import compile_library
from .inertia import bodies
from .kinematics import frames, link_transforms


def joint_axes(arm: Arm, p) -> list[tuple]:
    """Motion subspace of each joint in its body frame: (s_w, s_v) 3-vectors.

    Standard DH: joint i turns about z_{i-1}, which in frame i is (0, sin a, cos a) through
    the point (-a, -d sin a, -d cos a) (frame i-1's origin); modified DH and URDF joints
    act about/along an axis through the frame origin.
    """
    out = []
    for i, j in enumerate(arm.joints):
        if arm.convention == "standard":
            al = float(j.alpha)
            a = p[arm.design_names.index(j.a)] if isinstance(j.a, str) else j.a
            d = p[arm.design_names.index(j.d)] if isinstance(j.d, str) else j.d
            s = ca.DM([0.0, math.sin(al), math.cos(al)])
            if j.type == "R":
                o = ca.vertcat(-a, -d * math.sin(al), -d * math.cos(al))
                out.append((s, ca.cross(o, s)))
            else:
                out.append((ca.DM.zeros(3), s))
        else:
            u = ca.DM(arm.origins[i].axis) if arm.convention == "general" else ca.DM([0.0, 0.0, 1.0])
            out.append((u, ca.DM.zeros(3)) if j.type == "R" else (ca.DM.zeros(3), u))
    return out


def rnea(arm: Arm, q, qd, qdd, p, gravity=None):
    """Rigid-body inverse dynamics tau (n x 1) for symbolic q, qd, qdd, p (SX)."""
    if arm.dynamics is None:
        raise ValueError(f"arm {arm.name}: no inertial data (dynamics block) in {arm.path or 'its arm file'}")
    n = arm.n
    g = ca.DM(arm.dynamics.gravity if gravity is None else gravity)
    A = link_transforms(arm, q, p)
    S = joint_axes(arm, p)
    body = bodies(arm, p)
    # spatial velocity (w, v) and acceleration (dw, dv) of each body-frame origin, body coordinates
    w, v, dw, dv = ca.DM.zeros(3), ca.DM.zeros(3), ca.DM.zeros(3), -g  # base accelerates up at -g
    E, P, F, N = [], [], [], []
    for i in range(n):
        Ei, pi = A[i][:3, :3].T, A[i][:3, 3]  # parent -> child rotation; child origin in the parent
        sw, sv = S[i]
        w_i = ca.mtimes(Ei, w) + sw * qd[i]
        v_i = ca.mtimes(Ei, v + ca.cross(w, pi)) + sv * qd[i]
        dw_i = ca.mtimes(Ei, dw) + sw * qdd[i] + ca.cross(w_i, sw * qd[i])
        dv_i = (ca.mtimes(Ei, dv + ca.cross(dw, pi)) + sv * qdd[i]
                + (ca.cross(v_i, sw) + ca.cross(w_i, sv)) * qd[i])
        m, c, Ic = body[i]
        h = m * c
        Io = Ic + m * (ca.dot(c, c) * ca.DM.eye(3) - ca.mtimes(c, c.T))  # inertia about the frame origin
        # f = I a + v x* I v  (spatial inertia at the origin: [Io, [h]x; [h]x^T, m])
        n_mom, f_mom = ca.mtimes(Io, w_i) + ca.cross(h, v_i), m * v_i + ca.cross(w_i, h)
        N.append(ca.mtimes(Io, dw_i) + ca.cross(h, dv_i) + ca.cross(w_i, n_mom) + ca.cross(v_i, f_mom))
        F.append(m * dv_i + ca.cross(dw_i, h) + ca.cross(w_i, f_mom))
        E.append(Ei)
        P.append(pi)
        w, v, dw, dv = w_i, v_i, dw_i, dv_i
    tau = [None] * n
    for i in reversed(range(n)):
        sw, sv = S[i]
        tau[i] = ca.dot(sw, N[i]) + ca.dot(sv, F[i])
        if i > 0:  # transmit to the parent: f_parent += X_i^T f_i
            fi = ca.mtimes(E[i].T, F[i])
            N[i - 1] = N[i - 1] + ca.mtimes(E[i].T, N[i]) + ca.cross(P[i], fi)
            F[i - 1] = F[i - 1] + fi
    return ca.vertcat(*tau)


def motor_terms(arm: Arm, qd, qdd):
    """Reflected rotor inertia G^2 J_m qdd plus friction B qd + F_c sign(qd) (zero without motors)."""
    motors = arm.dynamics.motors
    if not motors:
        return ca.DM.zeros(arm.n), ca.DM.zeros(arm.n)
    J = ca.DM([m.reflected_inertia for m in motors])
    B, Fc = ca.DM([m.viscous for m in motors]), ca.DM([m.coulomb for m in motors])
    return J, J * qdd + B * qd + Fc * ca.sign(qd)


def coriolis_matrix(M: ca.SX, q: ca.SX, qd: ca.SX) -> ca.SX:
    """C(q, qd) from the Christoffel symbols of M (so that Mdot - 2C is skew-symmetric)."""
    n = q.numel()
    dM = [ca.jacobian(M[:, k], q) for k in range(n)]  # dM[k][i, j] = dM_ik / dq_j
    C = ca.SX.zeros(n, n)
    for k in range(n):
        for j in range(n):
            C[k, j] = 0.5 * sum((dM[j][k, i] + dM[i][k, j] - dM[j][i, k]) * qd[i] for i in range(n))
    return C


def potential_energy(arm: Arm, q, p):
    """V(q) = -sum_i m_i g . c_i(q), the bodies' centres of mass in the base frame [J]."""
    g = ca.DM(arm.dynamics.gravity)
    Ts = frames(arm, q, p)
    return -sum(m * ca.dot(g, ca.mtimes(Ts[i + 1][:3, :3], c) + Ts[i + 1][:3, 3])
                for i, (m, c, _) in enumerate(bodies(arm, p)))


def motor_side(arm: Arm, tau: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Motor torque tau / G [N m] and motor speed G qd [rad/s] of joint torques and speeds (..., n)."""
    G = np.array([m.gear_ratio for m in arm.dynamics.motors])
    return np.asarray(tau) / G, np.asarray(qd) * G


def torque_limits(arm: Arm) -> tuple[np.ndarray, np.ndarray]:
    """Rated and peak joint torques [N m or N] of the arm's motors."""
    motors = arm.dynamics.motors if arm.dynamics is not None else None
    if not motors:
        raise ValueError(f"arm {arm.name}: no motors in its dynamics block")
    return np.array([m.rated_torque for m in motors]), np.array([m.peak_torque for m in motors])


FUNCTIONS = ("rnea_fn", "id_fn", "mass_fn", "coriolis_fn", "gravity_fn", "bias_fn", "energy_fn")


@dataclass
class Dynamics:
    """CasADi dynamics Functions of one arm, with numpy batch wrappers (SI units).

    Inputs ``q, qd, qdd`` (n x 1) and ``p`` (design vector). Functions: ``rnea_fn``
    (rigid-body tau), ``id_fn`` (tau with motor inertia and friction), ``mass_fn`` (M),
    ``coriolis_fn`` (C), ``gravity_fn`` (g), ``bias_fn`` (C qd + g), ``energy_fn``
    (kinetic 1/2 qd^T M qd, rotors included, and potential energy [J]).
    """

    arm: Arm
    rnea_fn: ca.Function
    id_fn: ca.Function
    mass_fn: ca.Function
    coriolis_fn: ca.Function
    gravity_fn: ca.Function
    bias_fn: ca.Function
    energy_fn: ca.Function
    _maps: dict = field(default_factory=dict, repr=False)

    @property
    def n(self) -> int:
        return self.arm.n

    def _call(self, fn: ca.Function, arrays, p, shape):
        rows = [np.atleast_2d(np.asarray(a, float)) for a in arrays]
        single = np.asarray(arrays[0]).ndim == 1
        N = rows[0].shape[0]
        for r in rows:
            if r.shape != (N, self.n):
                raise ValueError(f"arm {self.arm.name}: joint arrays must be ({N}, {self.n}), got {r.shape}")
        key = (fn.name(), N)
        if key not in self._maps:
            self._maps[key] = fn.map(N)
        pv = self.arm.p0 if p is None else self.arm.design_vector(p)
        args = [ca.DM(np.ascontiguousarray(r.T)) for r in rows] + [ca.DM(np.repeat(pv[:, None], N, axis=1))]
        out = np.asarray(self._maps[key](*args))
        out = out.reshape(shape[0], N, shape[1]).transpose(1, 0, 2) if shape[1] > 1 else out.T
        return out[0] if single else out

    def compiled(self, with_coriolis: bool = False, cache_dir=None) -> "Dynamics":
        """The same Functions as generated C, compiled once (cached like the IK engine), for big batches.

        C(q, qd) is large (tens of thousands of operations for 7 joints) and is compiled only
        with ``with_coriolis``; otherwise the symbolic one is kept.
        """
        names = [k for k in FUNCTIONS if with_coriolis or k != "coriolis_fn"]
        cg = ca.CodeGenerator("dynamics.c")
        for k in names:
            cg.add(getattr(self, k))
        lib = str(compile_library({"dynamics.c": cg.dump()}, "dynamics.c", group="dynamics", cache_dir=cache_dir))
        fns = {k: getattr(self, k) for k in FUNCTIONS}
        fns.update({k: ca.external(fns[k].name(), lib) for k in names})
        return Dynamics(arm=self.arm, **fns)

    def rnea(self, q, qd, qdd, p=None) -> np.ndarray:
        """Rigid-body joint torques (N m or N): (n,) or (N, n)."""
        return self._call(self.rnea_fn, (q, qd, qdd), p, (self.n, 1))

    def inverse_dynamics(self, q, qd, qdd, p=None) -> np.ndarray:
        """Joint torques including reflected rotor inertia and friction."""
        return self._call(self.id_fn, (q, qd, qdd), p, (self.n, 1))

    def mass_matrix(self, q, p=None) -> np.ndarray:
        return self._call(self.mass_fn, (q,), p, (self.n, self.n))

    def coriolis(self, q, qd, p=None) -> np.ndarray:
        return self._call(self.coriolis_fn, (q, qd), p, (self.n, self.n))

    def gravity(self, q, p=None) -> np.ndarray:
        return self._call(self.gravity_fn, (q,), p, (self.n, 1))

    def energy(self, q, qd, p=None) -> np.ndarray:
        """(kinetic, potential) energy [J]: (2,) or (N, 2)."""
        return self._call(self.energy_fn, (q, qd), p, (2, 1))


def build_dynamics(arm: Arm | str, coriolis: bool = True) -> Dynamics:
    """Build the dynamics Functions of an arm with inertial data (``coriolis=False`` skips C)."""
    arm = load_arm(arm) if isinstance(arm, str) else arm
    n = arm.n
    q, qd, qdd = ca.SX.sym("q", n), ca.SX.sym("qd", n), ca.SX.sym("qdd", n)
    p = ca.SX.sym("p", len(arm.design_variables))
    tau = rnea(arm, q, qd, qdd, p)
    Jr, tau_m = motor_terms(arm, qd, qdd)
    zero = ca.SX.zeros(n)
    g = ca.substitute(tau, ca.vertcat(qd, qdd), ca.vertcat(zero, zero))
    M = ca.jacobian(tau, qdd) + ca.diag(Jr)  # tau is linear in qdd
    M = 0.5 * (M + M.T)
    bias = ca.substitute(tau, qdd, zero)
    C = coriolis_matrix(M, q, qd) if coriolis else ca.SX.zeros(n, n)
    name = arm.name
    return Dynamics(
        arm=arm,
        rnea_fn=ca.Function(f"{name}_rnea", [q, qd, qdd, p], [tau], ["q", "qd", "qdd", "p"], ["tau"]),
        id_fn=ca.Function(f"{name}_inverse_dynamics", [q, qd, qdd, p], [tau + tau_m],
                          ["q", "qd", "qdd", "p"], ["tau"]),
        mass_fn=ca.Function(f"{name}_mass", [q, p], [M], ["q", "p"], ["M"]),
        coriolis_fn=ca.Function(f"{name}_coriolis", [q, qd, p], [C], ["q", "qd", "p"], ["C"]),
        gravity_fn=ca.Function(f"{name}_gravity", [q, p], [g], ["q", "p"], ["g"]),
        bias_fn=ca.Function(f"{name}_bias", [q, qd, p], [bias], ["q", "qd", "p"], ["h"]),
        energy_fn=ca.Function(f"{name}_energy", [q, qd, p],
                              [ca.vertcat(0.5 * ca.dot(qd, ca.mtimes(M, qd)), potential_energy(arm, q, p))],
                              ["q", "qd", "p"], ["E"]),
    )


@lru_cache(maxsize=None)
def dynamics(name: str) -> Dynamics:
    """Cached :func:`build_dynamics` for a shipped arm name or path."""
    return build_dynamics(load_arm(name))


def torque_usage(arm: Arm, t: np.ndarray, tau: np.ndarray) -> dict[str, np.ndarray]:
    """How hard a trajectory's joint torques ``tau`` (N, n) at times ``t`` (N,) [s] use the motors.

    Returns per joint (n,): ``peak`` max |tau| and ``rms`` root mean square over time
    (trapezoidal in t) [N m or N], and their ratios to the motors' peak and rated torques
    (``peak_ratio`` > 1: beyond the peak torque; ``rms_ratio`` > 1: beyond the rated
    torque if the motion were repeated without pause).
    """
    rated, peak = torque_limits(arm)
    t, tau = np.asarray(t, float), np.atleast_2d(np.asarray(tau, float))
    if tau.shape != (t.size, arm.n):
        raise ValueError(f"arm {arm.name}: torques must be ({t.size}, {arm.n}), got {tau.shape}")
    top = np.abs(tau).max(axis=0)
    span = t[-1] - t[0]
    rms = np.sqrt(np.trapezoid(tau ** 2, t, axis=0) / span) if span > 0 else np.abs(tau[0])
    return {"peak": top, "rms": rms, "peak_ratio": top / peak, "rms_ratio": rms / rated}
