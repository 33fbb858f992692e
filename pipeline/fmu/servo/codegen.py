"""Generic forward kinematics for the FMU: one CasADi Function, generated once as C.

The FMU must serve any arm file, so its FK takes the DH table, the joint types and the
DH convention as inputs (FMU parameters) for up to ``N_MAX`` joints. It is composed
from the foundation's own link transforms (:func:`casadi_models.kinematics.dh_standard`
and :func:`~casadi_models.kinematics.dh_modified`); a zero DH row with q = 0 is the
identity in both conventions, so unused rows drop out.
"""
from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np

from casadi_models.arm import Arm
from casadi_models.kinematics import dh_modified, dh_standard

N_MAX = 8  # must equal N_MAX in fmus/arm_servo/model.h
FK_NAME = "arm_servo_fk"
CONVENTION_CODE = {"standard": 0, "modified": 1}
TYPE_CODE = {"R": 0, "P": 1}


def generic_fk_function(n_max: int = N_MAX) -> ca.Function:
    """Tool pose of any serial arm with up to ``n_max`` joints.

    Inputs: ``q`` (n_max, rad or m), ``a``, ``alpha``, ``d``, ``theta`` (n_max each; m
    and rad; constant offsets as in the arm files), ``sigma`` (n_max; 0 revolute, 1
    prismatic), ``conv`` (0 standard, 1 modified DH), ``tool_d`` (m, along the last z).
    Output ``x`` (12): tool position [m] then the rotation matrix column by column,
    the layout of :attr:`casadi_models.kinematics.Kinematics.pose_fn`.
    """
    q, a, alpha, d, theta, sigma = (ca.SX.sym(s, n_max) for s in ("q", "a", "alpha", "d", "theta", "sigma"))
    conv, tool_d = ca.SX.sym("conv"), ca.SX.sym("tool_d")
    T = ca.SX.eye(4)
    for i in range(n_max):
        th = theta[i] + (1 - sigma[i]) * q[i]
        di = d[i] + sigma[i] * q[i]
        A = ca.if_else(conv > 0.5, dh_modified(th, di, a[i], alpha[i]), dh_standard(th, di, a[i], alpha[i]))
        T = ca.mtimes(T, A)
    tool = ca.SX.eye(4)
    tool[2, 3] = tool_d
    T = ca.mtimes(T, tool)
    x = ca.vertcat(T[:3, 3], ca.reshape(T[:3, :3], 9, 1))
    names = ["q", "a", "alpha", "d", "theta", "sigma", "conv", "tool_d"]
    return ca.Function(FK_NAME, [q, a, alpha, d, theta, sigma, conv, tool_d], [x], names, ["x"])


def generate_fk_c(out_dir: str | Path, n_max: int = N_MAX) -> tuple[Path, Path]:
    """Write ``arm_servo_fk.c`` and ``arm_servo_fk.h`` into ``out_dir``; return both paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    cg = ca.CodeGenerator(f"{FK_NAME}.c", {"with_header": True, "casadi_real": "double"})
    cg.add(generic_fk_function(n_max))
    cg.generate(str(out_dir) + "/")
    return out_dir / f"{FK_NAME}.c", out_dir / f"{FK_NAME}.h"


def dh_parameters(arm: Arm, p: np.ndarray | None = None, n_max: int = N_MAX) -> dict[str, np.ndarray | float]:
    """The FK inputs of :func:`generic_fk_function` for ``arm`` at design ``p`` (SI units).

    Rows beyond ``arm.n`` are zero. Raises ``ValueError`` if the arm has more than
    ``n_max`` joints.
    """
    if arm.n > n_max:
        raise ValueError(f"arm {arm.name}: {arm.n} joints; the arm_servo FMU supports at most {n_max}")
    p = arm.p0 if p is None else arm.design_vector(p)
    out: dict[str, np.ndarray | float] = {k: np.zeros(n_max) for k in ("a", "alpha", "d", "theta", "sigma")}
    for i, j in enumerate(arm.joints):
        for k in ("a", "alpha", "d", "theta"):
            out[k][i] = arm.resolve(getattr(j, k), p)
        out["sigma"][i] = TYPE_CODE[j.type]
    out["conv"] = float(CONVENTION_CODE[arm.convention])
    out["tool_d"] = float(arm.tool_d)
    return out


def generic_pose(arm: Arm, Q: np.ndarray, p: np.ndarray | None = None) -> np.ndarray:
    """Evaluate the generic FK for joint rows ``Q`` (N, n): poses (N, 12)."""
    fn = generic_fk_function()
    Q = np.atleast_2d(np.asarray(Q, dtype=float))
    par = dh_parameters(arm, p)
    Qf = np.zeros((Q.shape[0], N_MAX))
    Qf[:, : arm.n] = Q
    fmap = fn.map(Q.shape[0])
    args = [Qf.T] + [np.repeat(np.atleast_1d(par[k])[:, None], Q.shape[0], axis=1)
                     for k in ("a", "alpha", "d", "theta", "sigma", "conv", "tool_d")]
    return np.asarray(fmap(*args)).T
