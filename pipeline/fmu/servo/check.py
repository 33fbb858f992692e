"""Check planned trajectories by co-simulating them through the arm_servo FMU.

A study publishes its planned motions in a manifest (``results/<study>/trajectories/
manifest.json``: study, arm, design, trajectories with file, description and pick
events). Each trajectory is co-simulated; a trajectory passes when the FMU ran without
error, no limit flag was raised, and the joint, tool and pick-point errors are within
the configured tolerances.
"""
from __future__ import annotations

import csv
import json
import logging
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from casadi_models import build_kinematics, load_arm
from casadi_models.arm import Arm
from pipeline.fmu.servo.model import FLAGS, POSE_NAMES, ServoSettings, fmu_parameters, pose_rows
from pipeline.fmu.simulate import ServoFMU, SimResult
from pipeline.toolkit.collision import arm_robot_model, closest, scene_from
from pipeline.toolkit.trajectory import joint_arrays
from pipeline.core.io import read_json

log = logging.getLogger("pipeline.fmu.servo.check")


class ManifestError(ValueError):
    """A malformed manifest or trajectory; the message names the file and the field."""


@dataclass(frozen=True)
class Tolerances:
    """Pass limits: joint tracking [rad] and [m], tool position during motion and at pick points [m]."""

    joint_rad: float
    joint_m: float
    tool_position_m: float
    pick_position_m: float

    @classmethod
    def from_config(cls, section: dict[str, Any]) -> "Tolerances":
        return cls(**section["tolerances"])


def _require(cond: bool, path, fieldname: str, problem: str) -> None:
    if not cond:
        raise ManifestError(f"{path}: field '{fieldname}': {problem}")


def read_manifest(path: str | Path) -> dict[str, Any]:
    """Load and validate a trajectory manifest; file paths are resolved next to it."""
    path = Path(path)
    try:
        m = read_json(path)
    except (OSError, ValueError) as exc:
        raise ManifestError(f"{path}: not readable JSON: {exc}") from None
    _require(isinstance(m, dict), path, "<top level>", "must be an object")
    for key, typ in (("study", str), ("arm", str), ("design", dict), ("trajectories", list)):
        _require(isinstance(m.get(key), typ), path, key, f"missing or not a {typ.__name__}")
    names = set()
    for k, tr in enumerate(m["trajectories"]):
        where = f"trajectories[{k}]"
        _require(isinstance(tr, dict), path, where, "must be an object")
        for key in ("name", "file"):
            _require(isinstance(tr.get(key), str) and tr[key], path, f"{where}.{key}", "missing or empty")
        _require(tr["name"] not in names, path, f"{where}.name", f"duplicate name {tr['name']!r}")
        names.add(tr["name"])
        events = tr.get("events", [])
        _require(isinstance(events, list), path, f"{where}.events", "must be a list of {t, label}")
        for e, ev in enumerate(events):
            ok = isinstance(ev, dict) and isinstance(ev.get("t"), (int, float)) and np.isfinite(ev["t"])
            _require(ok, path, f"{where}.events[{e}].t", "must be a finite time [s]")
        tr["path"] = str(path.parent / tr["file"])
    return m


def _joint_columns(n: int) -> list[str]:
    return [f"{v}{i}" for v in ("q", "qd", "qdd") for i in range(1, n + 1)]


