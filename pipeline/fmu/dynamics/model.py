"""The arm_dynamics FMU: settings, variables, parameter values and the build of one arm.

The value-reference layout mirrors ``fmus/arm_dynamics/model.h`` (100 * group + index).
:func:`dynamics_parameters` is the one place where an arm file (its motors), a design
vector and the controller settings become FMU parameter values; the build writes them
as start values and the torque check passes them again as ``start_values`` (so a
manifest's design applies without a rebuild). :func:`dynamics_bounds` gives the ``min``/``max``
of each Real parameter from the arm file (design box, joint ranges, positive motor data);
``controller`` is an Enumeration (type ``Controller``, :data:`CONTROLLER_ITEMS`).
"""
from __future__ import annotations

import tempfile
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from casadi_models.arm import Arm
from casadi_models.arm_files import load_arm
from pipeline.fmu.build import model_identifier, package_fmu
from pipeline.fmu.dynamics.codegen import ARM_HEADER, GEN_NAME, generate_dynamics_c
from pipeline.fmu.servo.model import (H_MAX_FLOOR, MAX_SUBSTEPS, POSE_NAMES, UNITS as SERVO_UNITS, _var, design_range,
                                      joint_range_envelope, joint_unit, pose_description)

MODEL = "arm_dynamics"
ROOT = Path(__file__).resolve().parents[3]
SOURCE_DIR = ROOT / "fmus" / MODEL
MODEL_SOURCES = ("model.h", "model.c")
GENERATED = (f"{GEN_NAME}.c", f"{GEN_NAME}.h", ARM_HEADER)
G = dict(q_ref=1, qd_ref=2, qdd_ref=3, q=4, qd=5, qdd=6, tau=7, tau_cmd=8, load=9, motor_torque=10,
         motor_speed=11, sat_time=12, tau_sat=13, speed_limit=14, omega=20, zeta=21, tau_peak=22,
         max_speed=23, gear_ratio=24, rotor_inertia=25, viscous=26, coulomb=27, q_start=28, qd_start=29,
         design=30, pose=40)
TIME_VR = 99
CONTROLLERS = {"passive": 0, "computed_torque": 1, "pd_gravity": 2}
# The Enumeration type of `controller` (TypeDefinitions of the model description).
CONTROLLER_ITEMS = (
    ("passive", 0, "no control: tau = 0, the arm moves under gravity, its motors' reflected inertia and friction"),
    ("computed_torque", 1, "computed torque: tau = M(q) v + h(q, qd) + friction, v = qdd_ref + kd e_d + kp e"),
    ("pd_gravity", 2, "PD + gravity: tau = M_ii(q_start) (kp e + kd e_d) + g(q), constant gains"),
)
TYPE_DEFINITIONS = [{"name": "Controller", "description": "controller of the arm_dynamics FMU",
                     "items": [dict(name=n, value=v, description=d) for n, v, d in CONTROLLER_ITEMS]}]
FLAGS = ("tau_sat", "speed_limit")
SIGNALS = ("q", "qd", "qdd", "tau", "tau_cmd", "load", "motor_torque", "motor_speed", "sat_time")
UNITS = {**SERVO_UNITS,
         "N": {"kg": 1, "m": 1, "s": -2}, "N.m": {"kg": 1, "m": 2, "s": -2},
         "N.s/m": {"kg": 1, "s": -1}, "N.m.s/rad": {"kg": 1, "m": 2, "s": -1, "rad": -1},
         "kg.m2": {"kg": 1, "m": 2}, "rad/m": {"rad": 1, "m": -1}}


