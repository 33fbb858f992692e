"""The validated config section ``tomato_harvest`` as frozen settings (SI units), with the
checks a JSON schema cannot make (ordered ranges, consistent bands). Errors name the field."""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from pipeline.toolkit.stems import StemSectors as TaskSpace

SECTION = "tomato_harvest"
DESIGN_NAMES = ("d1", "d3", "d5", "d7")
REGIONS = ("I front", "II back", "III left", "IV right")
MM = 1e-3


def _fail(field: str, got: Any, allowed: str) -> None:
    raise ValueError(f"config {SECTION}.{field}: got {got!r}; allowed: {allowed}")


def _range(value: Any, field: str, lo: float = -math.inf, hi: float = math.inf, strict: bool = False) -> tuple[float, float]:
    """``[a, b]`` with ``lo <= a <= b <= hi`` (``a < b`` if ``strict``)."""
    a, b = (float(v) for v in value)
    ok = all(math.isfinite(v) for v in (a, b)) and lo <= a and b <= hi and (a < b if strict else a <= b)
    if not ok:
        _fail(field, list(value), f"finite [lower, upper] with {lo} <= lower {'<' if strict else '<='} upper <= {hi}")
    return a, b


@dataclass(frozen=True)
class Picking:
    """Posture-free picking: bands of |eps| [rad] and IK options."""

    acceptable: tuple[float, float]   # Eq. 15 band of the angle tool Z - peduncle [rad]
    bands: tuple[float, ...]          # widening bounds of |eps| = |pi/2 - alpha| [rad]
    restarts: int
    max_iter: int
    tol_pos_m: float
    tol_rot_rad: float
    discrete_step: float              # Algorithm 1 step [rad]

    @property
    def half_width(self) -> float:
        """|eps| bound of the acceptable band [rad]."""
        return self.acceptable[1] - math.pi / 2


@dataclass(frozen=True)
class NSGA2:
    pop_size: int
    n_gen: int
    pc: float
    pm: float
    eta_c: float
    eta_m: float


@dataclass(frozen=True)
class Choice:
    rule: str
    weight_L: float


@dataclass(frozen=True)
class Validation:
    sweep_points: int
    sweep: dict[str, tuple[float, float]]   # [m]
    sphere_vectors: int
    sphere_stem_angle: float                # [rad]
    traversal_step: float                   # [m]


@dataclass(frozen=True)
class Settings:
    arm: str
    task: TaskSpace
    picking: Picking
    nsga2: NSGA2
    choice: Choice
    designs: dict[str, np.ndarray]           # name -> (d1, d3, d5, d7) [m]
    validation: Validation


def task_space(c: Mapping[str, Any]) -> TaskSpace:
    box = [_range(c["workspace_mm"][a], f"task_space.workspace_mm.{a}", strict=True) for a in "xyz"]
    counts = tuple(int(v) for v in c["region_counts"])
    if sum(counts) < 1:
        _fail("task_space.region_counts", list(counts), "at least one peduncle per bunch")
    if max(counts) > c["n_endpoints"]:
        _fail("task_space.region_counts", list(counts), f"each <= n_endpoints = {c['n_endpoints']}")
    rad = lambda v, f, lo, hi: tuple(math.radians(x) for x in _range(v, f, lo, hi))  # noqa: E731
    return TaskSpace(
        lo=np.array([b[0] for b in box]) * MM, hi=np.array([b[1] for b in box]) * MM,
        n_models=int(c["n_models"]), n_endpoints=int(c["n_endpoints"]),
        stem_angle=rad(c["stem_angle_deg"], "task_space.stem_angle_deg", 0, 180),
        stem_azimuth=rad(c["stem_azimuth_deg"], "task_space.stem_azimuth_deg", -180, 180),
        stem_len=c["stem_vector_mm"] * MM, pick_offset=c["picking_offset_mm"] * MM,
        peduncle_len=c["peduncle_vector_mm"] * MM, min_angle_to_stem=math.radians(c["min_angle_to_stem_deg"]),
        region_counts=counts, max_redraws=int(c["max_redraws"]), where=f"{SECTION}.task_space")


def picking(c: Mapping[str, Any]) -> Picking:
    lo, hi = _range(c["acceptable_deg"], "picking.acceptable_deg", 0, 180, strict=True)
    if not math.isclose(lo + hi, 180.0):
        _fail("picking.acceptable_deg", [lo, hi], "a band symmetric about 90 deg (Eq. 2: eps = 90 - alpha)")
    bands = [float(b) for b in c["bands_deg"]]
    if any(b2 <= b1 for b1, b2 in zip(bands, bands[1:])):
        _fail("picking.bands_deg", bands, "strictly increasing values in [0, 90]")
    if not any(math.isclose(b, hi - 90.0) for b in bands):
        _fail("picking.bands_deg", bands, f"must contain the acceptable half-width {hi - 90.0:g} deg")
    return Picking(acceptable=(math.radians(lo), math.radians(hi)), bands=tuple(math.radians(b) for b in bands),
                   restarts=int(c["restarts"]), max_iter=int(c["max_iter"]), tol_pos_m=c["tol_pos_mm"] * MM,
                   tol_rot_rad=math.radians(c["tol_rot_deg"]), discrete_step=math.radians(c["discrete_step_deg"]))


def design(c: Mapping[str, Any], field: str) -> np.ndarray:
    """(d1, d3, d5, d7) [m] from a mapping in mm."""
    return np.array([float(c[k]) for k in DESIGN_NAMES]) * MM


def validation(c: Mapping[str, Any]) -> Validation:
    sweep = {k: tuple(v * MM for v in _range(c["sweep_mm"][k], f"validation.sweep_mm.{k}", 1e-3, 2000, strict=True))
             for k in DESIGN_NAMES}
    return Validation(int(c["sweep_points"]), sweep, int(c["sphere_vectors"]),
                      math.radians(c["sphere_stem_angle_deg"]), c["traversal_step_mm"] * MM)


def settings(section: Mapping[str, Any]) -> Settings:
    """Frozen settings from the filled config section (see :func:`section_with_defaults`)."""
    n = section["nsga2"]
    ch = section["choice"]
    return Settings(
        arm=str(section["arm"]), task=task_space(section["task_space"]), picking=picking(section["picking"]),
        nsga2=NSGA2(int(n["pop_size"]), int(n["n_gen"]), float(n["pc"]), float(n["pm"]), float(n["eta_c"]),
                    float(n["eta_m"])),
        choice=Choice(str(ch["rule"]), float(ch["weight_L"])),
        designs={k: design(v, f"designs_mm.{k}") for k, v in section["designs_mm"].items()},
        validation=validation(section["validation"]))


def section_with_defaults(section: Mapping[str, Any] | None = None) -> dict:
    """A copy of ``tomato_harvest`` validated against its schema with the defaults filled
    (the Snakefile does the same for the workflow; tests use this)."""
    from snakemake.utils import validate

    from pipeline.core.config import SCHEMA

    out = copy.deepcopy(dict(section or {}))
    validate(out, str(SCHEMA.parent / f"{SECTION}.schema.yaml"))
    return out