def read_trajectory_csv(path: str | Path, arm: Arm) -> pd.DataFrame:
    """A trajectory table of ``arm``, every problem a :class:`ManifestError` naming file, line and column.

    Needs the columns ``t`` and ``q``, ``qd``, ``qdd`` of each joint; a row with more or
    fewer fields than the header, or a value that is not a number, is an error. An empty
    or ``nan`` value is read as NaN and left to the FMU, which reports the bad input with
    its time (a deliberate check of the FMU's own input validation).
    """
    path = Path(path)
    try:
        with path.open(newline="") as fh:
            reader = csv.reader(fh)
            header = next(reader, None)
            if not header:
                raise ManifestError(f"{path}: line 1: empty file, expected a header with t, q1..q{arm.n}, ...")
            header = [h.strip() for h in header]
            n_q = sum(1 for h in header if h.startswith("q") and h[1:].isdigit())
            _require(n_q == arm.n, path, "q1..qn", f"{n_q} joint columns; arm {arm.name} has {arm.n} joints")
            need = ["t"] + _joint_columns(arm.n)
            missing = [c for c in need if c not in header]
            if missing:
                raise ManifestError(f"{path}: line 1 (header): missing column(s) {missing}; arm {arm.name} "
                                    f"needs t and q, qd, qdd of joints 1..{arm.n}")
            cols = {c: header.index(c) for c in need}
            for row in reader:
                line = reader.line_num
                if not row:
                    continue  # a blank line, as pandas skips it
                if len(row) > len(header):
                    raise ManifestError(f"{path}: line {line}: {len(row)} fields, the header has {len(header)} "
                                        f"(extra field {len(header) + 1} after column '{header[-1]}')")
                if len(row) < len(header):
                    raise ManifestError(f"{path}: line {line}: {len(row)} fields, the header has {len(header)} "
                                        f"(missing field for column '{header[len(row)]}')")
                for c, k in cols.items():
                    text = row[k].strip()
                    try:
                        float(text or "nan")
                    except ValueError:
                        raise ManifestError(f"{path}: line {line}, column '{c}': {text!r} is not a number") from None
    except OSError as exc:
        raise ManifestError(f"{path}: not readable: {exc}") from None
    return pd.read_csv(path)  # checked above; pandas parses the numbers as the rest of the pipeline does


def load_reference(tr: dict[str, Any], arm: Arm, manifest: str | Path) -> tuple[np.ndarray, ...]:
    """t, q, qd, qdd of one manifest trajectory, checked against the arm (NaN values pass through to the FMU)."""
    df = read_trajectory_csv(tr["path"], arm)
    t, q, qd, qdd = joint_arrays(df)
    _require(t.size >= 2 and bool(np.all(np.diff(t) > 0)), tr["path"], "t", "needs >= 2 strictly increasing times [s]")
    for e, ev in enumerate(tr.get("events", [])):
        _require(t[0] <= ev["t"] <= t[-1], manifest, f"trajectories[{tr['name']}].events[{e}].t",
                 f"{ev['t']} s outside the trajectory [{t[0]}, {t[-1]}] s")
    return t, q, qd, qdd


def _interp(t_new: np.ndarray, t: np.ndarray, A: np.ndarray) -> np.ndarray:
    return np.column_stack([np.interp(t_new, t, A[:, i]) for i in range(A.shape[1])])


def _first_times(t: np.ndarray, flags: dict[str, np.ndarray]) -> dict[str, list[float | None]]:
    out = {}
    for name in FLAGS:
        F = flags[name]
        out[name] = [float(t[np.argmax(F[:, i])]) if F[:, i].any() else None for i in range(F.shape[1])]
    return out


