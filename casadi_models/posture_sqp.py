"""The posture NLP of :mod:`casadi_models.posture_nlp` solved by a batched SQP in generated C.

Same problem, built from the same arm file (:func:`casadi_models.posture_nlp.tool_function`)::

    min_q  (z(q) . l)^2      s.t.  c(q) = [p(q) - D; x(q) . l] = 0,  lo(p) <= q <= hi(p)

Two CasADi Functions are generated to C: ``kkt``, one step of the equality-constrained QP on
the free joints, i.e. the solution of the regularised KKT system::

    [ H_F + delta I   A_F^T        ] [ dq  ]     [ g_F ]
    [ A_F            -(mu + 1e-12) I ] [ lam ] = - [ c   ]

(H the Hessian of the Lagrangian wf f + lam . c, A = dc/dq, the joints held at a bound zeroed
out), and ``fc`` (f, c). A small C driver (:mod:`casadi_models.posture_sqp_driver`), compiled
with them once per arm (:func:`casadi_models.codegen.compile_library`, cached by source hash),
runs every form of a batch from each of its starts (OpenMP over the forms):

* restoration: projected Levenberg-Marquardt on |c|^2 (the same KKT step with the objective
  off, wf = 0, and mu the damping) puts the start on c = 0;
* SQP: active set (a joint at a bound stays fixed while the Lagrangian gradient pushes it out,
  the sign of its bound multiplier), inertia-free curvature test (Chiang & Zavala 2014:
  delta x 10 until dq' (H_F + delta I) dq > 0), the step projected onto the bounds, every
  trial point put back on c = 0 and accepted if f decreased (a feasible-path SQP: no merit
  penalty to tune, no Maratos effect), backtracking by halves;
* a form's best start is the one on the manifold with the smallest f; once one is square to
  the branch (|z . l| <= ``done_cos``, the global optimum) its later starts are skipped.

Nothing here knows the PRRPR structure; a variant arm file compiles its own library.
"""
from __future__ import annotations

import ctypes
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np

from .arm import Arm
from .codegen import compile_library, load_library
from .posture_sqp_driver import C_SOURCE

N_CON = 4            # 3 position rows + x . l = 0
MU = 1e-12           # dual regularisation: the KKT matrix is quasi-definite once H_F + delta I is
CURV = 1e-8          # curvature test: dq' (H_F + delta I) dq >= CURV |dq|^2
RESTORE_ITER = 8     # LM steps putting a phase-2 trial point back on c = 0
FEAS = 1e-10        # |c|_1 [m] below which a posture counts as on the manifold


def kkt_function(arm: Arm, tool: ca.Function) -> ca.Function:
    """(q, lam, fixed, delta, wf, mu, P=[D; l; p]) -> (dq, lam_new, f, c, gL, curv): one KKT step of one
    form, SI units. ``fixed`` 0/1 per joint (held at its bound); ``wf`` the objective's weight (0:
    restoration), ``mu`` [m^2] the Levenberg-Marquardt damping of the restoration; ``gL`` = grad f + A' lam at the *old* lam
    (the bound multipliers' signs); ``curv`` = dq' (H_F + delta I) dq - CURV |dq|^2."""
    n = arm.n
    q, lam, fixed = ca.SX.sym("q", n), ca.SX.sym("lam", N_CON), ca.SX.sym("fixed", n)
    delta, wf, mu = ca.SX.sym("delta"), ca.SX.sym("wf"), ca.SX.sym("mu")
    P = ca.SX.sym("P", 6 + len(arm.design_variables))
    X = tool(q, P[6:])
    D, l = P[:3], P[3:6]
    f = wf * ca.dot(X[:, 1], l) ** 2
    c = ca.vertcat(X[:, 0] - D, ca.dot(X[:, 2], l))
    g = ca.gradient(f, q)
    A = ca.jacobian(c, q)
    H = ca.hessian(f + ca.dot(lam, c), q)[0]
    w = 1 - fixed
    W = ca.diag(w)
    HF = ca.mtimes([W, H, W]) + ca.diag(fixed) + delta * W
    AF = ca.mtimes(A, W)
    K = ca.blockcat([[HF, AF.T], [AF, -(MU + mu) * ca.SX.eye(N_CON)]])
    sol = ca.solve(K, -ca.vertcat(w * g, c))
    dq, lam_new = sol[:n], sol[n:]
    curv = ca.dot(dq, ca.mtimes(HF, dq)) - CURV * ca.dot(dq, dq)
    gL = g + ca.mtimes(A.T, lam)
    return ca.Function("kkt", [q, lam, fixed, delta, wf, mu, P], [dq, lam_new, f, c, gL, curv],
                       ["q", "lam", "fixed", "delta", "wf", "mu", "P"], ["dq", "lam_new", "f", "c", "gL", "curv"])


