"""Batched inverse kinematics: one engine for full-pose, position and partial-orientation targets.

API
---
``solve_ik(kin, T, p=None, q0=None, seed=0, options=None) -> IKResult``

``T`` is either an ``(N, 4, 4)`` array of full-pose targets (metres, base frame) or one
of the target objects below, each holding a batch of N targets:

* :class:`PoseTarget` ``(T)``: full pose (the same as passing the array).
* :class:`PositionTarget` ``(x)``: tool position ``(N, 3)`` [m], orientation free.
* :class:`AxisFreeTarget` ``(T, axis, lower, upper)``: the tool frame must equal
  ``T @ Rot(axis, phi)`` for some free angle ``phi`` in ``[lower, upper]`` [rad]; ``axis``
  is a unit vector in the target frame (e.g. ``(0, 0, 1)``: rotation about the tool's own
  z axis is free within bounds).
* :class:`ConeTarget` ``(x, direction, lower, upper, tool_axis=(0, 0, 1))``: the tool
  axis (tool frame) must make an angle ``theta`` in ``[lower, upper]`` [rad] with the
  world ``direction``; rotation about it is free. ``lower = 0`` is a cone about
  ``direction``; ``[60 deg, 120 deg]`` about a peduncle vector is tomato_harvest's band of
  acceptable cutting postures (Peng et al. 2024, Section 2.3.2).

Free target variables are appended to the joint vector as bounded decision variables,
so every kind goes through the same projected Levenberg-Marquardt iteration. The free
angles chosen are returned in ``IKResult.free`` (``phi`` for AxisFreeTarget; ``theta`` the
angle to ``direction`` and ``psi`` its azimuth about it for ConeTarget).

Method
------
Residual ``e = [x(q) - x_t; rotation rows]`` where the rotation rows are ``vec(R(q) -
R_t)`` (nine rows, zero exactly when the rotations agree, no singularity at 180 deg) or
``R(q) a - d(theta, psi)`` for a cone. CasADi builds ``e`` and its Jacobian from the
foundation's symbolic FK, generates C, and gcc compiles it with a driver that runs, per
target, a projected LM iteration (damping proportional to the cost; variables on a bound
whose descent direction points outward are held) with OpenMP over the batch. One compiled
library per (arm, target kind) serves every design vector ``p`` (an input). Libraries
are cached under ``results/_build/ik/<key>/`` (or ``$AGRI_ARM_BUILD_CACHE``), the key
hashing the arm file, the generated code, the driver, gcc flags and versions.

Joint limits are hard: every iterate is clamped into them (prismatic joints alike).
A target that fails from the seed posture is retried from up to ``options.restarts``
random postures drawn uniformly within the limits from a stream keyed by
``(seed, target index)``: the same seed gives identical results, whatever the thread
count.

Which solution is returned (redundant arms, e.g. the 7-DOF tomato7 and prubot7)
------------------------------------------------------------------------------
The first start is the seed posture ``q0`` (default: the middle of the joint ranges,
the zero posture for tomato7). LM with Levenberg damping ``lambda I`` takes, at each
step, the minimum-norm joint correction, so it moves as little as it can in the null
space and returns a solution near the seed: for a 7-DOF arm that is the solution on
the seed's branch with small self-motion away from ``q0``, not the global closest one.
Pass the previous posture as ``q0`` to keep continuity along a path, or mid-range to
prefer postures far from the limits. Targets solved only after a restart return the
solution reached from that random start (``IKResult.starts > 1`` flags them).

Units and tolerances
--------------------
Success means true position error <= ``tol_pos_m`` (default 1e-5 m = 0.01 mm) and
rotation error <= ``tol_rot_rad`` (default 1e-5 rad), computed from the final residual:
position error is the Euclidean distance, rotation error the angle of ``R_t^T R``
(for partial targets: the angle to the nearest allowed orientation at the chosen free
angle). The iteration aims at ``polish`` times those tolerances; a start that stops earlier
(iteration cap, stalled progress) still counts if it is within them. Unreachable targets
come back with ``success = False`` and the best attempt's errors, never an exception.
"""
from __future__ import annotations