def assess(sim: SimResult, t: np.ndarray, q: np.ndarray, arm: Arm, p: np.ndarray, events: list[dict],
           servo: ServoSettings, tol: Tolerances, collision: dict[str, Any] | None = None) -> dict[str, Any]:
    """Errors, peaks, flag times and the verdict of one simulation against its reference; with a
    ``collision`` scene also the clearance along the simulated path (:func:`clearance_along`),
    and entering an obstacle fails the check."""
    if not sim.ok:
        return {"status": "fmu_error", "passed": False, "reason": f"FMU error at t = {sim.t_fail:.6g} s: {sim.message}",
                "t_fail_s": sim.t_fail}
    kin = build_kinematics(arm)
    q_ref = _interp(sim.t, t, q)
    err = np.abs(sim.q - q_ref)
    prismatic = np.array([j.type == "P" for j in arm.joints])
    ref_pose = pose_rows(kin.fk(q_ref, p))
    tool_err = np.linalg.norm(sim.pose[:, :3] - ref_pose[:, :3], axis=1)
    picks = []
    for ev in events:
        qe = _interp(np.array([ev["t"]]), t, q)
        pe = pose_rows(kin.fk(qe, p))[0, :3]
        ps = np.array([np.interp(ev["t"], sim.t, sim.pose[:, k]) for k in range(3)])
        picks.append({"label": str(ev.get("label", "")), "t_s": float(ev["t"]),
                      "tool_position_error_m": float(np.linalg.norm(ps - pe))})
    vmax, amax = servo.limits(arm)
    first = _first_times(sim.t, sim.flags)
    out = {
        "status": "ok", "duration_s": float(t[-1] - t[0]), "n_steps": int(sim.t.size - 1),
        "max_joint_error_rad": float(err[:, ~prismatic].max()) if (~prismatic).any() else None,
        "max_joint_error_m": float(err[:, prismatic].max()) if prismatic.any() else None,
        "final_joint_error": err[-1].tolist(),
        "max_tool_position_error_m": float(tool_err.max()),
        "picks": picks,
        "max_pick_position_error_m": max((pk["tool_position_error_m"] for pk in picks), default=None),
        "peak_velocity": np.abs(sim.qd).max(axis=0).tolist(),
        "peak_acceleration": np.abs(sim.qdd).max(axis=0).tolist(),
        "peak_velocity_ratio": float((np.abs(sim.qd).max(axis=0) / vmax).max()),
        "peak_acceleration_ratio": float((np.abs(sim.qdd).max(axis=0) / amax).max()),
        "first_flag_time_s": first,
    }
    if collision is not None:
        c = clearance_along(sim.t, sim.q, arm, p, collision)
        c.pop("clearance_m")
        out["clearance"] = c
    out["reasons"] = _reasons(out, tol)
    out["passed"] = not out["reasons"]
    out["reason"] = "; ".join(out["reasons"]) or "all checks passed"
    return out


def clearance_along(t: np.ndarray, q: np.ndarray, arm: Arm, p: np.ndarray, collision: dict[str, Any]) -> dict[str, Any]:
    """The clearance [m] of the arm's bodies along a simulated path ``q`` (k, n) at times ``t`` to
    the manifest's ``collision`` scene (``base_pose`` 4 x 4, ``obstacles`` as
    :func:`pipeline.toolkit.collision.scene_from`, ``self_collision``): the smallest clearance
    (surface distance less the margin), when, which body and obstacle, and the first time the
    path enters an obstacle's margin (None if never), with its body and obstacle."""
    kin = build_kinematics(arm)
    robot = arm_robot_model(kin, np.asarray(collision["base_pose"], float), p=p)
    scene = scene_from(collision["obstacles"])
    d = closest(robot, scene, q, p, bool(collision.get("self_collision", True)) and bool(robot.self_pairs))
    c = d["clearance"]
    k = int(np.argmin(c))
    hit = np.flatnonzero(c < 0)
    first = int(hit[0]) if hit.size else None
    return {"min_clearance_m": float(c[k]), "min_clearance_t_s": float(t[k]), "min_clearance_body": str(d["body"][k]),
            "min_clearance_obstacle": str(d["obstacle"][k]), "min_distance_m": float(d["distance"][k]),
            "first_contact_t_s": None if first is None else float(t[first]),
            "first_contact_body": None if first is None else str(d["body"][first]),
            "first_contact_obstacle": None if first is None else str(d["obstacle"][first]),
            "clearance_m": c}


def _reasons(r: dict[str, Any], tol: Tolerances) -> list[str]:
    why = []
    for name, label in (("pos_limit", "joint range"), ("vel_limit", "velocity limit"), ("acc_limit", "acceleration limit")):
        hits = [(i + 1, tt) for i, tt in enumerate(r["first_flag_time_s"][name]) if tt is not None]
        if hits:
            j, tt = min(hits, key=lambda h: h[1])
            why.append(f"{label} flag on joint(s) {[h[0] for h in hits]}, first joint {j} at t = {tt:.3f} s")
    checks = (("max_joint_error_rad", tol.joint_rad, "rad", "joint tracking error"),
              ("max_joint_error_m", tol.joint_m, "m", "joint tracking error"),
              ("max_tool_position_error_m", tol.tool_position_m, "m", "tool position error"),
              ("max_pick_position_error_m", tol.pick_position_m, "m", "pick-point position error"))
    for key, limit, unit, label in checks:
        if r[key] is not None and r[key] > limit:
            why.append(f"{label} {r[key]:.3g} {unit} > {limit:g} {unit}")
    c = r.get("clearance")
    if c and c["first_contact_t_s"] is not None:
        why.append(f"enters obstacle {c['first_contact_obstacle']} (with its margin) with {c['first_contact_body']} "
                   f"at t = {c['first_contact_t_s']:.3f} s; smallest clearance {c['min_clearance_m']:.4g} m")
    return why