@dataclass(frozen=True)
class DynamicsSettings:
    """Controller of the dynamics FMU (SI units).

    ``controller``: ``computed_torque``, ``pd_gravity`` or ``passive``; ``omega`` the
    closed-loop natural frequency [rad/s] and ``zeta`` the damping ratio of the error
    dynamics (computed torque: kp = omega^2, kd = 2 zeta omega; PD + gravity: the same
    gains times M_ii(q_start)); ``h_max`` the largest internal RK4 step [s].
    """

    controller: str
    omega: float
    zeta: float
    h_max: float

    def __post_init__(self) -> None:
        if self.controller not in CONTROLLERS:
            raise ValueError(f"controller {self.controller!r}; allowed: {list(CONTROLLERS)}")

    @classmethod
    def from_config(cls, section: dict[str, Any]) -> "DynamicsSettings":
        """From the validated ``fmu_check`` config section (its ``dynamics`` block)."""
        d = section["dynamics"]
        return cls(controller=d["controller"], omega=d["natural_frequency_rad_s"], zeta=d["damping_ratio"],
                   h_max=d["internal_step_s"])

    def with_controller(self, controller: str) -> "DynamicsSettings":
        return replace(self, controller=controller)


def _fmt(x: float | int) -> str:
    return str(x) if isinstance(x, int) else repr(float(x))


def dynamics_bounds(arm: Arm) -> dict[str, tuple[float, float]]:
    """(min, max) of the dynamics FMU's Real parameters, by name, from the arm file.

    Design variables: the design box (widened to the arm file's own value if outside,
    :func:`pipeline.fmu.servo.model.design_range`); initial positions: the joint ranges (their envelope
    over the box); controller gains, peak torque, speed and gear ratio positive (min 0: the
    FMU refuses 0 with its own message); rotor inertia and friction >= 0; ``h_max`` at least
    :data:`pipeline.fmu.servo.model.H_MAX_FLOOR`.
    """
    out: dict[str, tuple[float, float]] = {"h_max": (H_MAX_FLOOR, np.inf)}
    out.update({name: design_range(v) for name, v in zip(design_names(arm), arm.design_variables)})
    lo, hi = joint_range_envelope(arm)
    for i in range(arm.n):
        k = i + 1
        out[f"q{k}_start"] = (float(lo[i]), float(hi[i]))
        for name in ("omega", "zeta", "tau_peak", "max_speed", "gear_ratio", "rotor_inertia", "viscous", "coulomb"):
            out[f"{name}{k}"] = (0.0, np.inf)
    return out


def design_names(arm: Arm) -> list[str]:
    """FMU parameter name of each design variable, ``p_<name>``."""
    return [f"p_{v.name}" for v in arm.design_variables]


def dynamics_parameters(arm: Arm, settings: DynamicsSettings, p: np.ndarray | None = None,
                        q0: np.ndarray | None = None, qd0: np.ndarray | None = None,
                        friction: bool = True) -> dict[str, float | int]:
    """FMU parameter values by variable name for ``arm`` at design ``p`` (default the arm's p0).

    Motors (gear ratio, peak torque, maximum speed, rotor inertia, friction) are the arm
    file's; ``friction=False`` sets viscous and Coulomb friction to zero. ``q0``, ``qd0``
    (n,) are the initial joint positions and velocities (default zero).
    """
    if arm.dynamics is None or not arm.dynamics.motors:
        raise ValueError(f"arm {arm.name}: no motors in its dynamics block")
    pv = arm.p0 if p is None else arm.design_vector(p)
    q0 = np.zeros(arm.n) if q0 is None else np.asarray(q0, dtype=float)
    qd0 = np.zeros(arm.n) if qd0 is None else np.asarray(qd0, dtype=float)
    out: dict[str, float | int] = {"controller": CONTROLLERS[settings.controller], "h_max": settings.h_max}
    out.update({name: float(v) for name, v in zip(design_names(arm), pv)})
    for i, m in enumerate(arm.dynamics.motors):
        k = i + 1
        out.update({f"omega{k}": settings.omega, f"zeta{k}": settings.zeta, f"tau_peak{k}": m.peak_torque,
                    f"max_speed{k}": m.max_speed, f"gear_ratio{k}": m.gear_ratio,
                    f"rotor_inertia{k}": m.rotor_inertia, f"viscous{k}": m.viscous if friction else 0.0,
                    f"coulomb{k}": m.coulomb if friction else 0.0, f"q{k}_start": q0[i], f"qd{k}_start": qd0[i]})
    return {k: (v if isinstance(v, int) else float(v)) for k, v in out.items()}