import ctypes
import hashlib
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

import casadi as ca
import numpy as np

from .codegen import CACHE_ENV, compile_library, default_cache_dir, load_library
from .ik_driver import C_SOURCE
from .kinematics import Kinematics

KINDS = ("pose", "position", "axis_free", "cone")
# free target variables and target parameters per kind
SIZES = {"pose": (0, 12), "position": (0, 3), "axis_free": (1, 15), "cone": (2, 15)}
PSI_RANGE = 2.0 * math.pi  # azimuth of a cone target is free within [-2 pi, 2 pi]


@dataclass(frozen=True)
class IKOptions:
    """Solver options (SI units). Changing them never recompiles."""

    tol_pos_m: float = 1e-5      # success threshold on the position error [m]
    tol_rot_rad: float = 1e-5    # success threshold on the rotation error [rad]
    max_iter: int = 40           # LM iterations per start
    restarts: int = 100          # extra seeded random starts, for failures only
    polish: float = 0.01         # iterate until the errors are below polish * tolerance
    w_rot: float = 1.0           # weight of rotation rows against metres [m/rad]
    mu0: float = 1.0             # initial damping factor (damping = mu * cost)
    threads: int = 0             # OpenMP threads; 0 = $OMP_NUM_THREADS if set, else all cores
    cache_dir: str | None = None  # default: results/_build (or $AGRI_ARM_BUILD_CACHE)

    def __post_init__(self):
        checks = {
            "tol_pos_m": (self.tol_pos_m, 1e-14, 1.0), "tol_rot_rad": (self.tol_rot_rad, 1e-14, 1.0),
            "max_iter": (self.max_iter, 1, 100000), "restarts": (self.restarts, 0, 100000),
            "polish": (self.polish, 1e-6, 1.0), "w_rot": (self.w_rot, 1e-6, 1e6),
            "mu0": (self.mu0, 1e-12, 1e12), "threads": (self.threads, 0, 1024),
        }
        for name, (v, lo, hi) in checks.items():
            if not (isinstance(v, (int, float)) and math.isfinite(v) and lo <= v <= hi):
                raise ValueError(f"IKOptions.{name} = {v!r}; allowed range [{lo}, {hi}]")


@dataclass
class IKResult:
    """Per-target outcome of a batch of N IK solves.

    ``q`` (N, n) joint values [rad or m]; ``pos_err_mm`` (N,) [mm]; ``rot_err_rad`` (N,)
    [rad]; ``iterations`` (N,) LM iterations over all starts; ``starts`` (N,) starts used;
    ``free`` (N, k) chosen free target angles [rad] named by ``free_names``.
    """

    success: np.ndarray
    q: np.ndarray
    pos_err_mm: np.ndarray
    rot_err_rad: np.ndarray
    iterations: np.ndarray
    starts: np.ndarray
    free: np.ndarray
    free_names: tuple[str, ...] = ()
    kind: str = "pose"

    @property
    def success_rate(self) -> float:
        return float(np.mean(self.success)) if self.success.size else float("nan")


# ----------------------------------------------------------------------------- targets

def _finite(name: str, a, shape_tail: tuple[int, ...]) -> np.ndarray:
    arr = np.asarray(a, dtype=float)
    if arr.ndim != 1 + len(shape_tail) or arr.shape[1:] != shape_tail or arr.shape[0] < 1:
        want = "(N, " + ", ".join(map(str, shape_tail)) + ")"
        raise ValueError(f"IK target {name}: shape {arr.shape}, expected {want} with N >= 1")
    bad = ~np.isfinite(arr).reshape(arr.shape[0], -1).all(axis=1)
    if bad.any():
        raise ValueError(f"IK target {name}: non-finite values (NaN or inf) in target(s) "
                         f"{np.flatnonzero(bad)[:10].tolist()}")
    return arr


