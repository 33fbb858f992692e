"""Motions through reached targets and the FMU manifest that publishes them.

A motion is a list of joint-space waypoints (IK solutions: home, pre-approach, target,
pre-approach, ...) joined by jtraj quintic segments (zero velocity and acceleration at
every waypoint, :func:`pipeline.toolkit.trajectory.quintic`). Segment durations are either fixed
or the shortest that keep joint speed, joint acceleration and tool speed limits
(:func:`pipeline.toolkit.trajectory.limit_durations`), and with a ``torque_limits`` block also the
joint torque limits of the arm's motors (:func:`torque_durations`). A study hands its motions to
:func:`build_manifest` and :func:`write_manifest`, which give one trajectory table (CSV)
per motion and the ``manifest.json`` that the FMU check (``pipeline.fmu.servo.check``) co-simulates.

Units are SI throughout: joints in rad (revolute) or m (prismatic), times in s,
speeds per s, accelerations per s^2, tool speed in m/s.

Manifest shape (``pipeline.fmu.servo.check.read_manifest`` validates it)::

    {"study": str, "arm": str, "design": {name: value in SI}, "trajectories": [
        {"name", "file", "description",
         "events":   [{"t", "label"}],          # the tool reaches a target (pick, cut)
         "segments": [{"id", "from", "to", "kind", "t0", "t1"}],
         "via_points": [{"label", "q", ...}]}],
     ...study-specific keys (scene, runtime_s)}
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np
import pandas as pd

from pipeline.toolkit.trajectory import limit_durations, quintic, via_point_trajectory, write_trajectory

__all__ = ["Limits", "Motion", "MotionSettings", "TorqueInfeasible", "TorqueSettings", "TorqueTiming", "Waypoint", "approach_and_back", "backed_off", "build_manifest",
           "inside_limits", "limits_from_arm", "manifest_entry", "motion_settings", "motion_table", "segment_durations", "tool_speed",
           "torque_check", "torque_durations", "torque_report", "torque_settings", "torque_timing", "write_manifest"]


@dataclass(frozen=True)
class Waypoint:
    """One joint-space waypoint of a motion.

    ``q`` is the joint vector (n,) [rad or m]; ``event`` marks a target the tool reaches
    here (its arrival time becomes an FMU-check event); ``info`` holds extra JSON-ready
    fields of the manifest's via-point record (e.g. the IK branch, the world position).
    """

    label: str
    q: np.ndarray
    event: bool = False
    info: dict = field(default_factory=dict)


def approach_and_back(label: str, q_pre: np.ndarray, q: np.ndarray, pre_label: str | None = None,
                      info: dict | None = None) -> list[Waypoint]:
    """The three waypoints of one target visit: pre-approach, target (an event), pre-approach.

    ``q_pre``, ``q`` (n,) [rad or m]; ``pre_label`` defaults to ``"Pr" + label[1:]``.
    """
    pre = pre_label or f"Pr{label[1:]}"
    return [Waypoint(pre, q_pre), Waypoint(label, q, event=True, info=dict(info or {})), Waypoint(pre, q_pre)]


def backed_off(T: np.ndarray, distance: float, axis: int = 2) -> np.ndarray:
    """Pose(s) ``T`` (4, 4) or (N, 4, 4) moved ``distance`` [m] back along their own ``axis``
    (default z, the approach axis of a tool); orientation unchanged."""
    out = np.array(T, dtype=float)
    out[..., :3, 3] -= distance * out[..., :3, axis]
    return out


LIMIT_MARGIN = 1e-7  # [rad or m], see inside_limits


def inside_limits(waypoints: Sequence[Waypoint], lo: np.ndarray, hi: np.ndarray,
                  margin: float = LIMIT_MARGIN) -> list[Waypoint]:
    """The waypoints with every joint moved at most ``margin`` [rad or m] inside [lo, hi].

    IK solvers that project onto the joint limits end exactly on a limit; a quintic that
    comes to rest there is tracked to within rounding (about 1e-13), which a strict range
    check (the FMU's) may read as a violation. The shift changes the tool pose by at most
    ``margin`` times the arm's reach. Raises ValueError for a waypoint beyond a limit by more
    than ``margin``.
    """
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    out = []
    for w in waypoints:
        q = np.asarray(w.q, dtype=float)
        bad = (q < lo - margin) | (q > hi + margin)
        if bad.any():
            j = int(np.flatnonzero(bad)[0])
            raise ValueError(f"waypoint {w.label}: joint {j + 1} = {q[j]:.9g} outside its limits "
                             f"[{lo[j]:.9g}, {hi[j]:.9g}]")
        out.append(Waypoint(w.label, np.clip(q, lo + margin, hi - margin), w.event, w.info))
    return out


@dataclass(frozen=True)
class Limits:
    """Limits a timed motion keeps.

    ``qd_max``, ``qdd_max``: per joint (n,) or one value, [rad/s or m/s], [rad/s^2 or m/s^2];
    ``v_tool_max``: tool speed [m/s] or None for no tool-speed limit; ``margin`` in (0, 1]:
    the fraction of every limit the motion may use.
    """

    qd_max: np.ndarray
    qdd_max: np.ndarray
    v_tool_max: float | None = None
    margin: float = 1.0


@dataclass(frozen=True)
class Motion:
    """Waypoints and the durations of the segments between them [s]."""

    name: str
    description: str
    waypoints: tuple[Waypoint, ...]
    durations: np.ndarray

    def __post_init__(self):
        if len(self.waypoints) < 2:
            raise ValueError(f"motion {self.name!r}: needs at least two waypoints, got {len(self.waypoints)}")
        d = np.broadcast_to(np.asarray(self.durations, dtype=float), (len(self.waypoints) - 1,)).copy()
        if not np.all(np.isfinite(d) & (d > 0)):
            raise ValueError(f"motion {self.name!r}: segment durations must be finite and > 0 s, got {d.tolist()}")
        object.__setattr__(self, "waypoints", tuple(self.waypoints))
        object.__setattr__(self, "durations", d)

    @property
    def Q(self) -> np.ndarray:
        """Waypoint joint vectors (m+1, n) [rad or m]."""
        return np.stack([np.asarray(w.q, dtype=float) for w in self.waypoints])

    @property
    def duration(self) -> float:
        """Total duration [s]."""
        return float(self.durations.sum())


@dataclass(frozen=True)
class TorqueSettings:
    """A ``torque_limits`` config block: with ``use``, each segment is lengthened until the joint
    torques stay within ``margin`` (0, 1] times the motors' ``which`` ("peak" or "rated") torque
    limit at each of ``samples`` points along it (uniform in normalised time, ends included)."""

    use: bool = False
    margin: float = 0.8
    which: str = "peak"
    samples: int = 101


@dataclass(frozen=True)
class MotionSettings:
    """A study's ``motions`` config block: shortest segment ``T_min`` [s], sample step ``dt`` [s],
    pre-approach offset [m] along the approach, (speed, acceleration) of revolute
    [rad/s, rad/s^2] and prismatic [m/s, m/s^2] joints, tool speed [m/s], limit margin,
    and the optional torque-aware timing (:class:`TorqueSettings`)."""

    T_min: float
    dt: float
    pre_approach: float
    revolute: tuple[float, float]
    prismatic: tuple[float, float]
    v_tool_max: float | None
    margin: float
    torque: TorqueSettings = TorqueSettings()

    def limits(self, arm) -> Limits:
        """Per-joint :class:`Limits` of ``arm``."""
        return limits_from_arm(arm, self.revolute, self.prismatic, self.v_tool_max, self.margin)

    def torque_timing(self, arm, p=None) -> "TorqueTiming | None":
        """The torque-aware timing of ``arm`` at design ``p`` (None unless ``torque_limits.use``)."""
        return torque_timing(arm, self.torque, p)


def torque_settings(c: Mapping[str, Any] | None, where: str) -> TorqueSettings:
    """:class:`TorqueSettings` from a schema-validated ``torque_limits`` block (None: off); ``where``
    names the block in errors (``"tomato_prune.motions.torque_limits"``)."""
    if c is None:
        return TorqueSettings()
    d = TorqueSettings()
    margin = c.get("margin", d.margin)
    if isinstance(margin, bool) or not isinstance(margin, (int, float)) or not (math.isfinite(margin) and 0 < margin <= 1):
        raise ValueError(f"config {where}.margin: got {margin!r}; allowed: a number in (0, 1]")
    which = c.get("which", d.which)
    if which not in ("peak", "rated"):
        raise ValueError(f"config {where}.which: got {which!r}; allowed: peak, rated")
    samples = c.get("samples", d.samples)
    if isinstance(samples, bool) or not isinstance(samples, int) or not 3 <= samples <= 100000:
        raise ValueError(f"config {where}.samples: got {samples!r}; allowed: an integer in [3, 100000]")
    use = c.get("use", d.use)
    if not isinstance(use, bool):
        raise ValueError(f"config {where}.use: got {use!r}; allowed: true, false")
    return TorqueSettings(use, float(margin), which, samples)


def motion_settings(c: Mapping[str, Any], where: str) -> MotionSettings:
    """:class:`MotionSettings` from a schema-validated ``motions`` block (``where`` names it in errors:
    ``"tomato_prune.motions"``); checks what a schema cannot (finite values, dt <= min_segment_s)."""
    def num(key: str, value: Any, lo: float = 0.0) -> float:
        v = float(value)
        if not (math.isfinite(v) and v > lo):
            raise ValueError(f"config {where}.{key}: got {value!r}; allowed: a finite number > {lo}")
        return v

    lim = c["limits"]
    T_min, dt = num("min_segment_s", c["min_segment_s"]), num("dt_s", c["dt_s"])
    if dt > T_min:
        raise ValueError(f"config {where}.dt_s: {dt} s is longer than min_segment_s {T_min} s; allowed: dt_s <= min_segment_s")
    margin = num("limits.margin", lim["margin"])
    if margin > 1:
        raise ValueError(f"config {where}.limits.margin: got {margin}; allowed: (0, 1]")
    pair = lambda k: (num(f"limits.{k}.velocity", lim[k]["velocity"]),  # noqa: E731
                      num(f"limits.{k}.acceleration", lim[k]["acceleration"]))
    v_tool = lim.get("tool_speed_m_s")
    pre = float(c.get("pre_approach_m", 0.0))
    if not (math.isfinite(pre) and pre >= 0):
        raise ValueError(f"config {where}.pre_approach_m: got {pre!r}; allowed: a finite number >= 0 m")
    return MotionSettings(T_min, dt, pre,
                          pair("revolute"), pair("prismatic"),
                          None if v_tool is None else num("limits.tool_speed_m_s", v_tool), margin,
                          torque_settings(c.get("torque_limits"), f"{where}.torque_limits"))


def limits_from_arm(arm, revolute: tuple[float, float], prismatic: tuple[float, float],
                    v_tool_max: float | None = None, margin: float = 1.0) -> Limits:
    """Per-joint :class:`Limits` of ``arm`` from (speed, acceleration) of its revolute
    [rad/s, rad/s^2] and prismatic [m/s, m/s^2] joints."""
    P = np.array([j.type == "P" for j in arm.joints])
    qd = np.where(P, prismatic[0], revolute[0]).astype(float)
    qdd = np.where(P, prismatic[1], revolute[1]).astype(float)
    return Limits(qd, qdd, v_tool_max, margin)


def tool_speed(kin, p=None) -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
    """``f(q, qd) -> (k,)`` tool speed [m/s] |J_v(q) qd| of ``kin`` at design ``p``."""
    def f(q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        J = kin.jacobian(q, p)[:, :3, :]
        return np.linalg.norm(np.einsum("kij,kj->ki", J, qd), axis=1)
    return f


def segment_durations(Q: np.ndarray, T_min: float, dt: float, limits: Limits | None = None,
                      kin=None, p=None, torque: "TorqueTiming | None" = None) -> np.ndarray:
    """Durations [s] of the quintic segments through waypoints ``Q`` (m+1, n).

    Without ``limits`` every segment lasts ``T_min``. With them each segment lasts the
    shortest whole number of ``dt`` steps >= ``T_min`` that keeps ``margin`` times the joint
    speed and acceleration limits, and, given ``kin`` (and design ``p``) and a
    ``v_tool_max``, the tool speed limit. With ``torque`` (:func:`torque_timing`) a segment
    is lengthened further, to a whole number of ``dt`` steps, until its joint torques keep
    the torque limits (:func:`torque_durations`); it is never shortened.
    """
    Q = np.asarray(Q, dtype=float)
    if limits is None:
        out = np.full(len(Q) - 1, float(T_min))
    else:
        speed = tool_speed(kin, p) if kin is not None and limits.v_tool_max is not None else None
        out = limit_durations(Q, T_min, dt, limits.qd_max, limits.qdd_max, limits.margin, speed, limits.v_tool_max)
    if torque is not None:
        out = np.maximum(out, np.ceil(torque_durations(Q, torque) / dt - 1e-9) * dt)
    return out


def motion_table(motion: Motion, dt: float) -> pd.DataFrame:
    """The trajectory table (``t, segment, q.., qd.., qdd..``) of ``motion`` sampled every ``dt`` s."""
    return via_point_trajectory(motion.Q, motion.durations, dt)


def _segments(motion: Motion) -> list[dict]:
    t1 = np.cumsum(motion.durations)
    out = []
    for k, (a, b) in enumerate(zip(motion.waypoints[:-1], motion.waypoints[1:])):
        kind = "approach" if b.event else ("retreat" if a.event else "transfer")
        out.append({"id": k, "from": a.label, "to": b.label, "kind": kind,
                    "t0": float(t1[k] - motion.durations[k]), "t1": float(t1[k])})
    return out


def manifest_entry(motion: Motion, file: str) -> dict:
    """The manifest record of ``motion`` whose table is ``file`` (relative to the manifest).

    Segments are ``approach`` (into an event waypoint), ``retreat`` (out of one) or
    ``transfer``; events are the arrival times [s] at event waypoints.
    """
    segs = _segments(motion)
    return {"name": motion.name, "file": file, "description": motion.description,
            "events": [{"t": s["t1"], "label": s["to"]} for s in segs if s["kind"] == "approach"],
            "segments": segs,
            "via_points": [{"label": w.label, "q": np.round(np.asarray(w.q, dtype=float), 12).tolist(), **w.info}
                           for w in motion.waypoints]}


def build_manifest(study: str, arm: str, design: dict[str, float], motions: Sequence[Motion], dt: float,
                   extra: dict[str, Any] | None = None) -> tuple[dict, dict[str, pd.DataFrame]]:
    """The manifest of ``motions`` and their trajectory tables sampled every ``dt`` s.

    Motion ``m``'s table is ``<m.name>.csv`` next to the manifest. ``design`` maps the arm
    file's design-variable names to values in SI units ({} for the file's defaults);
    ``extra`` adds study-specific top-level keys (scene, runtime). Returns the manifest and
    the tables by motion name; :func:`write_manifest` writes both.
    """
    names = [m.name for m in motions]
    if len(set(names)) != len(names):
        raise ValueError(f"build_manifest: motion names must be unique, got {names}")
    tables = {m.name: motion_table(m, dt) for m in motions}
    manifest = {"study": study, "arm": arm, "design": {k: float(v) for k, v in design.items()},
                "trajectories": [manifest_entry(m, f"{m.name}.csv") for m in motions], **(extra or {})}
    return manifest, tables


def write_manifest(path: str | Path, manifest: dict, tables: dict[str, pd.DataFrame]) -> None:
    """Write ``manifest`` to ``path`` and each trajectory's table to its ``file`` beside it."""
    path = Path(path)
    for entry in manifest["trajectories"]:
        write_trajectory(tables[entry["name"]], path.parent / entry["file"])
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(manifest, indent=2) + "\n")


