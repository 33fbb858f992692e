"""Native OMPL planning: eight single-query planners without a Python call per state.

Two shared libraries, compiled once and cached in ``results/_build`` (see
:mod:`casadi_models.codegen`):

* ``ompl_driver/<key>/lib.so``: ``ompl_native.cpp`` built with g++ against the system OMPL
  (Debian bookworm's ``libompl-dev`` 1.5.2, installed by ``bin/system-deps``), which has all
  eight planners of vine_prune's comparison (the PyPI wheel binds five). One build per machine
  and OMPL version.
* ``clearance/<key>/lib.so``: the CasADi-generated C of a scene's clearance Function
  (:func:`pipeline.toolkit.collision.clearance_function`, the capsule model with the scene
  and design as constants), one per scene and design. Its function pointer is the planners' validity
  check, so the C++ model is the Python model's exact expression graph, not a second
  hand-written copy; the tests check it against the independent numpy implementation.

Each query seeds OMPL's RNG (``ompl::RNG::setSeed``) before any OMPL object of that query is
made, so a query's random stream depends only on its seed, not on which queries ran before.
"""
from __future__ import annotations

import ctypes
import glob
import math
import os
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from casadi_models.codegen import compile_library, default_cache_dir, load_library

DRIVER = Path(__file__).with_name("ompl_native.cpp")
# paper name -> OMPL class; the order is the driver's planner id
PLANNERS = {"RRT": "RRT", "LazyRRT": "LazyRRT", "RRTConnect": "RRTConnect", "KPIECE": "KPIECE1",
            "BKPIECE": "BKPIECE1", "LBKPIECE": "LBKPIECE1", "EST": "EST", "SBL": "SBL"}
STATUS = {0: "solution", 1: "checks", 2: "time", 3: "no solution", 4: "samples", 5: "invalid start or goal"}
CXXFLAGS = ("-O2", "-fPIC", "-shared", "-std=c++17")
MAX_WAYPOINTS = 4096


def ompl_include_dir() -> Path:
    """The system OMPL header directory (``/usr/include/ompl-X.Y``)."""
    found = sorted(glob.glob("/usr/include/ompl-*/ompl/geometric/planners/rrt/LazyRRT.h"))
    if not found:
        raise RuntimeError("OMPL C++ headers not found (/usr/include/ompl-*): install libompl-dev and g++ "
                           "(bash bin/system-deps)")
    return Path(found[-1]).parents[4]


@lru_cache(maxsize=None)
def _driver(cache_dir: str) -> ctypes.CDLL:
    inc = ompl_include_dir()
    lib_ompl = sorted(glob.glob("/usr/lib/*/libompl.so.*") + glob.glob("/usr/lib/libompl.so.*"))
    flags = (*CXXFLAGS, f"-I{inc}", "-I/usr/include/eigen3")
    lib = compile_library({"ompl_native.cpp": DRIVER.read_text()}, "ompl_native.cpp", group="ompl_driver",
                          cache_dir=cache_dir, flags=flags, compiler="g++", libs=("-lompl",),
                          extra_key=(str(inc), *(os.path.realpath(p) for p in lib_ompl)))
    dll = load_library(str(lib))
    dp = np.ctypeslib.ndpointer(np.float64, flags="C_CONTIGUOUS")
    i, ll, d = ctypes.c_int, ctypes.c_longlong, ctypes.c_double
    dll.vp_plan.argtypes = [i, i, dp, dp, dp, dp, d, ll, ll, d, ctypes.c_uint, ctypes.c_void_p, i, i, i, i, i, i, dp,
                            ctypes.POINTER(i), ctypes.POINTER(ll), ctypes.POINTER(ll), ctypes.POINTER(ll),
                            ctypes.POINTER(d), ctypes.POINTER(i)]
    dll.vp_plan.restype = i
    dll.vp_clearance.argtypes = [ctypes.c_void_p, i, i, i, i, i, i, dp, dp, dp]
    dll.vp_clearance.restype = None
    dll.vp_ompl_version.restype = ctypes.c_char_p
    return dll


def driver(cache_dir: str | os.PathLike | None = None) -> ctypes.CDLL:
    """The compiled planner library (built on first use, then cached on disk)."""
    return _driver(str(Path(cache_dir) if cache_dir is not None else default_cache_dir()))


def ompl_version() -> str:
    """Version of the system OMPL the driver is built against (e.g. ``1.5.2``)."""
    return driver().vp_ompl_version().decode()


