"""The Python-callback baseline: OMPL 2.0.1 from PyPI, one Python call per validity check.

This was the study's planner route before the native one (:mod:`pipeline.toolkit.ompl_native`);
``benchmarks/planning.py`` keeps it to measure what the native route gains on the same queries.
The wheel binds only five of the paper's eight planners (no LazyRRT, EST, SBL).
"""
from __future__ import annotations

import math
import time
from typing import Any, Mapping

import numpy as np

from pipeline.toolkit.ompl_native import PLANNERS


def available_planners(names) -> dict[str, bool]:
    """Whether the OMPL Python bindings expose each planner (paper name -> bool)."""
    from ompl import geometric as og
    return {n: hasattr(og, PLANNERS[n]) for n in names}


def _space(lo: np.ndarray, hi: np.ndarray):
    from ompl import base as ob
    space = ob.RealVectorStateSpace(len(lo))
    b = ob.RealVectorBounds(len(lo))
    for i in range(len(lo)):
        b.setLow(i, float(lo[i])); b.setHigh(i, float(hi[i]))
    space.setBounds(b)
    return space


def _state(space, q: np.ndarray):
    s = space.allocState()
    for i, v in enumerate(q):
        s[i] = float(v)
    return s


def plan_python(clearance, self_collision: bool, planner: str, lo: np.ndarray, hi: np.ndarray,
                q_start: np.ndarray, q_goal: np.ndarray, c: Mapping[str, Any], seed: int) -> dict:
    """One query with the wheel's planner (paper name) and the CasADi ``clearance`` called from Python.

    Same settings as :func:`pipeline.toolkit.ompl_native.plan_native` (``resolution_rad``,
    ``max_checks``, ``time_limit_s``, the RNG seeded before the query). Returns success,
    ``time_s``, ``checks``, ``terminated_by`` and the path ``Q`` (k, n) [rad].
    """
    from ompl import base as ob, geometric as og, util as ou
    ou.setLogLevel(ou.LOG_NONE)
    ou.RNG.setSeed(int(seed))
    n = len(lo)
    space = _space(lo, hi)
    ss = og.SimpleSetup(space)
    si = ss.getSpaceInformation()
    checks = [0]

    def valid(s) -> bool:
        checks[0] += 1
        env, own = clearance([s[i] for i in range(n)])
        return bool(float(env) >= 0.0 and (not self_collision or float(own) >= 0.0))

    ss.setStateValidityChecker(valid)
    si.setStateValidityCheckingResolution(c["resolution_rad"] / space.getMaximumExtent())
    ss.setStartAndGoalStates(_state(space, q_start), _state(space, q_goal))
    ss.setPlanner(getattr(og, PLANNERS[planner])(si))
    t0 = time.perf_counter()
    budget, limit = c["max_checks"], c["time_limit_s"]
    ptc = ob.PlannerTerminationCondition(lambda: checks[0] >= budget or time.perf_counter() - t0 >= limit)
    ss.solve(ptc)
    dt = time.perf_counter() - t0
    ok = bool(ss.haveExactSolutionPath())
    Q = np.zeros((0, n))
    if ok:
        path = ss.getSolutionPath()
        Q = np.array([[path.getState(k)[i] for i in range(n)] for k in range(path.getStateCount())])
    return {"success": ok, "time_s": dt, "checks": int(checks[0]), "Q": Q,
            "terminated_by": "solution" if ok else ("time" if dt >= limit else "checks"),
            "path_length_rad": float(np.linalg.norm(np.diff(Q, axis=0), axis=1).sum()) if ok else math.nan}