# --------------------------------------------------------------------------- torque limits
class TorqueInfeasible(ValueError):
    """A motion no duration can keep within the torque limits (gravity alone exceeds them)."""


@dataclass(frozen=True)
class TorqueTiming:
    """Torque limits a timed motion keeps: joint torques [N m or N] of ``dyn``
    (:class:`casadi_models.dynamics.Dynamics`, payload of the arm file included) at design ``p``
    within ``margin * limit`` (n,) at ``samples`` points of every segment."""

    dyn: Any
    p: np.ndarray
    limit: np.ndarray
    margin: float = 0.8
    samples: int = 101
    which: str = "peak"

    @property
    def friction(self) -> bool:
        """True if a motor has viscous or Coulomb friction (then the timing bisects)."""
        return any(m.viscous > 0 or m.coulomb > 0 for m in self.dyn.arm.dynamics.motors)


_DYN: dict[tuple[str, str], Any] = {}


def timing_dynamics(arm) -> Any:
    """Compiled inverse dynamics of ``arm`` (generated C, built once per arm file and process)."""
    from casadi_models.dynamics import build_dynamics
    key = (arm.name, str(arm.path))
    if key not in _DYN:
        _DYN[key] = build_dynamics(arm, coriolis=False).compiled()
    return _DYN[key]


