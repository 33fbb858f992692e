"""URDF export of an arm or a chosen design, checked by loading it back with independent parsers.

The URDF written by :func:`casadi_models.urdf.write_urdf` is read by ``yourdfpy`` (FK of the
tool link) and by pinocchio (FK and, when the arm has inertial data, its C++ RNEA), and by
our own URDF importer (the general-transform path of the kinematics core); all three are
compared with the CasADi kinematics and dynamics of the arm file at the same design.
Gravity is the URDF convention (-9.81 m/s^2 along the ``world`` link's z) in pinocchio and
in the import: the exported ``world_to_base`` rotation must carry the arm file's gravity
direction for the torques to agree. The import's motors (from the ``<transmission>``
elements) are compared with the arm file's.
"""
from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from casadi_models import build_kinematics, load_arm
from casadi_models.dynamics import build_dynamics
from casadi_models.urdf import GRAVITY, load_urdf_arm, write_urdf
from pipeline.toolkit.sampling import rng_from, sample_joints


def _pinocchio(urdf: Path, gravity):
    import pinocchio as pin
    model = pin.buildModelFromUrdf(str(urdf))
    model.gravity.linear = np.asarray(gravity, float)
    return pin, model, model.createData()


def check_urdf(arm_file: str | Path, urdf_path: str | Path, *, n_random: int, tolerance_m: float,
               torque_tolerance_rel: float, seed: int, design: Mapping[str, float] | None = None,
               label: str | None = None) -> dict[str, Any]:
    """Write the URDF of ``arm_file`` at ``design`` (SI overrides; default nominal) and check it.

    Returns a JSON-ready dict: the largest FK differences (yourdfpy, pinocchio, our URDF
    import; pose entries, m) and RNEA differences (pinocchio, our URDF import; relative to
    the largest torque), each against its tolerance, and ``passed``.
    """
    import yourdfpy

    arm = load_arm(arm_file)
    p = arm.design_vector(design)
    urdf = write_urdf(arm, urdf_path, p)
    kin = build_kinematics(arm)
    rng = rng_from(seed, "urdf_check", label or arm.name)
    Q = np.vstack([np.zeros(arm.n), sample_joints(arm, n_random, rng, p)])
    T_ours = kin.fk(Q, p)
    robot = yourdfpy.URDF.load(str(urdf), load_meshes=False, build_collision_scene_graph=False)
    names = robot.actuated_joint_names
    err_yourdfpy = 0.0
    for q, T in zip(Q, T_ours):
        robot.update_cfg(dict(zip(names, q)))
        err_yourdfpy = max(err_yourdfpy, float(np.abs(robot.get_transform("tool", "base_link") - T).max()))
    back = load_urdf_arm(urdf, tip_link="tool")
    err_import = float(np.abs(build_kinematics(back).fk(Q) - T_ours).max())
    pin, model, data = _pinocchio(urdf, GRAVITY)   # the URDF convention, as any URDF user
    tool, base = model.getFrameId("tool"), model.getFrameId("base_link")
    err_pin_fk = 0.0
    for q, T in zip(Q, T_ours):
        pin.framesForwardKinematics(model, data, q)
        T_pin = data.oMf[base].inverse() * data.oMf[tool]
        err_pin_fk = max(err_pin_fk, float(np.abs(T_pin.homogeneous - T).max()))
    out: dict[str, Any] = {
        "arm": arm.name, "label": label or arm.name, "urdf": Path(urdf).name,
        "design": {k: float(v) for k, v in zip(arm.design_names, p)},
        "n_links": arm.n, "n_checked": int(len(Q)), "tolerance_m": tolerance_m,
        "fk_max_error": {"yourdfpy": err_yourdfpy, "pinocchio": err_pin_fk, "urdf_import": err_import},
        "has_inertials": arm.dynamics is not None,
    }
    ok = max(out["fk_max_error"].values()) <= tolerance_m
    if arm.dynamics is not None:
        dyn, dyn_back = build_dynamics(arm, coriolis=False), build_dynamics(back, coriolis=False)
        qd, qdd = rng.uniform(-1, 1, Q.shape), rng.uniform(-3, 3, Q.shape)
        tau = dyn.rnea(Q, qd, qdd, p)
        scale = max(1.0, float(np.abs(tau).max()))
        ref = np.array([pin.rnea(model, data, Q[k], qd[k], qdd[k]) for k in range(len(Q))])
        out["rnea_max_error_rel"] = {"pinocchio": float(np.abs(tau - ref).max()) / scale,
                                     "urdf_import": float(np.abs(dyn_back.rnea(Q, qd, qdd) - tau).max()) / scale}
        out["torque_tolerance_rel"] = torque_tolerance_rel
        out["largest_torque"] = scale
        out["total_mass_kg"] = float(sum(inertia.mass for inertia in pin_inertias(model)))
        out["gravity_import_error"] = float(np.abs(np.subtract(back.dynamics.gravity, arm.dynamics.gravity)).max())
        ok = ok and max(out["rnea_max_error_rel"].values()) <= torque_tolerance_rel
        ok = ok and out["gravity_import_error"] <= 1e-12
        if arm.dynamics.motors:
            out["motors_round_trip"] = motors_match(arm.dynamics.motors, back.dynamics.motors)
            ok = ok and out["motors_round_trip"]
    shipped = Path(arm.path).with_suffix(".urdf")
    if design is None and Path(arm.path).suffix == ".yaml" and shipped.exists():
        out["shipped_urdf"] = compare_shipped_urdf(arm, shipped, Q, rng)
        ok = ok and out["shipped_urdf"]["fk_max_error"] <= tolerance_m
        if "rnea_max_error_rel" in out["shipped_urdf"]:
            ok = ok and out["shipped_urdf"]["rnea_max_error_rel"] <= torque_tolerance_rel
    out["passed"] = bool(ok)
    return out