def check_manifest(manifest: str | Path, fmu_paths: dict[str, str], servo: ServoSettings, tol: Tolerances,
                   step: float) -> tuple[dict[str, Any], dict[str, SimResult]]:
    """Co-simulate every trajectory of ``manifest``; returns (results, simulations by name).

    ``fmu_paths`` maps arm name -> FMU file. One FMU instance serves all trajectories.
    """
    m = read_manifest(manifest)
    if m["arm"] not in fmu_paths:
        raise ManifestError(f"{manifest}: field 'arm': {m['arm']!r} has no FMU; built arms: {sorted(fmu_paths)}")
    arm = load_arm(m["arm"])
    try:
        p = arm.design_vector(m["design"])
    except ValueError as exc:
        raise ManifestError(f"{manifest}: field 'design': {exc}") from None
    results, sims = [], {}
    with ServoFMU(fmu_paths[m["arm"]]) as fmu:
        for tr in m["trajectories"]:
            t, q, qd, qdd = load_reference(tr, arm, manifest)
            # A non-finite start is left to the FMU, which reports the bad input itself.
            start = fmu_parameters(arm, servo, p, q0=np.nan_to_num(q[0]), qd0=np.nan_to_num(qd[0]))
            sim = fmu.simulate(t, q, qd, qdd, start, step)
            res = assess(sim, t, q, arm, p, tr.get("events", []), servo, tol, tr.get("collision", m.get("collision")))
            res.update(name=tr["name"], file=tr["file"], description=tr.get("description", ""))
            log.info("%s/%s: %s (%s)", m["study"], tr["name"], "PASS" if res["passed"] else "FAIL", res["reason"])
            results.append(res)
            sims[tr["name"]] = sim
    return {"study": m["study"], "arm": m["arm"], "design": m["design"], "manifest": str(manifest),
            "communication_step_s": step, "trajectories": results}, sims


def pass_fail_table(checks: list[dict[str, Any]]) -> pd.DataFrame:
    """One row per trajectory: verdict, reason and the key numbers (SI units in the column names)."""
    rows = []
    for c in checks:
        for r in c["trajectories"]:
            ff = r.get("first_flag_time_s", {})
            first = lambda k: min((x for x in ff.get(k, []) if x is not None), default=None)  # noqa: E731
            rows.append({
                "study": c["study"], "trajectory": r["name"], "arm": c["arm"], "status": r["status"],
                "passed": r["passed"], "max_joint_error_rad": r.get("max_joint_error_rad"),
                "max_joint_error_m": r.get("max_joint_error_m"),
                "max_tool_position_error_m": r.get("max_tool_position_error_m"),
                "max_pick_position_error_m": r.get("max_pick_position_error_m"),
                "peak_velocity_ratio": r.get("peak_velocity_ratio"),
                "peak_acceleration_ratio": r.get("peak_acceleration_ratio"),
                "first_pos_limit_s": first("pos_limit"), "first_vel_limit_s": first("vel_limit"),
                "first_acc_limit_s": first("acc_limit"), "reason": r["reason"],
            })
    return pd.DataFrame(rows)


def simulated_table(sims: dict[str, SimResult]) -> pd.DataFrame:
    """Long table of every successful simulation: trajectory, t, q, qd, qdd, tool pose, flags."""
    parts = []
    for name, s in sims.items():
        if not s.ok:
            continue
        n = s.q.shape[1]
        cols = {"trajectory": name, "t": s.t}
        for v, A in (("q", s.q), ("qd", s.qd), ("qdd", s.qdd)):
            cols.update({f"{v}{i + 1}": A[:, i] for i in range(n)})
        cols.update({p: s.pose[:, e] for e, p in enumerate(POSE_NAMES)})
        for f in FLAGS:
            cols.update({f"{f}{i + 1}": s.flags[f][:, i] for i in range(n)})
        parts.append(pd.DataFrame(cols))
    return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame({"trajectory": [], "t": []})