def torque_check(arm, settings: TorqueSettings, p=None, dyn=None) -> TorqueTiming:
    """The :class:`TorqueTiming` of ``arm`` (an :class:`~casadi_models.arm.Arm`) at design ``p``
    (None: the arm file's) whatever ``settings.use`` says (reports of torques use it). ``dyn``
    overrides the dynamics (default :func:`timing_dynamics`, generated C)."""
    from casadi_models.dynamics import torque_limits
    rated, peak = torque_limits(arm)
    dyn = timing_dynamics(arm) if dyn is None else dyn
    pv = arm.p0 if p is None else arm.design_vector(p)
    return TorqueTiming(dyn, np.asarray(pv, float), rated if settings.which == "rated" else peak,
                        settings.margin, settings.samples, settings.which)


def torque_timing(arm, settings: TorqueSettings, p=None, dyn=None) -> TorqueTiming | None:
    """:func:`torque_check` if ``settings.use``, else None (timing by the kinematic limits only)."""
    return torque_check(arm, settings, p, dyn) if settings.use else None


def _unit_segments(Q: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, ...]:
    """Quintic segments through ``Q`` (m+1, n) of unit duration at normalised times ``u`` (k,):
    q, dq/du, d2q/du2 stacked segment by segment, each (m * k, n)."""
    parts = [quintic(Q[k], Q[k + 1], 1.0, u) for k in range(len(Q) - 1)]
    return tuple(np.concatenate([x[i] for x in parts]) for i in range(3))