def _check_pose(name: str, T) -> np.ndarray:
    T = _finite(name, T, (4, 4))
    R = T[:, :3, :3]
    orth = np.abs(np.einsum("nji,njk->nik", R, R) - np.eye(3)).max(axis=(1, 2))
    det = np.linalg.det(R)
    bad = np.flatnonzero((orth > 1e-6) | (det < 0) | (np.abs(T[:, 3] - [0, 0, 0, 1]).max(axis=1) > 1e-12))
    if bad.size:
        raise ValueError(f"IK target {name}: target(s) {bad[:10].tolist()} are not rigid transforms "
                         "(rotation block must be orthonormal with det +1 within 1e-6, last row [0 0 0 1])")
    return T


def _unit(name: str, v, N: int) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    v = np.broadcast_to(v, (N, 3)) if v.shape == (3,) else _finite(name, v, (3,))
    if v.shape[0] != N or not np.isfinite(v).all():
        raise ValueError(f"IK target {name}: expected (3,) or ({N}, 3) finite vectors, got {v.shape}")
    norm = np.linalg.norm(v, axis=1)
    if (np.abs(norm - 1.0) > 1e-6).any():
        raise ValueError(f"IK target {name}: vectors must have unit length (within 1e-6), got norms "
                         f"in [{norm.min():.6g}, {norm.max():.6g}]")
    return np.array(v)


