"""Verification of the FMU: an independent scipy integration of the same servo equations.

The equations (``fmus/arm_servo/README.md``, Eq. 1-4) are written again here in numpy,
independently of the C code, and integrated with ``scipy.integrate.solve_ivp``
(DOP853, tight tolerances) one communication interval at a time, with the same input
hold as the FMU. The reference case below is stored in ``fmus/arm_servo`` as
``arm_servo_in.csv`` (input trajectory) and ``arm_servo_ref.csv`` (reference result);
regenerate both with ``python -m pipeline.fmu.servo.reference``.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.integrate import solve_ivp

from casadi_models import kinematics, load_arm
from pipeline.fmu.build import SOURCE_DIR
from pipeline.fmu.servo.model import POSE_NAMES, ServoSettings, pose_rows
from pipeline.toolkit.trajectory import joint_arrays, read_trajectory, via_point_trajectory, write_trajectory


@dataclass(frozen=True)
class ReferenceCase:
    """The stored verification case: arm, servo settings, communication step [s] and via points."""

    arm: str = "apple6"
    servo: ServoSettings = ServoSettings(kp=20.0, kv=80.0, v_max_revolute=2.0, a_max_revolute=8.0,
                                         v_max_prismatic=0.5, a_max_prismatic=2.0, h_max=5e-4)
    step: float = 0.01
    # Joint 1 is driven past its velocity and acceleration limits (peak 4.7 rad/s,
    # 14 rad/s^2 demanded) so that both saturations are exercised; joint 4 leaves its range (+-30 deg) near t = 1.8 s.
    via_points: tuple = ((0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
                         (2.5, 0.4, -0.6, 0.2, -0.3, 0.5),
                         (2.0, 0.6, 0.3, 0.7, 0.2, 0.0))
    durations: tuple = (1.0, 1.5)
    rtol: float = 1e-10
    atol: float = 1e-12

    def trajectory(self) -> pd.DataFrame:
        return via_point_trajectory(np.array(self.via_points), self.durations, self.step)


REFERENCE_CASE = ReferenceCase()
TOLERANCE = {"q": 1e-6, "qd": 1e-5, "pose": 1e-6}  # FMU vs scipy: rad or m, rad/s or m/s, m
INPUT_CSV = SOURCE_DIR / "arm_servo_in.csv"
REFERENCE_CSV = SOURCE_DIR / "arm_servo_ref.csv"


def servo_rhs(tau: float, x: np.ndarray, u: np.ndarray, kp: np.ndarray, kv: np.ndarray,
              vmax: np.ndarray, amax: np.ndarray) -> np.ndarray:
    """d/dt [q, qd] for all joints, ``tau`` [s] into a communication step with held input u = (q_ref, qd_ref, qdd_ref) (3, n)."""
    n = kp.size
    q, qd = x[:n], x[n:]
    r = u[0] + u[1] * tau + 0.5 * u[2] * tau**2          # Eq. 4: second-order hold
    rd = u[1] + u[2] * tau
    v_unsat = rd + kp * (r - q)                           # Eq. 1: position loop
    v_sat = np.abs(v_unsat) > vmax
    v_cmd = np.clip(v_unsat, -vmax, vmax)
    ff = np.where(v_sat, 0.0, u[2] + kp * (rd - qd))      # Eq. 2: feedforward = d(v_cmd)/dt
    a = np.clip(ff + kv * (v_cmd - qd), -amax, amax)      # Eq. 3: velocity loop, saturated
    return np.concatenate([qd, a])


def integrate_scipy(t: np.ndarray, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, arm_name: str,
                    servo: ServoSettings, step: float, rtol: float = 1e-10, atol: float = 1e-12
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Integrate the servo equations over the reference arrays; returns t_out (k,), q, qd (k, n).

    The input is sampled at the communication points ``t[0] + k * step`` by linear
    interpolation (as fmpy does) and held as in the FMU within each step.
    """
    arm = load_arm(arm_name)
    vmax, amax = servo.limits(arm)
    kp, kv = np.full(arm.n, servo.kp), np.full(arm.n, servo.kv)
    m = int(round((t[-1] - t[0]) / step))
    t_out = t[0] + step * np.arange(m + 1)
    U = np.stack([np.column_stack([np.interp(t_out, t, a[:, i]) for i in range(arm.n)]) for a in (q, qd, qdd)], 1)
    X = np.zeros((m + 1, 2 * arm.n))
    X[0] = np.concatenate([q[0], qd[0]])
    for k in range(m):
        sol = solve_ivp(servo_rhs, (0.0, step), X[k], method="DOP853", rtol=rtol, atol=atol,
                        args=(U[k], kp, kv, vmax, amax))
        if not sol.success:
            raise RuntimeError(f"scipy integration failed at t = {t_out[k]:.6g} s: {sol.message}")
        X[k + 1] = sol.y[:, -1]
    return t_out, X[:, : arm.n], X[:, arm.n:]


def reference_frame(t: np.ndarray, q: np.ndarray, qd: np.ndarray, arm_name: str) -> pd.DataFrame:
    """Reference-result table: time, q1.., qd1.., tool pose (the pipeline's FK of q)."""
    pose = pose_rows(kinematics(arm_name).fk(q))
    cols = {"time": t}
    cols.update({f"q{i + 1}": q[:, i] for i in range(q.shape[1])})
    cols.update({f"qd{i + 1}": qd[:, i] for i in range(q.shape[1])})
    cols.update({name: pose[:, e] for e, name in enumerate(POSE_NAMES)})
    return pd.DataFrame(cols)


def compute_reference(case: ReferenceCase = REFERENCE_CASE) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(input trajectory table, reference-result table) of ``case``, from scipy."""
    df = case.trajectory()
    t, q, qd, qdd = joint_arrays(df)
    t_out, Q, QD = integrate_scipy(t, q, qd, qdd, case.arm, case.servo, case.step, case.rtol, case.atol)
    return df, reference_frame(t_out, Q, QD, case.arm)


def read_reference() -> tuple[pd.DataFrame, pd.DataFrame]:
    """The stored input and reference result of ``fmus/arm_servo``."""
    return read_trajectory(INPUT_CSV), pd.read_csv(REFERENCE_CSV)


def compare(sim: pd.DataFrame, ref: pd.DataFrame) -> dict[str, float]:
    """Largest differences of q, qd and tool position between two result tables on the same grid."""
    if len(sim) != len(ref) or not np.allclose(sim["time"], ref["time"], atol=1e-9):
        raise ValueError(f"result grids differ: {len(sim)} vs {len(ref)} rows")
    qc = [c for c in ref.columns if c.startswith("q") and c[1:].isdigit()]
    qdc = [c for c in ref.columns if c.startswith("qd") and c[2:].isdigit()]
    return {"q": float(np.abs(sim[qc].to_numpy() - ref[qc].to_numpy()).max()),
            "qd": float(np.abs(sim[qdc].to_numpy() - ref[qdc].to_numpy()).max()),
            "pose": float(np.abs(sim[list(POSE_NAMES)].to_numpy() - ref[list(POSE_NAMES)].to_numpy()).max())}


def write_reference(case: ReferenceCase = REFERENCE_CASE, folder: Path = SOURCE_DIR) -> None:
    """Regenerate ``arm_servo_in.csv`` and ``arm_servo_ref.csv`` in ``folder``."""
    df, ref = compute_reference(case)
    write_trajectory(df, Path(folder) / INPUT_CSV.name)
    ref.to_csv(Path(folder) / REFERENCE_CSV.name, index=False, float_format="%.15g")


if __name__ == "__main__":
    write_reference()