def _infeasible(tt: TorqueTiming, static: np.ndarray, m: int, u: np.ndarray) -> None:
    L = tt.margin * tt.limit
    tau = np.abs(static).reshape(m, len(u), -1)
    seg, s, j = np.unravel_index(int(np.argmax(tau / L)), tau.shape)
    raise TorqueInfeasible(
        f"torque timing: segment {seg} at u = {u[s]:.3g}: joint {j + 1} needs {tau[seg, s, j]:.6g} at rest "
        f"(gravity, payload, Coulomb friction) >= {tt.margin:g} x {tt.which} limit {tt.limit[j]:.6g} = {L[j]:.6g}; "
        "no duration keeps the torque limit")


def torque_durations(Q: np.ndarray, tt: TorqueTiming) -> np.ndarray:
    """Shortest durations [s] (m,) of the quintic segments through ``Q`` (m+1, n) whose joint
    torques keep ``tt.margin * tt.limit`` at every sample (0 for a segment any duration keeps).

    Along a fixed path q(u), u = t / T: qd = q'/T and qdd = q''/T^2, and rigid-body torques are
    quadratic in qd, so without friction tau(u) = a(u) / T^2 + g(q(u)) with a = M q'' + C(q, q') q'
    (reflected rotor inertia in M). Per sample and joint |tau| <= L holds for
    T^2 >= a / (L - g) (a > 0) or -a / (L + g) (a < 0); the largest over samples and joints is
    the exact shortest duration. With viscous or Coulomb friction (no shipped arm states any)
    the duration is bisected on the sampled peak ratio instead. Raises :class:`TorqueInfeasible`
    when the torques at rest (gravity and payload, Coulomb friction) alone reach the bound.
    """
    Q = np.asarray(Q, dtype=float)
    m = len(Q) - 1
    u = np.linspace(0.0, 1.0, tt.samples)
    q, q1, q2 = _unit_segments(Q, u)
    L = tt.margin * tt.limit
    if tt.friction:
        return _bisect_durations(q, q1, q2, tt, m, u)
    g = np.atleast_2d(tt.dyn.gravity(q, tt.p))
    if np.any(np.abs(g) >= L):
        _infeasible(tt, g, m, u)
    a = np.atleast_2d(tt.dyn.inverse_dynamics(q, q1, q2, tt.p)) - g
    need = np.where(a > 0, a / (L - g), np.where(a < 0, -a / (L + g), 0.0))
    return np.sqrt(need.reshape(m, len(u), -1).max(axis=(1, 2)))