def merit_function(arm: Arm, tool: ca.Function) -> ca.Function:
    """(q, P) -> (f, c) of one form."""
    q = ca.SX.sym("q", arm.n)
    P = ca.SX.sym("P", 6 + len(arm.design_variables))
    X = tool(q, P[6:])
    return ca.Function("fc", [q, P], [ca.dot(X[:, 1], P[3:6]) ** 2,
                                                          ca.vertcat(X[:, 0] - P[:3], ca.dot(X[:, 2], P[3:6]))],
                       ["q", "P"], ["f", "c"])


class _Opts(ctypes.Structure):
    _fields_ = [("max_iter", ctypes.c_int), ("restore_iter", ctypes.c_int), ("feas", ctypes.c_double),
                ("tol", ctypes.c_double), ("done_cos", ctypes.c_double)]


def _sources(arm: Arm, tool: ca.Function) -> dict[str, str]:
    kkt, fc = kkt_function(arm, tool), merit_function(arm, tool)
    cg = ca.CodeGenerator("posture_fns.c", {"with_header": False, "with_export": False})
    cg.add(kkt)
    cg.add(fc)
    defines = {"NQ": arm.n, "NP": kkt.size1_in(6), "NCON": N_CON, "KKT_NAME": "kkt", "FC_NAME": "fc",
               "SZ_ARG": max(kkt.sz_arg(), fc.sz_arg()), "SZ_RES": max(kkt.sz_res(), fc.sz_res()),
               "SZ_IW": max(kkt.sz_iw(), fc.sz_iw()), "SZ_W": max(kkt.sz_w(), fc.sz_w())}
    head = "".join(f"#define {k} {v}\n" for k, v in defines.items())
    return {"posture_fns.c": cg.dump(), "posture_sqp.c": head + '#include "posture_fns.c"\n' + C_SOURCE}


@dataclass
class PostureSQP:
    """The compiled batched SQP of one arm: ``solve`` runs every form of a batch from its starts
    in C (OpenMP over the forms with ``threads``)."""

    arm: Arm
    path: str
    fn: object = field(repr=False)
    max_iter: int = 40
    restore_iter: int = RESTORE_ITER
    tol: float = 1e-10
    threads: int = 1

    def solve(self, q0: np.ndarray, P: np.ndarray, lo: np.ndarray, hi: np.ndarray, done_cos: float = 0.0
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Starts ``q0`` (N, n) or (N, S, n) [m, rad] (NaN rows: mid-range), parameters ``P`` (6 + n_p, N).

        Per form: every start is put on c = 0 by projected Levenberg-Marquardt, then improved by
        the SQP; the best start on the manifold wins and starts after one with |z . l| <=
        ``done_cos`` are skipped. Returns q (N, n) (NaN where no start reached c = 0), f = (z . l)^2
        (N; 2 there), starts used (N) and SQP + LM steps taken (N)."""
        Q0 = np.asarray(q0, dtype=float)
        Q0 = Q0[:, None, :] if Q0.ndim == 2 else Q0
        N, S, n = Q0.shape
        if n != self.arm.n or P.shape[1] != N:
            raise ValueError(f"posture SQP of {self.arm.name}: starts {Q0.shape}, parameters {P.shape}")
        q, f = np.empty((N, n)), np.empty(N)
        used, work = np.empty(N, np.int32), np.empty(N, np.int32)
        o = _Opts(self.max_iter, self.restore_iter, FEAS, self.tol, done_cos)
        c64 = lambda a: np.ascontiguousarray(a, dtype=np.float64)
        err = self.fn(N, S, c64(Q0), c64(P.T), c64(lo), c64(hi), ctypes.byref(o), int(self.threads), q, f, used, work)
        if err:
            raise RuntimeError(f"posture SQP of {self.arm.name}: driver error {err}")
        return q, f, used, work


def build_posture_sqp(arm: Arm, tool: ca.Function, cache_dir: Path | str | None = None, max_iter: int = 40,
                      tol: float = 1e-10, threads: int = 1) -> PostureSQP:
    """The compiled batched SQP of an arm (C cached in ``cache_dir``, default results/_build)."""
    lib = compile_library(_sources(arm, tool), "posture_sqp.c", group="posture_sqp", cache_dir=cache_dir)
    fn = load_library(str(lib)).posture_sqp
    dp, i32 = (np.ctypeslib.ndpointer(t, flags="C_CONTIGUOUS") for t in (np.float64, np.int32))
    fn.argtypes = [ctypes.c_long, ctypes.c_int, dp, dp, dp, dp, ctypes.POINTER(_Opts), ctypes.c_int, dp, dp, i32, i32]
    fn.restype = ctypes.c_int
    return PostureSQP(arm, str(lib), fn, max_iter, RESTORE_ITER, tol, threads)