def _bounds(name: str, lo, hi, N: int, allowed: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    lo = np.broadcast_to(np.asarray(lo, dtype=float), (N,)).copy()
    hi = np.broadcast_to(np.asarray(hi, dtype=float), (N,)).copy()
    ok = np.isfinite(lo) & np.isfinite(hi) & (lo <= hi) & (lo >= allowed[0]) & (hi <= allowed[1])
    if not ok.all():
        raise ValueError(f"IK target {name}: bounds must be finite with lower <= upper within "
                         f"[{allowed[0]:.6g}, {allowed[1]:.6g}] rad; bad target(s) {np.flatnonzero(~ok)[:10].tolist()}")
    return lo, hi


def pose_params(T: np.ndarray) -> np.ndarray:
    """Target parameters of full poses (N, 4, 4): position, then the rotation column by column (N, 12)."""
    return np.concatenate([T[:, :3, 3], T[:, :3, :3].transpose(0, 2, 1).reshape(-1, 9)], axis=1)


@dataclass(frozen=True)
class PoseTarget:
    """Full-pose targets ``T`` (N, 4, 4) [m]."""

    T: np.ndarray
    kind = "pose"
    free_names = ()

    def pack(self):
        C = pose_params(_check_pose("T", self.T))
        return C, np.zeros((len(C), 0)), np.zeros((len(C), 0))


@dataclass(frozen=True)
class PositionTarget:
    """Tool positions ``x`` (N, 3) [m]; orientation free."""

    x: np.ndarray
    kind = "position"
    free_names = ()

    def pack(self):
        x = _finite("x", self.x, (3,))
        return x.copy(), np.zeros((len(x), 0)), np.zeros((len(x), 0))


@dataclass(frozen=True)
class AxisFreeTarget:
    """Pose ``T @ Rot(axis, phi)`` with ``phi`` free in ``[lower, upper]`` [rad].

    ``axis`` (3,) or (N, 3): unit vector in the target frame.
    """

    T: np.ndarray
    axis: Sequence[float] | np.ndarray = (0.0, 0.0, 1.0)
    lower: float | np.ndarray = -math.pi
    upper: float | np.ndarray = math.pi
    kind = "axis_free"
    free_names = ("phi",)

    def pack(self):
        T = _check_pose("T", self.T)
        N = len(T)
        k = _unit("axis", self.axis, N)
        lo, hi = _bounds("lower/upper", self.lower, self.upper, N, (-2 * math.pi, 2 * math.pi))
        C = np.concatenate([pose_params(T), k], axis=1)
        return C, lo[:, None], hi[:, None]


@dataclass(frozen=True)
class ConeTarget:
    """Position ``x`` (N, 3) [m] with the tool axis at an angle in ``[lower, upper]`` to ``direction``.

    ``direction`` (3,) or (N, 3) unit vectors (base frame); ``tool_axis`` unit vector in
    the tool frame; ``0 <= lower <= upper <= pi`` [rad]. Rotation about the tool axis is free.
    """

    x: np.ndarray
    direction: Sequence[float] | np.ndarray
    lower: float | np.ndarray
    upper: float | np.ndarray
    tool_axis: Sequence[float] = (0.0, 0.0, 1.0)
    kind = "cone"
    free_names = ("theta", "psi")

    def pack(self):
        x = _finite("x", self.x, (3,))
        N = len(x)
        d = _unit("direction", self.direction, N)
        a = _unit("tool_axis", self.tool_axis, N)
        lo, hi = _bounds("lower/upper", self.lower, self.upper, N, (0.0, math.pi))
        e1, e2 = _orthonormal_pair(d)
        C = np.concatenate([x, a, d, e1, e2], axis=1)
        slo = np.stack([lo, np.full(N, -PSI_RANGE)], axis=1)
        shi = np.stack([hi, np.full(N, PSI_RANGE)], axis=1)
        return C, slo, shi


def _orthonormal_pair(d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors completing each row of ``d`` to a right-handed frame."""
    helper = np.where(np.abs(d[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    e1 = np.cross(d, helper)
    e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
    return e1, np.cross(d, e1)


Target = PoseTarget | PositionTarget | AxisFreeTarget | ConeTarget


# ----------------------------------------------------------------------------- residuals

def _rodrigues(k: ca.SX, phi: ca.SX) -> ca.SX:
    K = ca.skew(k)
    return ca.SX.eye(3) + ca.sin(phi) * K + (1 - ca.cos(phi)) * ca.mtimes(K, K)


def residual(kin: Kinematics, kind: str) -> tuple[ca.SX, ca.SX, ca.SX, ca.SX, float]:
    """Symbolic residual of one target kind.

    Returns ``(z, p, c, e, rot_norm)``: decision vector (joints, then free variables),
    design vector, target parameters, residual (3 position rows [m] first) and the
    norm scale of the rotation rows (see :mod:`casadi_models.ik_driver`).
    """
    if kind not in KINDS:
        raise ValueError(f"unknown IK target kind {kind!r}; allowed: {list(KINDS)}")
    n = kin.n
    nf, nc = SIZES[kind]
    z = ca.SX.sym("z", n + nf)
    p = ca.SX.sym("p", kin.p.numel())
    c = ca.SX.sym("c", nc)
    T = kin.fk_fn(z[:n], p)
    x, R = T[:3, 3], T[:3, :3]
    e_pos = x - c[:3]
    if kind == "position":
        return z, p, c, e_pos, 1.0
    if kind in ("pose", "axis_free"):
        Rt = ca.reshape(c[3:12], 3, 3)
        if kind == "axis_free":
            Rt = ca.mtimes(Rt, _rodrigues(c[12:15], z[n]))
        return z, p, c, ca.vertcat(e_pos, ca.reshape(R - Rt, 9, 1)), math.sqrt(8.0)
    a, d, e1, e2 = c[3:6], c[6:9], c[9:12], c[12:15]
    theta, psi = z[n], z[n + 1]
    want = ca.cos(theta) * d + ca.sin(theta) * (ca.cos(psi) * e1 + ca.sin(psi) * e2)
    return z, p, c, ca.vertcat(e_pos, ca.mtimes(R, a) - want), 2.0


def residual_function(kin: Kinematics, kind: str) -> tuple[ca.Function, float]:
    """``resjac(z, p, c) -> (e, J)`` with a dense Jacobian, and the rotation norm scale."""
    z, p, c, e, rot_norm = residual(kin, kind)
    J = ca.densify(ca.jacobian(e, z))
    return ca.Function("resjac", [z, p, c], [e, J], ["z", "p", "c"], ["e", "J"], {"cse": True}), rot_norm


# ----------------------------------------------------------------------------- compiled engine

class _Opts(ctypes.Structure):
    _fields_ = [("max_iter", ctypes.c_int), ("restarts", ctypes.c_int), ("tol_pos", ctypes.c_double),
                ("tol_rot", ctypes.c_double), ("polish", ctypes.c_double), ("w_rot", ctypes.c_double),
                ("mu0", ctypes.c_double)]


@dataclass(frozen=True)
class Engine:
    """A compiled IK library for one arm and target kind."""

    kind: str
    nq: int
    nf: int
    nc: int
    np_: int
    path: str
    fn: object = field(repr=False, compare=False)


def _sources(kin: Kinematics, kind: str) -> dict[str, str]:
    f, rot_norm = residual_function(kin, kind)
    cg = ca.CodeGenerator("resjac.c", {"with_header": False, "with_export": False})
    cg.add(f)
    gen = cg.dump()
    nq, nz = kin.n, f.size1_in(0)
    defines = {"NQ": nq, "NF": nz - nq, "NZ": nz, "NE": f.size1_out(0), "NC": f.size1_in(2),
               "SZ_ARG": f.sz_arg(), "SZ_RES": f.sz_res(), "SZ_IW": f.sz_iw(), "SZ_W": f.sz_w(),
               "ROT_NORM": repr(float(rot_norm))}
    head = "".join(f"#define {k} {v}\n" for k, v in defines.items())
    return {"resjac.c": gen, "ik.c": head + '#include "resjac.c"\n' + C_SOURCE}


def _arm_text(kin: Kinematics) -> str:
    path = Path(kin.arm.path)
    return path.read_text() if path.exists() else repr(kin.arm)


_ENGINES: dict[tuple, tuple[Kinematics, Engine]] = {}


def _build_engine(kin: Kinematics, kind: str, cache_dir: str) -> Engine:
    sources = _sources(kin, kind)
    arm_hash = hashlib.sha256(_arm_text(kin).encode()).hexdigest()
    lib = compile_library(sources, "ik.c", group="ik", cache_dir=cache_dir, extra_key=(arm_hash, kind))
    dll = load_library(str(lib))
    fn = dll.ik_solve
    dp, i8, i32 = (np.ctypeslib.ndpointer(t, flags="C_CONTIGUOUS") for t in (np.float64, np.int8, np.int32))
    states = ctypes.c_void_p  # (N,) uint64 start states, or NULL
    fn.argtypes = [ctypes.c_long, dp, ctypes.c_long, dp, dp, dp, ctypes.c_long, dp, dp, dp, ctypes.c_uint64,
                   states, ctypes.POINTER(_Opts), ctypes.c_int, dp, i8, dp, dp, i32, i32]
    fn.restype = ctypes.c_int
    nf, nc = SIZES[kind]
    return Engine(kind, kin.n, nf, nc, kin.p.numel(), str(lib), fn)


def engine(kin: Kinematics, kind: str = "pose", cache_dir: str | os.PathLike | None = None) -> Engine:
    """The compiled engine of ``kin`` for ``kind`` (compiled on first use, then cached on disk)."""
    if kind not in KINDS:
        raise ValueError(f"unknown IK target kind {kind!r}; allowed: {list(KINDS)}")
    key = (id(kin), kind, cache_dir, os.environ.get(CACHE_ENV) if cache_dir is None else None)
    hit = _ENGINES.get(key)
    if hit is not None:
        return hit[1]
    cache = str(Path(cache_dir) if cache_dir is not None else default_cache_dir())
    if key not in _ENGINES:  # the Kinematics is kept with its engine, so its id stays unique
        _ENGINES[key] = (kin, _build_engine(kin, kind, cache))
    return _ENGINES[key][1]


@dataclass(frozen=True)
class PackedTarget:
    """A batch of targets already checked and packed (``target.pack()`` once, rows reused):
    for callers that solve the same targets for many designs. ``rows`` picks a subset."""

    kind: str
    free_names: tuple[str, ...]
    C: np.ndarray
    lo: np.ndarray
    hi: np.ndarray

    @classmethod
    def of(cls, target) -> "PackedTarget":
        C, lo, hi = target.pack()
        return cls(target.kind, tuple(target.free_names), C, lo, hi)

    def rows(self, idx: np.ndarray) -> "PackedTarget":
        return PackedTarget(self.kind, self.free_names, self.C[idx], self.lo[idx], self.hi[idx])

    def pack(self):
        return self.C, self.lo, self.hi


# ----------------------------------------------------------------------------- public entry point

def _as_target(T) -> Target:
    if isinstance(T, (PoseTarget, PositionTarget, AxisFreeTarget, ConeTarget, PackedTarget)):
        return T
    if isinstance(T, (np.ndarray, list, tuple)):
        return PoseTarget(np.asarray(T, dtype=float))
    raise ValueError(f"IK target: got {type(T).__name__}; pass an (N, 4, 4) array or a "
                     "PoseTarget / PositionTarget / AxisFreeTarget / ConeTarget")


def _seed_postures(kin: Kinematics, q0, N: int, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    n = kin.n
    if q0 is None:
        return np.broadcast_to((lo + hi) / 2, (N, n)).copy()
    Q = np.asarray(q0, dtype=float)
    if Q.shape == (n,):
        Q = np.broadcast_to(Q, (N, n))
    if Q.shape != (N, n):
        raise ValueError(f"IK q0: shape {Q.shape}, expected ({n},) or ({N}, {n}) for arm {kin.arm.name}")
    if not np.isfinite(Q).all():
        raise ValueError("IK q0: non-finite values (NaN or inf)")
    out = (Q < lo - 1e-12) | (Q > hi + 1e-12)
    if out.any():
        r, j = np.argwhere(out)[0]
        a, b = (lo[r, j], hi[r, j]) if lo.ndim == 2 else (lo[j], hi[j])
        raise ValueError(f"IK q0[{r}, {j}] = {Q[r, j]:.6g} outside the joint limits "
                         f"[{a:.6g}, {b:.6g}] of arm {kin.arm.name} joint {j + 1}")
    return np.clip(Q, lo, hi)


def _seed_free(kin: Kinematics, target: Target, Q: np.ndarray, p: np.ndarray, C: np.ndarray,
               slo: np.ndarray, shi: np.ndarray) -> np.ndarray:
    """Initial free variables: the values that fit the seed posture best, within bounds."""
    if slo.shape[1] == 0:
        return np.zeros((len(Q), 0))
    if isinstance(target, ConeTarget):
        if p.ndim == 2:  # one design per row: the forward kinematics per distinct design
            U, inv = np.unique(p, axis=0, return_inverse=True)
            inv = np.asarray(inv).reshape(-1)
            R = np.empty((len(Q), 3, 3))
            for u in range(len(U)):
                rows = np.flatnonzero(inv == u)
                R[rows] = kin.fk(Q[rows], U[u]).reshape(-1, 4, 4)[:, :3, :3]
        else:
            R = kin.fk(Q, p)[:, :3, :3]
        v = np.einsum("nij,nj->ni", R, C[:, 3:6])
        d, e1, e2 = C[:, 6:9], C[:, 9:12], C[:, 12:15]
        theta = np.arccos(np.clip(np.einsum("ni,ni->n", v, d), -1, 1))
        psi = np.arctan2(np.einsum("ni,ni->n", v, e2), np.einsum("ni,ni->n", v, e1))
        return np.clip(np.stack([theta, psi], axis=1), slo, shi)
    return (slo + shi) / 2


# Target starts per OpenMP thread, below which a batch stays on fewer threads. A failing start
# costs ~40 LM iterations of ~1 us, so 16 starts are ~0.5 ms of work, well above a thread's
# wake-up; the co-design loop's small escalation calls (~90 a generation) gain: 128 -> 16 took
# benchmarks/codesign.py's default from a median 78.6 to 85.5 designs/s (random designs, idle).
MIN_TARGETS_PER_THREAD = 16


def env_threads() -> int | None:
    """Threads asked for by ``$OMP_NUM_THREADS`` (its first entry), or None when unset.

    Snakemake sets it to a job's ``threads`` (and so does a batch job's script), so a
    cluster job uses the cores it asked for, not every core of a shared node.
    """
    raw = os.environ.get("OMP_NUM_THREADS", "").strip()
    if not raw:
        return None
    first = raw.split(",")[0].strip()
    if not first.isdigit() or not 1 <= int(first) <= 1024:
        raise ValueError(f"environment variable OMP_NUM_THREADS = {raw!r}; "
                         "expected an integer in [1, 1024] (or a comma list starting with one)")
    return int(first)


def threads_for(requested: int, N: int, starts: int = 1) -> int:
    """OpenMP threads used for a batch of N targets of up to ``starts`` starts each when
    ``requested`` are asked for: one per MIN_TARGETS_PER_THREAD target starts (a batch of few
    targets with many restarts each, e.g. the reach escalation's random rounds, is as much
    work as a large batch of single starts).

    ``requested`` = 0 means ``$OMP_NUM_THREADS`` if set (see `env_threads`), else all
    cores this process may run on.
    """
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    want = requested or env_threads() or cores
    return max(1, min(want, N * max(1, starts) // MIN_TARGETS_PER_THREAD, N))


def solve_ik(kin: Kinematics, T, p=None, q0=None, seed: int = 0, options: IKOptions | None = None,
             keys: np.ndarray | None = None) -> IKResult:
    """Solve a batch of IK targets for one arm and one design vector (or one per target).

    Parameters
    ----------
    kin : Kinematics of the arm.
    T : (N, 4, 4) full-pose targets [m, base frame], or a target object (module docstring).
    p : design vector (SI); None = ``arm.p0``; or (N, n_p): one design per target (one call
        for the targets of many candidate designs, each within its own joint limits).
    q0 : (n,) or (N, n) seed postures within the joint limits [rad or m]; None = mid-range.
    seed : integer seed of the restart postures, or (N,) one per target.
    options : :class:`IKOptions`.
    keys : (N,) non-negative integers keying each target's restart stream in place of its row
        index (default): with ``seed``, the same (seed, key) gives the same restarts in any batch.

    Returns
    -------
    IKResult ; unreachable targets have ``success = False`` (no exception).

    Raises
    ------
    ValueError for non-finite or wrongly shaped targets, seeds or design vectors.
    """
    opts = options or IKOptions()
    target = _as_target(T)
    C, slo, shi = target.pack()
    N = C.shape[0]
    P = None if p is None else np.asarray(p, dtype=float)
    if P is not None and P.ndim == 2:
        if P.shape != (N, kin.p.numel()):
            raise ValueError(f"IK design vectors p: shape {P.shape}, expected ({N}, {kin.p.numel()}) "
                             f"(one per target) for arm {kin.arm.name}")
        pv, lo, hi = _row_designs(kin, P)
    else:
        pv = kin.arm.p0 if p is None else kin.arm.design_vector(p)
        lo, hi = kin.arm.joint_limits(pv)
    if not np.isfinite(pv).all():
        raise ValueError(f"IK design vector p: non-finite values {pv.tolist()[:8]}")
    seeds = np.asarray(seed)
    if not np.issubdtype(seeds.dtype, np.integer) or np.any(seeds < 0) or seeds.ndim > 1 or (
            seeds.ndim == 1 and seeds.shape != (N,)):
        raise ValueError(f"IK seed: {seed!r}; must be a non-negative integer (or one per target)")
    Q = _seed_postures(kin, q0, N, lo, hi)
    S = _seed_free(kin, target, Q, pv, C, slo, shi)
    eng = engine(kin, target.kind, opts.cache_dir)
    Z0 = np.ascontiguousarray(np.concatenate([Q, S], axis=1))
    nz = eng.nq + eng.nf
    Z = np.empty((N, nz))
    succ, pe, re = np.empty(N, np.int8), np.empty(N), np.empty(N)
    its, starts = np.empty(N, np.int32), np.empty(N, np.int32)
    o = _Opts(opts.max_iter, opts.restarts, opts.tol_pos_m, opts.tol_rot_rad, opts.polish, opts.w_rot, opts.mu0)
    c64 = lambda a: np.ascontiguousarray(a, dtype=np.float64).reshape(-1)  # noqa: E731
    pbuf = c64(pv) if pv.size else np.zeros(1)
    p_stride = eng.np_ if pv.ndim == 2 else 0
    q_stride = eng.nq if lo.ndim == 2 else 0
    states = None
    if keys is not None or seeds.ndim == 1:
        states = stream_states(seeds, np.arange(N) if keys is None else np.asarray(keys), N)
    eng.fn(N, pbuf, p_stride, c64(C), c64(lo), c64(hi), q_stride, c64(slo) if slo.size else np.zeros(1),
           c64(shi) if shi.size else np.zeros(1), Z0, int(seeds.reshape(-1)[0] if seeds.ndim else seeds) & (2**64 - 1),
           None if states is None else states.ctypes.data_as(ctypes.c_void_p), ctypes.byref(o), threads_for(opts.threads, N, 1 + opts.restarts), Z, succ, pe, re, its, starts)
    return IKResult(success=succ.astype(bool), q=Z[:, :eng.nq].copy(), pos_err_mm=pe * 1e3, rot_err_rad=re,
                    iterations=its.astype(int), starts=starts.astype(int), free=Z[:, eng.nq:].copy(),
                    free_names=tuple(target.free_names), kind=target.kind)


def stream_states(seed, keys: np.ndarray, N: int) -> np.ndarray:
    """(N,) start states of the driver's restart streams: seed ^ (0xD1B54A32D192ED03 (key + 1))
    mod 2^64, per row (``seed`` an integer or (N,)); what the driver computes itself for
    key = row index."""
    k = np.asarray(keys)
    if k.shape != (N,) or not np.issubdtype(k.dtype, np.integer) or np.any(k < 0):
        raise ValueError(f"IK keys: expected ({N},) non-negative integers, got shape {k.shape}")
    s = np.broadcast_to(np.asarray(seed).astype(np.uint64), (N,))
    with np.errstate(over="ignore"):
        mixed = np.uint64(0xD1B54A32D192ED03) * (k.astype(np.uint64) + np.uint64(1))
    return np.ascontiguousarray(s ^ mixed, dtype=np.uint64)


def _row_designs(kin: Kinematics, P: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per-row design vectors (N, n_p) and their joint limits (N, n) each, limits resolved once
    per run of equal consecutive rows (a batch holds each design's targets together); (n,) once
    for all rows when no limit names a design variable."""
    if kin.arm.fixed_limits:
        return (P, *kin.arm.joint_limits(P[0] if len(P) else None))
    first = np.flatnonzero(np.concatenate([[True], np.any(P[1:] != P[:-1], axis=1)])) if len(P) else np.zeros(0, int)
    lims = [kin.arm.joint_limits(P[k]) for k in first]
    runs = np.diff(np.append(first, len(P)))
    lo = np.repeat(np.array([a for a, _ in lims]).reshape(len(first), kin.n), runs, axis=0)
    hi = np.repeat(np.array([b for _, b in lims]).reshape(len(first), kin.n), runs, axis=0)
    return P, lo, hi


def pose_errors(kin: Kinematics, q: np.ndarray, T: np.ndarray, p=None) -> tuple[np.ndarray, np.ndarray]:
    """True errors of postures ``q`` (N, n) against full-pose targets ``T`` (N, 4, 4).

    Independent of the compiled engine (uses the CasADi FK through ``kin.fk``). Returns
    the position error [m] and the rotation angle of ``R_t^T R`` [rad], each (N,).
    """
    F = kin.fk(np.atleast_2d(q), p)
    pos = np.linalg.norm(F[:, :3, 3] - T[:, :3, 3], axis=1)
    M = np.einsum("nji,njk->nik", T[:, :3, :3], F[:, :3, :3])
    # angle from the skew part and the trace together: accurate near 0 and near pi
    w = np.stack([M[:, 2, 1] - M[:, 1, 2], M[:, 0, 2] - M[:, 2, 0], M[:, 1, 0] - M[:, 0, 1]], axis=1)
    rot = np.arctan2(np.linalg.norm(w, axis=1) / 2, (np.trace(M, axis1=1, axis2=2) - 1) / 2)
    return pos, rot
