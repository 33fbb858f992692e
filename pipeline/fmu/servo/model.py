"""The arm_servo FMU's variables: names, value references, units and parameter values.

The value-reference layout mirrors ``fmus/arm_servo/model.h`` (100 * group + index).
:func:`fmu_parameters` is the one place where an arm file, a design vector and the
servo settings become FMU parameter values; the build writes them as start values and
the check passes them again as ``start_values`` (so a manifest's design applies).
The structural settings (``n_joints``, ``convention``, ``type<k>``, :func:`structural_constants`)
are constants of the FMU, not parameters: an importer can read but not set them.
:func:`parameter_bounds` gives the ``min``/``max`` of each Real parameter from the arm file
(design box, joint ranges); the FMU refuses values outside them when initialisation ends.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from casadi_models.arm import Arm
from pipeline.fmu.servo.codegen import CONVENTION_CODE, N_MAX, TYPE_CODE, dh_parameters

# Groups of model.h.
G = dict(q_ref=1, qd_ref=2, qdd_ref=3, q=4, qd=5, qdd=6, pos_limit=7, vel_limit=8, acc_limit=9,
         type=10, a=11, alpha=12, d=13, theta=14, lower=15, upper=16, kp=17, kv=18, v_max=19,
         a_max=20, q_start=21, qd_start=22, pose=30)
TIME_VR = 99  # the independent variable (FMI 3.0 lists it; VR_TIME in model.h)
POSE_NAMES = ("tool_x", "tool_y", "tool_z", "tool_R11", "tool_R21", "tool_R31",
              "tool_R12", "tool_R22", "tool_R32", "tool_R13", "tool_R23", "tool_R33")
FLAGS = ("pos_limit", "vel_limit", "acc_limit")
# Work bounds of fmus/common/model_api.h (FMU_H_MAX_FLOOR, FMU_MAX_SUBSTEPS): h_max's min attribute.
H_MAX_FLOOR = 1e-9
MAX_SUBSTEPS = 100000
AXES = "xyz"


def pose_description(e: int) -> str:
    """Description of tool pose output ``e`` (0..11): position, then R column by column."""
    if e < 3:
        return f"tool position {AXES[e]} in the base frame"
    r, c = (e - 3) % 3, (e - 3) // 3
    return (f"tool rotation matrix entry R{r + 1}{c + 1}: {AXES[r]} component (base frame) of the tool frame's "
            f"{AXES[c]} axis")
UNITS = {
    "rad": {"rad": 1}, "m": {"m": 1}, "s": {"s": 1}, "1/s": {"s": -1},
    "rad/s": {"rad": 1, "s": -1}, "m/s": {"m": 1, "s": -1},
    "rad/s2": {"rad": 1, "s": -2}, "m/s2": {"m": 1, "s": -2},
}


@dataclass(frozen=True)
class ServoSettings:
    """Servo gains and limits shared by all joints of one type (SI units).

    ``kp`` position-loop gain [1/s], ``kv`` velocity-loop gain [1/s]; velocity and
    acceleration limits of revolute (rad/s, rad/s^2) and prismatic (m/s, m/s^2) joints;
    ``h_max`` the FMU's largest internal RK4 step [s].
    """

    kp: float
    kv: float
    v_max_revolute: float
    a_max_revolute: float
    v_max_prismatic: float
    a_max_prismatic: float
    h_max: float

    @classmethod
    def from_config(cls, section: dict[str, Any]) -> "ServoSettings":
        """From the validated ``fmu_check`` config section."""
        s, lim = section["servo"], section["limits"]
        return cls(kp=s["kp_per_s"], kv=s["kv_per_s"], h_max=s["internal_step_s"],
                   v_max_revolute=lim["revolute"]["velocity"], a_max_revolute=lim["revolute"]["acceleration"],
                   v_max_prismatic=lim["prismatic"]["velocity"], a_max_prismatic=lim["prismatic"]["acceleration"])

    def limits(self, arm: Arm) -> tuple[np.ndarray, np.ndarray]:
        """Per-joint velocity and acceleration limits (n,) of ``arm``."""
        P = np.array([j.type == "P" for j in arm.joints])
        return (np.where(P, self.v_max_prismatic, self.v_max_revolute),
                np.where(P, self.a_max_prismatic, self.a_max_revolute))


def pose_rows(T: np.ndarray) -> np.ndarray:
    """Tool poses (N, 4, 4) as FMU pose rows (N, 12): position [m], then R column by column."""
    return np.concatenate([T[:, :3, 3], T[:, :3, :3].transpose(0, 2, 1).reshape(-1, 9)], axis=1)


def joint_unit(arm: Arm, i: int) -> str:
    """``rad`` for a revolute joint, ``m`` for a prismatic one (0-based ``i``)."""
    return "m" if arm.joints[i].type == "P" else "rad"


def structural_constants(arm: Arm) -> dict[str, int]:
    """The FMU's structural settings (constants): joint count, DH convention, joint types."""
    out = {"n_joints": arm.n, "convention": CONVENTION_CODE[arm.convention]}
    out.update({f"type{i + 1}": TYPE_CODE[j.type] for i, j in enumerate(arm.joints)})
    return {k: int(v) for k, v in out.items()}