# _var (pipeline.fmu.servo.model): no output depends directly on an input; outputs are computed in
# doStep (or at initialisation) from the state, as in arm_servo.


def _joint_units(arm: Arm, i: int) -> dict[str, str | None]:
    P = arm.joints[i].type == "P"
    u = joint_unit(arm, i)
    return {"q": u, "qd": f"{u}/s", "qdd": f"{u}/s2", "tau": "N" if P else "N.m",
            "viscous": "N.s/m" if P else "N.m.s/rad", "gear": "rad/m" if P else None}


def variables(arm: Arm, params: dict[str, float | int]) -> list[dict[str, Any]]:
    """All scalar variables of the model description, in index order."""
    bounds = dynamics_bounds(arm)
    par = lambda name, vr, type_, desc, unit=None: _var(  # noqa: E731
        name, vr, "parameter", "fixed", type_, desc, unit, _fmt(params[name]), "exact", bounds.get(name))
    out = [_var("controller", 0, "parameter", "fixed", "Enumeration", "controller (type Controller): passive, "
                "computed_torque or pd_gravity", None, _fmt(params["controller"]), "exact", declared_type="Controller"),
           par("h_max", 1, "Real", f"largest internal RK4 step (at least {H_MAX_FLOOR:g} s; a doStep needing more than "
               f"{MAX_SUBSTEPS} internal steps is refused)", "s")]
    for e, (dv, name) in enumerate(zip(arm.design_variables, design_names(arm))):
        out.append(par(name, 100 * G["design"] + e, "Real", f"design variable {dv.name} of arm {arm.name} (design "
                       f"box [{dv.lower:g}, {dv.upper:g}], nominal {dv.value:g}, SI)", "m" if dv.kind == "length" else "rad"))
    for i in range(arm.n):
        k, u = i + 1, _joint_units(arm, i)
        out_var = lambda name, g, desc, unit=None: _var(  # noqa: E731
            name, 100 * G[g] + i, "output", "continuous", "Real", desc, unit)
        out += [
            _var(f"q{k}_ref", 100 * G["q_ref"] + i, "input", "continuous", "Real", f"reference position of joint {k}", u["q"], "0.0"),
            _var(f"qd{k}_ref", 100 * G["qd_ref"] + i, "input", "continuous", "Real", f"reference velocity of joint {k}", u["qd"], "0.0"),
            _var(f"qdd{k}_ref", 100 * G["qdd_ref"] + i, "input", "continuous", "Real", f"reference acceleration of joint {k}", u["qdd"], "0.0"),
            out_var(f"q{k}", "q", f"position of joint {k}", u["q"]),
            out_var(f"qd{k}", "qd", f"velocity of joint {k}", u["qd"]),
            out_var(f"qdd{k}", "qdd", f"acceleration of joint {k}", u["qdd"]),
            out_var(f"tau{k}", "tau", f"applied joint torque (force) of joint {k}, after saturation", u["tau"]),
            out_var(f"tau_cmd{k}", "tau_cmd", f"controller's torque demand of joint {k}, before saturation", u["tau"]),
            out_var(f"load{k}", "load", f"largest |tau_cmd{k}| / tau_peak{k} during the last step (motor load as a "
                    "fraction of its peak torque)"),
            out_var(f"motor_torque{k}", "motor_torque", f"motor torque of joint {k}: tau{k} / gear_ratio{k}", "N.m"),
            out_var(f"motor_speed{k}", "motor_speed", f"motor speed of joint {k}: gear_ratio{k} * qd{k}", "rad/s"),
            out_var(f"sat_time{k}", "sat_time", f"first time joint {k}'s torque saturated since initialisation; "
                    "-1 (not a time) while it has not saturated", "s"),
            _var(f"tau_sat{k}", 100 * G["tau_sat"] + i, "output", "discrete", "Boolean",
                 f"joint {k}'s torque demand beyond +-tau_peak{k} during the last step"),
            _var(f"speed_limit{k}", 100 * G["speed_limit"] + i, "output", "discrete", "Boolean",
                 f"|qd{k}| > max_speed{k} (motor speed beyond its maximum) during the last step"),
            par(f"omega{k}", 100 * G["omega"] + i, "Real", f"closed-loop natural frequency of joint {k}", "rad/s"),
            par(f"zeta{k}", 100 * G["zeta"] + i, "Real", f"damping ratio of joint {k}"),
            par(f"tau_peak{k}", 100 * G["tau_peak"] + i, "Real", f"peak torque of joint {k} (joint side)", u["tau"]),
            par(f"max_speed{k}", 100 * G["max_speed"] + i, "Real", f"maximum speed of joint {k} (joint side)", u["qd"]),
            par(f"gear_ratio{k}", 100 * G["gear_ratio"] + i, "Real", f"gear ratio of joint {k}: motor turns per joint "
                "turn (rad per m for a prismatic joint)", u["gear"]),
            par(f"rotor_inertia{k}", 100 * G["rotor_inertia"] + i, "Real", f"rotor inertia of joint {k}'s motor "
                "(motor side; reflected as gear_ratio^2 * rotor_inertia)", "kg.m2"),
            par(f"viscous{k}", 100 * G["viscous"] + i, "Real", f"viscous friction of joint {k} (joint side)", u["viscous"]),
            par(f"coulomb{k}", 100 * G["coulomb"] + i, "Real", f"Coulomb friction of joint {k} (joint side)", u["tau"]),
            par(f"q{k}_start", 100 * G["q_start"] + i, "Real", f"initial position of joint {k}", u["q"]),
            par(f"qd{k}_start", 100 * G["qd_start"] + i, "Real", f"initial velocity of joint {k}", u["qd"]),
        ]
    for e, name in enumerate(POSE_NAMES):
        out.append(_var(name, 100 * G["pose"] + e, "output", "continuous", "Real", pose_description(e),
                        "m" if e < 3 else None))
    return out


