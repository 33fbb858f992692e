"""Co-simulate trajectories through an arm_servo FMU (FMI 2.0 or 3.0 Co-Simulation) with fmpy.

:class:`FMUInstance` is the model-independent part (also under the arm_dynamics FMU's
:class:`pipeline.fmu.dynamics.check.DynamicsFMU`). The FMU is extracted and instantiated once; every further run calls ``reset()`` and
passes the same instance to :func:`fmpy.simulate_fmu` (fresh instantiations leak).
An FMU error status (e.g. a NaN input) is returned as a failed :class:`SimResult`
with the FMU's own message, never raised.
"""
from __future__ import annotations

import logging
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.simulation import instantiate_fmu

from pipeline.fmu.servo.model import FLAGS, POSE_NAMES

log = logging.getLogger("pipeline.fmu.simulate")

# fmpy's native logger proxy keeps ONE global pointer to the most recently registered
# Python logger. If that callback is freed (its FMU instance closed) and an older instance
# logs, the process segfaults. So every instance logs through one module-level sink, and
# the callback structures are never freed.
_MESSAGES: list[str] = []
_KEEP_ALIVE: list = []


def _log_sink(env, instance, status, category, message) -> None:
    _MESSAGES.append(message.decode(errors="replace") if isinstance(message, bytes) else str(message))


def _log_sink3(env, status, category, message) -> None:
    """FMI 3.0's logMessage callback (no instance name argument)."""
    _log_sink(env, None, status, category, message)


@dataclass
class SimResult:
    """Outcome of one co-simulation.

    ``ok`` is False when the FMU returned an error status; ``message`` is then the
    FMU's log message and ``t_fail`` [s] the last communication point reached.
    ``t`` (k,), ``q``, ``qd``, ``qdd`` (k, n), ``pose`` (k, 12: position [m], rotation
    column by column), ``flags`` name -> (k, n) bool (``pos_limit``, ``vel_limit``,
    ``acc_limit``; raised if the condition held during the step ending at ``t``).
    """

    ok: bool
    message: str = ""
    t_fail: float | None = None
    t: np.ndarray = field(default_factory=lambda: np.zeros(0))
    q: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    qd: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    qdd: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    pose: np.ndarray = field(default_factory=lambda: np.zeros((0, 12)))
    flags: dict[str, np.ndarray] = field(default_factory=dict)


def input_signals(t: np.ndarray, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
    """The structured input array of fmpy (``time``, ``q1_ref``, ``qd1_ref``, ... ) from (k, n) arrays."""
    n = q.shape[1]
    names = ["time"] + [f"{v}{k}_ref" for k in range(1, n + 1) for v in ("q", "qd", "qdd")]
    sig = np.zeros(t.size, dtype=[(nm, np.float64) for nm in names])
    sig["time"] = t
    for i in range(n):
        sig[f"q{i + 1}_ref"], sig[f"qd{i + 1}_ref"], sig[f"qdd{i + 1}_ref"] = q[:, i], qd[:, i], qdd[:, i]
    return sig


class FMUInstance:
    """One extracted, instantiated Co-Simulation FMU (FMI 2.0 or 3.0), reused for many runs.

    The model-independent part of :class:`ServoFMU` and of the arm_dynamics FMU's wrapper
    (:mod:`pipeline.fmu.dynamics.check`). Use as a context manager (or call :meth:`close`)
    so that the instance is freed and the extraction folder removed.
    """

    outputs: list[str] = []

    def __init__(self, fmu_path: str | Path):
        self.path = str(fmu_path)
        self.model_description = read_model_description(self.path, validate=True)
        self.n = sum(1 for v in self.model_description.modelVariables if v.name.endswith("_ref")) // 3
        self._dir = tempfile.mkdtemp(prefix=f"{self.model_description.coSimulation.modelIdentifier}_")
        extract(self.path, unzipdir=self._dir)
        fmi3 = self.model_description.fmiVersion == "3.0"
        self.fmu = instantiate_fmu(self._dir, self.model_description, "CoSimulation",
                                   logger=_log_sink3 if fmi3 else _log_sink)
        _KEEP_ALIVE.append(self.fmu.logMessage if fmi3 else self.fmu.callbacks)
        self._used = False
        self._last_t = 0.0

    def _step_finished(self, time: float, recorder) -> bool:
        self._last_t = float(time)
        return True

    def run(self, t: np.ndarray, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray,
            start_values: dict[str, float | int], step: float) -> tuple[np.ndarray | None, str, float]:
        """Co-simulate reference arrays (k,), (k, n) x 3 from t[0] to t[-1] at communication step ``step`` [s].

        Returns (fmpy's structured result or None on an FMU error, the FMU's message, the
        last communication time reached [s]).
        """
        if q.shape[1] != self.n:
            raise ValueError(f"{self.path}: FMU has {self.n} joints, trajectory has {q.shape[1]}")
        if self._used:
            self.fmu.reset()
        self._used, self._last_t = True, float(t[0])
        _MESSAGES.clear()
        try:
            res = simulate_fmu(self.path, validate=False, start_time=float(t[0]), stop_time=float(t[-1]),
                               output_interval=step, start_values=dict(start_values),
                               input=input_signals(t, q, qd, qdd), output=self.outputs,
                               model_description=self.model_description, fmu_instance=self.fmu,
                               step_finished=self._step_finished)
        except FMICallException as exc:
            msg = "; ".join(_MESSAGES) or str(exc)
            log.warning("FMU error at t = %.6g s: %s", self._last_t, msg)
            return None, msg, self._last_t
        return res, "", self._last_t

    def close(self) -> None:
        """Free the instance, unload the library, remove the extracted files."""
        if getattr(self, "fmu", None) is not None:
            self.fmu.freeInstance()
            self.fmu = None
        shutil.rmtree(self._dir, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class ServoFMU(FMUInstance):
    """One extracted, instantiated arm_servo FMU, reused for many simulations."""

    def __init__(self, fmu_path: str | Path):
        super().__init__(fmu_path)
        self.outputs = ([f"{v}{k}" for v in ("q", "qd", "qdd") for k in range(1, self.n + 1)]
                        + list(POSE_NAMES) + [f"{f}{k}" for f in FLAGS for k in range(1, self.n + 1)])

    def simulate(self, t: np.ndarray, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray,
                 start_values: dict[str, float | int], step: float) -> SimResult:
        """Co-simulate reference arrays (k,), (k, n) x 3 from t[0] to t[-1] at communication step ``step`` [s]."""
        res, msg, t_last = self.run(t, q, qd, qdd, start_values, step)
        if res is None:
            return SimResult(ok=False, message=msg, t_fail=t_last)
        return self._unpack(res)

    def _unpack(self, res: np.ndarray) -> SimResult:
        cols = lambda v: np.column_stack([res[f"{v}{k}"] for k in range(1, self.n + 1)])  # noqa: E731
        return SimResult(ok=True, t=np.asarray(res["time"], dtype=float), q=cols("q"), qd=cols("qd"),
                         qdd=cols("qdd"), pose=np.column_stack([res[p] for p in POSE_NAMES]),
                         flags={f: cols(f).astype(bool) for f in FLAGS})