def design_range(v) -> tuple[float, float]:
    """[min, max] of a design variable: its box, widened to its own value when the arm file states
    one outside (tomato7's published d7 = 400.3 mm against the box 275..300 mm)."""
    return min(float(v.lower), float(v.value)), max(float(v.upper), float(v.value))


def entry_range(arm: Arm, entry) -> tuple[float, float] | None:
    """[min, max] of an arm-file table entry over the design box, or None if it is a fixed number."""
    if isinstance(entry, str):
        return design_range(arm.design_variables[arm.design_names.index(entry)])
    return None


def joint_range_envelope(arm: Arm) -> tuple[np.ndarray, np.ndarray]:
    """Lowest lower and highest upper joint limit (n,) of ``arm`` over its design box."""
    lo = [entry_range(arm, j.lower)[0] if entry_range(arm, j.lower) else arm.resolve(j.lower) for j in arm.joints]
    hi = [entry_range(arm, j.upper)[1] if entry_range(arm, j.upper) else arm.resolve(j.upper) for j in arm.joints]
    return np.array(lo, float), np.array(hi, float)


def parameter_bounds(arm: Arm) -> dict[str, tuple[float, float]]:
    """(min, max) of the servo FMU's Real parameters, by name, from the arm file.

    DH entries and joint limits that are design variables range over the design box;
    the initial positions over the joint ranges (their envelope over the box); gains and
    limits are positive (min 0, the FMU refuses 0 with its own message); ``h_max`` at least
    :data:`H_MAX_FLOOR`.
    """
    out: dict[str, tuple[float, float]] = {"h_max": (H_MAX_FLOOR, np.inf)}
    lo, hi = joint_range_envelope(arm)
    for i, j in enumerate(arm.joints):
        k = i + 1
        for name in ("a", "alpha", "d", "theta", "lower", "upper"):
            r = entry_range(arm, getattr(j, name))
            if r is not None:
                out[f"{name}{k}"] = r
        out[f"q{k}_start"] = (float(lo[i]), float(hi[i]))
        for name in ("kp", "kv", "v_max", "a_max"):
            out[f"{name}{k}"] = (0.0, np.inf)
    return out


def fmu_parameters(arm: Arm, servo: ServoSettings, p: np.ndarray | None = None,
                   q0: np.ndarray | None = None, qd0: np.ndarray | None = None) -> dict[str, float | int]:
    """FMU parameter values by variable name for ``arm`` at design ``p``.

    ``q0``, ``qd0`` (n,) are the initial joint positions and velocities (default zero).
    """
    dh = dh_parameters(arm, p)
    lo, hi = arm.joint_limits(arm.p0 if p is None else arm.design_vector(p))
    vmax, amax = servo.limits(arm)
    q0 = np.zeros(arm.n) if q0 is None else np.asarray(q0, dtype=float)
    qd0 = np.zeros(arm.n) if qd0 is None else np.asarray(qd0, dtype=float)
    out: dict[str, float | int] = {"tool_d": float(dh["tool_d"]), "h_max": servo.h_max}
    for i in range(arm.n):
        k = i + 1
        for name in ("a", "alpha", "d", "theta"):
            out[f"{name}{k}"] = float(dh[name][i])
        out.update({f"lower{k}": lo[i], f"upper{k}": hi[i], f"kp{k}": servo.kp, f"kv{k}": servo.kv,
                    f"v_max{k}": vmax[i], f"a_max{k}": amax[i], f"q{k}_start": q0[i], f"qd{k}_start": qd0[i]})
    return {k: (v if isinstance(v, int) else float(v)) for k, v in out.items()}


def _var(name, vr, causality, variability, type_, description, unit=None, start=None, initial=None,
         bounds=None, declared_type=None):
    # depends: the inputs an output depends on directly. None here: every output is computed
    # in doStep (or at initialisation) from the state, so setting an input changes no output
    # until the next step (co-simulation without direct feedthrough).
    lo, hi = bounds if bounds is not None else (None, None)
    return dict(name=name, vr=vr, causality=causality, variability=variability, type=type_,
                description=description, unit=unit, start=start, initial=initial,
                depends=[] if causality == "output" else None,
                min=None if lo is None or not np.isfinite(lo) else _fmt(float(lo)),
                max=None if hi is None or not np.isfinite(hi) else _fmt(float(hi)),
                declared_type=declared_type)


def _fmt(x: float | int) -> str:
    return str(x) if isinstance(x, int) else repr(float(x))