@dataclass(frozen=True)
class NativeCheck:
    """A compiled clearance function: its C pointer and CasADi work sizes."""

    path: str
    fn: int
    sizes: tuple[int, int, int, int]        # sz_arg, sz_res, sz_iw, sz_w
    dll: Any = field(repr=False, compare=False)


_CHECKS: dict[tuple[int, str], tuple[Any, NativeCheck]] = {}


def native_check(clearance, cache_dir: str | os.PathLike | None = None) -> NativeCheck:
    """Compile the CasADi Function ``clearance`` (q -> environment, self) to C, cached per Function."""
    import casadi as ca
    cache = str(Path(cache_dir) if cache_dir is not None else default_cache_dir())
    key = (id(clearance), cache)
    if key not in _CHECKS:
        cg = ca.CodeGenerator("clearance.c", {"with_header": False})
        cg.add(clearance)
        lib = compile_library({"clearance.c": cg.dump()}, "clearance.c", group="clearance", cache_dir=cache,
                              flags=("-O2", "-fPIC", "-shared", "-fno-math-errno"))
        dll = load_library(str(lib))
        fn = ctypes.cast(getattr(dll, clearance.name()), ctypes.c_void_p).value
        sizes = (clearance.sz_arg(), clearance.sz_res(), clearance.sz_iw(), clearance.sz_w())
        _CHECKS[key] = (clearance, NativeCheck(str(lib), fn, sizes, dll))  # keeps the Function alive
    return _CHECKS[key][1]


def native_clearances(check: NativeCheck, Q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Environment and self clearances [m] (N,) of postures Q (N, n) as the native planners see them."""
    Q = np.ascontiguousarray(np.atleast_2d(Q), dtype=np.float64)
    env, own = np.empty(len(Q)), np.empty(len(Q))
    driver().vp_clearance(check.fn, *check.sizes, Q.shape[1], len(Q), Q, env, own)
    return env, own


def plan_native(check: NativeCheck, planner: str, lo: np.ndarray, hi: np.ndarray, q_start: np.ndarray,
                q_goal: np.ndarray, c: Mapping[str, Any], seed: int, self_collision: bool = True) -> dict:
    """One query with one OMPL planner (paper name) in C++; the first solution, not simplified.

    ``c`` holds ``resolution_rad``, ``max_checks``, ``max_samples`` (states drawn by the planner's
    sampler) and ``time_limit_s``; ``seed`` (1 .. 2^32-1) seeds OMPL's RNG for this query.
    Returns success, ``time_s`` (the planner's own wall time, ``solve`` including its setup),
    validity ``checks``, ``samples``, ``vertices`` (states in the planner's graph at the end),
    ``terminated_by`` and the path ``Q`` (k, n) [rad] (empty if no solution).
    """
    if planner not in PLANNERS:
        raise ValueError(f"unknown planner {planner!r}; allowed: {list(PLANNERS)}")
    dll = driver()
    n = len(lo)
    arr = lambda x: np.ascontiguousarray(x, dtype=np.float64)  # noqa: E731
    lo, hi, q0, q1 = arr(lo), arr(hi), arr(q_start), arr(q_goal)
    cap = MAX_WAYPOINTS
    while True:
        buf = np.zeros(cap * n)
        nw, st = ctypes.c_int(), ctypes.c_int()
        ch, sm, vx, t = ctypes.c_longlong(), ctypes.c_longlong(), ctypes.c_longlong(), ctypes.c_double()
        rc = dll.vp_plan(list(PLANNERS).index(planner), n, lo, hi, q0, q1, float(c["resolution_rad"]),
                         int(c["max_checks"]), int(c["max_samples"]), float(c["time_limit_s"]), int(seed), check.fn,
                         *check.sizes, int(self_collision), cap, buf, ctypes.byref(nw), ctypes.byref(ch),
                         ctypes.byref(sm), ctypes.byref(vx), ctypes.byref(t), ctypes.byref(st))
        if rc == -2:          # longer path than the buffer: same seed, same search, larger buffer
            cap = nw.value
            continue
        if rc != 0:
            raise RuntimeError(f"vp_plan failed with code {rc}")
        break
    Q = buf[: nw.value * n].reshape(nw.value, n)
    return {"success": st.value == 0, "time_s": t.value, "checks": int(ch.value), "samples": int(sm.value),
            "vertices": int(vx.value),
            "terminated_by": STATUS[st.value], "Q": Q}


def path_length(Q: np.ndarray) -> float:
    """Joint-space length [rad] of a waypoint path (k, n); NaN if empty."""
    return float(np.linalg.norm(np.diff(Q, axis=0), axis=1).sum()) if len(Q) else math.nan