def _bisect_durations(q, q1, q2, tt: TorqueTiming, m: int, u: np.ndarray, rtol: float = 1e-12) -> np.ndarray:
    """With friction: the duration where the sampled peak |tau| / (margin * limit) falls to 1,
    bisected in log T for all segments at once. The durations kept are then [T*, inf) where
    that ratio falls with T, as it does when friction and inertial torques push the same way."""
    L = tt.margin * tt.limit
    k = len(u)
    # at rest along the path: no speed, but Coulomb friction with the sign of the motion
    static = np.atleast_2d(tt.dyn.inverse_dynamics(q, np.sign(q1) * 1e-300, 0 * q2, tt.p))
    if np.any(np.abs(static) >= L):
        _infeasible(tt, static, m, u)

    def ratio(T: np.ndarray) -> np.ndarray:
        Tk = np.repeat(T, k)[:, None]
        tau = np.atleast_2d(tt.dyn.inverse_dynamics(q, q1 / Tk, q2 / Tk**2, tt.p))
        return (np.abs(tau) / L).reshape(m, k, -1).max(axis=(1, 2))

    lo, hi = np.full(m, 1e-6), np.ones(m)
    still = ratio(lo) <= 1  # a segment of (almost) no motion
    for _ in range(200):
        bad = ratio(hi) > 1
        if not bad.any():
            break
        lo, hi = np.where(bad, hi, lo), np.where(bad, 2 * hi, hi)
    while np.any(hi - lo > rtol * hi):
        mid = np.sqrt(lo * hi)
        ok = ratio(mid) <= 1
        lo, hi = np.where(ok, lo, mid), np.where(ok, mid, hi)
    return np.where(still, 0.0, hi)