def compare_shipped_urdf(arm, urdf: Path, Q: np.ndarray, rng: np.random.Generator) -> dict[str, Any]:
    """A URDF shipped beside the arm file (e.g. arms/panda.urdf, written in the manufacturer's
    joint frames) loaded as a general-transform arm: its FK and RNEA against the DH arm file."""
    general = load_urdf_arm(urdf)
    if general.n != arm.n:
        raise ValueError(f"{urdf}: {general.n} joints, arm file {arm.path} has {arm.n}")
    out: dict[str, Any] = {"urdf": urdf.name, "convention": general.convention,
                           "fk_max_error": float(np.abs(build_kinematics(general).fk(Q) - build_kinematics(arm).fk(Q)).max())}
    if arm.dynamics is not None and general.dynamics is not None:
        qd, qdd = rng.uniform(-1, 1, Q.shape), rng.uniform(-3, 3, Q.shape)
        general = replace(general, dynamics=replace(general.dynamics, gravity=arm.dynamics.gravity))
        tau = build_dynamics(arm, coriolis=False).rnea(Q, qd, qdd)
        err = np.abs(build_dynamics(general, coriolis=False).rnea(Q, qd, qdd) - tau).max()
        out["rnea_max_error_rel"] = float(err) / max(1.0, float(np.abs(tau).max()))
    return out


def motors_match(ours, back, rel: float = 1e-9) -> bool:
    """Whether the URDF import's motors equal the arm file's (gear, torques, speed, rotor inertia, friction)."""
    if back is None or len(back) != len(ours):
        return False
    fields = ("gear_ratio", "rated_torque", "peak_torque", "max_speed", "rotor_inertia", "viscous", "coulomb")
    return all(abs(getattr(a, f) - getattr(b, f)) <= rel * max(1.0, abs(getattr(a, f)))
               for a, b in zip(ours, back) for f in fields)


def pin_inertias(model) -> list:
    """Inertias of the moving bodies of a pinocchio model (the universe excluded)."""
    return list(model.inertias)[1:]


def chosen_design(study: str, data: Mapping[str, Any], arm=None) -> dict[str, float]:
    """The chosen design (SI, by design-variable name) from a study's design file.

    ``tomato_harvest``: optimum.json ``chosen`` d1, d3, d5, d7 [mm]; ``tomato_prune``:
    optimise.json ``design_m`` [d1max, d4max] [m]; ``codesign``: a case's optimum.json
    ``chosen`` row, ``<variable>_mm`` for every design variable of ``arm``.
    """
    if study == "codesign":
        if arm is None:
            raise ValueError("chosen_design('codesign', ...) needs the case's arm")
        return {n: float(data["chosen"][f"{n}_mm"]) * 1e-3 for n in arm.design_names}
    if study == "tomato_harvest":
        return {k: float(data["chosen"][k]) * 1e-3 for k in ("d1", "d3", "d5", "d7")}
    if study == "tomato_prune":
        d1max, d4max = data["design_m"]
        return {"d1max": float(d1max), "d4max": float(d4max)}
    raise ValueError(f"no chosen-design reader for study {study!r}; known: tomato_harvest, tomato_prune, codesign")

