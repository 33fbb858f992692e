"""Verification of a built FMU: fmpy validation and the FMU Manipulation Toolbox's
``fmutool -check`` (FMI 2.0 and 3.0), FK against the pipeline's FK, and the stored
reference result (FMU and a fresh scipy integration against it)."""
from __future__ import annotations

import logging
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from fmpy.validation import validate_fmu

from casadi_models import build_kinematics, load_arm
from pipeline.fmu.servo.model import POSE_NAMES, ServoSettings, fmu_parameters, pose_rows
from pipeline.fmu.servo.reference import (REFERENCE_CASE, TOLERANCE, ReferenceCase, compare, compute_reference,
                                    read_reference)
from pipeline.fmu.simulate import ServoFMU, SimResult
from pipeline.toolkit.sampling import rng_from, sample_joints
from pipeline.toolkit.trajectory import joint_arrays

log = logging.getLogger("pipeline.fmu.servo.verify")


def fmu_poses(fmu: ServoFMU, arm_name: str, Q: np.ndarray, p: np.ndarray, servo: ServoSettings,
              step: float = 1e-3) -> np.ndarray:
    """Tool poses (N, 12) the FMU reports at initialisation for postures ``Q`` (N, n) and design ``p``."""
    arm = load_arm(arm_name)
    out = np.zeros((Q.shape[0], 12))
    t = np.array([0.0, step])
    for k, q in enumerate(Q):
        hold = np.repeat(q[None, :], 2, axis=0)
        sim = fmu.simulate(t, hold, np.zeros_like(hold), np.zeros_like(hold),
                           fmu_parameters(arm, servo, p, q0=q), step)
        if not sim.ok:
            raise RuntimeError(f"FMU failed at posture {q.tolist()}: {sim.message}")
        out[k] = sim.pose[0]
    return out


def verify_fk(fmu: ServoFMU, arm_name: str, servo: ServoSettings, n: int, seed: int) -> float:
    """Largest |FMU pose - kin.fk pose| entry over ``n`` seeded random postures and design corners [m or 1]."""
    arm = load_arm(arm_name)
    kin = build_kinematics(arm)
    rng = rng_from(seed, "fmu_verify_fk", arm.name)
    lo, hi = arm.design_bounds
    designs = [arm.p0] + ([lo, hi] if lo.size else [])
    worst = 0.0
    for p in designs:
        Q = sample_joints(arm, n, rng, p)
        ref = pose_rows(kin.fk(Q, p))
        worst = max(worst, float(np.abs(fmu_poses(fmu, arm_name, Q, p, servo) - ref).max()))
    return worst


def result_frame(sim: SimResult) -> pd.DataFrame:
    """A simulation as a reference-result table (time, q.., qd.., tool pose)."""
    n = sim.q.shape[1]
    cols = {"time": sim.t}
    cols.update({f"q{i + 1}": sim.q[:, i] for i in range(n)})
    cols.update({f"qd{i + 1}": sim.qd[:, i] for i in range(n)})
    cols.update({name: sim.pose[:, e] for e, name in enumerate(POSE_NAMES)})
    return pd.DataFrame(cols)


def simulate_reference(fmu: ServoFMU, case: ReferenceCase = REFERENCE_CASE) -> pd.DataFrame:
    """The FMU's result for the stored reference input."""
    df, _ = read_reference()
    t, q, qd, qdd = joint_arrays(df)
    sim = fmu.simulate(t, q, qd, qdd, fmu_parameters(load_arm(case.arm), case.servo, q0=q[0], qd0=qd[0]), case.step)
    if not sim.ok:
        raise RuntimeError(f"FMU failed on the reference input: {sim.message}")
    return result_frame(sim)


def verify_reference(fmu: ServoFMU, case: ReferenceCase = REFERENCE_CASE) -> tuple[dict[str, Any], pd.DataFrame]:
    """FMU vs stored reference and fresh scipy vs stored reference; returns (record, FMU result)."""
    _, ref = read_reference()
    sim = simulate_reference(fmu, case)
    fmu_diff = compare(sim, ref)
    scipy_diff = compare(compute_reference(case)[1], ref)
    passed = all(fmu_diff[k] <= TOLERANCE[k] and scipy_diff[k] <= TOLERANCE[k] for k in TOLERANCE)
    return {"arm": case.arm, "tolerance": TOLERANCE, "fmu_vs_reference": fmu_diff,
            "scipy_vs_reference": scipy_diff, "passed": bool(passed)}, sim


def fmutool_check(fmu_path: str | Path, timeout_s: float = 300.0) -> dict[str, Any]:
    """``fmutool -input FMU -check`` (package fmu-manipulation-toolbox): passed and its error lines."""
    exe = Path(sys.executable).parent / "fmutool"
    exe = str(exe) if exe.exists() else shutil.which("fmutool")
    if exe is None:
        raise RuntimeError("fmutool not found: install fmu-manipulation-toolbox (pyproject.toml)")
    res = subprocess.run([exe, "-input", str(fmu_path), "-check"], capture_output=True, text=True, timeout=timeout_s)
    lines = (res.stdout + res.stderr).splitlines()
    errors = [ln.strip() for ln in lines if ln.startswith(("ERROR", "CRITICAL", "FATAL"))]
    return {"passed": res.returncode == 0 and not errors, "exit_code": res.returncode, "errors": errors}


def verify_fmu(fmu_path: str | Path, arm_name: str, servo: ServoSettings, n_fk: int, seed: int,
               fk_tolerance: float, fmu3_path: str | Path | None = None) -> dict[str, Any]:
    """fmpy validation, ``fmutool -check`` and the FK comparison of one built FMU (and of its
    FMI 3.0 twin ``fmu3_path``, whose poses must equal the FMI 2.0 ones), as a JSON-ready record."""
    problems = validate_fmu(str(fmu_path))
    with ServoFMU(fmu_path) as fmu:
        fk_err = verify_fk(fmu, arm_name, servo, n_fk, seed)
    rec = {"arm": arm_name, "fmu": str(fmu_path), "validate_fmu_problems": problems,
           "fk_max_error": fk_err, "fk_tolerance": fk_tolerance, "fk_postures_per_design": n_fk,
           "fmutool_check": fmutool_check(fmu_path)}
    ok = not problems and fk_err <= fk_tolerance and rec["fmutool_check"]["passed"]
    if fmu3_path is not None:
        with ServoFMU(fmu3_path) as fmu3:
            fk3 = verify_fk(fmu3, arm_name, servo, n_fk, seed)
        rec["fmi3"] = {"fmu": str(fmu3_path), "validate_fmu_problems": validate_fmu(str(fmu3_path)),
                       "fk_max_error": fk3, "fmutool_check": fmutool_check(fmu3_path)}
        ok = ok and not rec["fmi3"]["validate_fmu_problems"] and fk3 <= fk_tolerance and rec["fmi3"]["fmutool_check"]["passed"]
    rec["passed"] = bool(ok)
    log.info("%s: validate_fmu %d problems, fmutool %s, FK error %.3g", arm_name, len(problems),
             "passed" if rec["fmutool_check"]["passed"] else "FAILED", fk_err)
    return rec