def torque_report(table: pd.DataFrame, tt: TorqueTiming) -> dict[str, Any]:
    """Joint torques of a trajectory table (``t, q.., qd.., qdd..``) against ``tt.limit``.

    Returns the peak ratio max |tau_i| / limit_i (-) with its joint (1-based) and time [s], the
    peak |tau| per joint [N m, or N for a prismatic joint], and the mechanical energy
    int sum_i |tau_i qd_i| dt [J] (trapezoidal on the table's samples): the work the drives do,
    braking counted as work too (no regeneration).
    """
    n = tt.dyn.n
    q, qd, qdd = (table[[f"{k}{i + 1}" for i in range(n)]].to_numpy(float) for k in ("q", "qd", "qdd"))
    tau = np.atleast_2d(tt.dyn.inverse_dynamics(q, qd, qdd, tt.p))
    r = np.abs(tau) / tt.limit
    i, j = np.unravel_index(int(np.argmax(r)), r.shape)
    t = table["t"].to_numpy(float)
    power = np.abs(tau * qd).sum(axis=1)
    return {"peak_ratio": float(r[i, j]), "peak_joint": int(j + 1), "peak_t_s": float(t[i]),
            "peak_torque": np.abs(tau).max(axis=0).tolist(), "limit": tt.limit.tolist(), "which": tt.which,
            "payload_kg": float(pl.mass) if (pl := tt.dyn.arm.dynamics.payload) is not None else 0.0,
            "energy_J": float(np.sum(0.5 * (power[1:] + power[:-1]) * np.diff(t))) if len(t) > 1 else 0.0}