def arm_description(arm: Arm) -> str:
    """The model description's one-line description of an arm's dynamics FMU."""
    kinds = "".join(j.type for j in arm.joints)
    g = arm.dynamics.gravity
    return (f"Rigid-body dynamics of the {arm.name} arm ({arm.n} joints {kinds}, gravity "
            f"({g[0]:g}, {g[1]:g}, {g[2]:g}) m/s2 in the base frame) with a passive (no torque), computed-torque or "
            "PD + gravity controller and motor torque saturation; M, h, g and tool pose from CasADi-generated C")


def build_dynamics_fmu(arm: Arm | str, out: str | Path, settings: DynamicsSettings, *, step_size: float = 0.01,
                       stop_time: float = 1.0, source_dir: str | Path = SOURCE_DIR,
                       gen_dir: str | Path | None = None, fmi_version: int = 2) -> Path:
    """Build ``out`` (FMI ``fmi_version``.0 Co-Simulation, identifier ``arm_dynamics_<arm>``) for ``arm``.

    ``gen_dir`` holds the arm's generated C (:func:`generate_dynamics_c`; generated here
    when None). Start values are :func:`dynamics_parameters` of the arm at its p0.
    """
    arm = load_arm(arm) if isinstance(arm, str) else arm
    source_dir, out = Path(source_dir), Path(out)
    with tempfile.TemporaryDirectory(prefix="arm_dynamics_gen_") as tmp:
        if gen_dir is None:
            gen_dir = tmp
            generate_dynamics_c(arm, gen_dir)
        files = {f: source_dir / f for f in MODEL_SOURCES}
        files.update({f: Path(gen_dir) / f for f in GENERATED})
        params = dynamics_parameters(arm, settings)
        package_fmu(out, fmi_version=fmi_version, identifier=model_identifier(arm.name, MODEL),
                    description=arm_description(arm), var=variables(arm, params), model_files=files,
                    step_size=step_size, stop_time=stop_time, model_dir=source_dir, units=UNITS,
                    type_definitions=TYPE_DEFINITIONS,
                    time_vr=TIME_VR, doc_context={"arm": arm, "settings": settings,
                                                  "motors": arm.dynamics.motors})
    return out