def constant(name: str, vr: int, value: int, description: str) -> dict[str, Any]:
    """A structural setting: causality local, variability constant (read only)."""
    return _var(name, vr, "local", "constant", "Integer", description, None, _fmt(int(value)), "exact")


def variables(arm: Arm, params: dict[str, float | int]) -> list[dict[str, Any]]:
    """All scalar variables of the model description, in index order."""
    if arm.n > N_MAX:
        raise ValueError(f"arm {arm.name}: {arm.n} joints; arm_servo supports at most {N_MAX}")
    bounds = parameter_bounds(arm)
    const = structural_constants(arm)
    par = lambda name, vr, type_, desc, unit=None: _var(  # noqa: E731
        name, vr, "parameter", "fixed", type_, desc, unit, _fmt(params[name]), "exact", bounds.get(name))
    out = [constant("n_joints", 0, const["n_joints"], f"number of joints (structural: {arm.n} for arm {arm.name})"),
           constant("convention", 1, const["convention"], "DH convention: 0 standard, 1 modified (Craig); "
                    f"structural ({arm.convention} for arm {arm.name})"),
           par("tool_d", 2, "Real", "tool offset along the last joint's z axis", "m"),
           par("h_max", 3, "Real", f"largest internal RK4 step (at least {H_MAX_FLOOR:g} s; a doStep needing more than "
               f"{MAX_SUBSTEPS} internal steps is refused)", "s")]
    for i in range(arm.n):
        k, u = i + 1, joint_unit(arm, i)
        out += [
            _var(f"q{k}_ref", 100 * G["q_ref"] + i, "input", "continuous", "Real", f"reference position of joint {k}", u, "0.0"),
            _var(f"qd{k}_ref", 100 * G["qd_ref"] + i, "input", "continuous", "Real", f"reference velocity of joint {k}", f"{u}/s", "0.0"),
            _var(f"qdd{k}_ref", 100 * G["qdd_ref"] + i, "input", "continuous", "Real", f"reference acceleration of joint {k}", f"{u}/s2", "0.0"),
            _var(f"q{k}", 100 * G["q"] + i, "output", "continuous", "Real", f"position of joint {k}", u),
            _var(f"qd{k}", 100 * G["qd"] + i, "output", "continuous", "Real", f"velocity of joint {k}", f"{u}/s"),
            _var(f"qdd{k}", 100 * G["qdd"] + i, "output", "continuous", "Real", f"acceleration of joint {k}", f"{u}/s2"),
            _var(f"pos_limit{k}", 100 * G["pos_limit"] + i, "output", "discrete", "Boolean", f"joint {k} outside [lower{k}, upper{k}] during the last step"),
            _var(f"vel_limit{k}", 100 * G["vel_limit"] + i, "output", "discrete", "Boolean", f"joint {k} velocity command saturated or |qd{k}| > v_max{k} during the last step"),
            _var(f"acc_limit{k}", 100 * G["acc_limit"] + i, "output", "discrete", "Boolean", f"joint {k} acceleration saturated at a_max{k} during the last step"),
            constant(f"type{k}", 100 * G["type"] + i, const[f"type{k}"], f"joint {k} type: 0 revolute, 1 prismatic "
                     f"(structural: {'prismatic' if arm.joints[i].type == 'P' else 'revolute'}, unit {u})"),
            par(f"a{k}", 100 * G["a"] + i, "Real", f"DH a of row {k}", "m"),
            par(f"alpha{k}", 100 * G["alpha"] + i, "Real", f"DH alpha of row {k}", "rad"),
            par(f"d{k}", 100 * G["d"] + i, "Real", f"DH d (offset) of row {k}", "m"),
            par(f"theta{k}", 100 * G["theta"] + i, "Real", f"DH theta (offset) of row {k}", "rad"),
            par(f"lower{k}", 100 * G["lower"] + i, "Real", f"lower limit of joint {k}", u),
            par(f"upper{k}", 100 * G["upper"] + i, "Real", f"upper limit of joint {k}", u),
            par(f"kp{k}", 100 * G["kp"] + i, "Real", f"position-loop gain of joint {k}", "1/s"),
            par(f"kv{k}", 100 * G["kv"] + i, "Real", f"velocity-loop gain of joint {k}", "1/s"),
            par(f"v_max{k}", 100 * G["v_max"] + i, "Real", f"velocity limit of joint {k}", f"{u}/s"),
            par(f"a_max{k}", 100 * G["a_max"] + i, "Real", f"acceleration limit of joint {k}", f"{u}/s2"),
            par(f"q{k}_start", 100 * G["q_start"] + i, "Real", f"initial position of joint {k}", u),
            par(f"qd{k}_start", 100 * G["qd_start"] + i, "Real", f"initial velocity of joint {k}", f"{u}/s"),
        ]
    for e, name in enumerate(POSE_NAMES):
        out.append(_var(name, 100 * G["pose"] + e, "output", "continuous", "Real", pose_description(e),
                        "m" if e < 3 else None))
    return out
