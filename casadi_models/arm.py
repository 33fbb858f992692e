"""The arm data model: joints, design variables and the validated :class:`Arm` (SI units).

An arm is a DH table in metres and radians. Table entries (geometry or joint limits) may
name a design variable instead of a number, so one arm describes a whole family of
candidate designs. Readers of arm files (YAML, URDF, views) live in
:mod:`casadi_models.arm_files` and build an :class:`Arm`; this module imports none of them.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

CONVENTIONS = ("standard", "modified")
JOINT_TYPES = ("R", "P")
LENGTH_UNITS = {"m": 1.0, "mm": 1e-3, "cm": 1e-2}
ANGLE_UNITS = {"rad": 1.0, "deg": math.pi / 180.0}


class ArmFileError(ValueError):
    """A malformed arm file; the message names the file, the field and what is allowed."""

    def __init__(self, path: Path | str, fieldname: str, problem: str):
        self.path, self.field, self.problem = str(path), fieldname, problem
        super().__init__(f"{path}: field '{fieldname}': {problem}")


# An entry of the table: a number in SI units or the name of a design variable.
Entry = float | str


@dataclass(frozen=True)
class Joint:
    """One DH row in SI units (m, rad).

    For the standard convention ``a, alpha`` are a_i, alpha_i; for the modified
    (Craig) convention they are a_{i-1}, alpha_{i-1}. For a revolute joint ``theta``
    is an offset added to q_i; for a prismatic joint ``d`` is an offset added to q_i.
    """

    type: str
    a: Entry
    alpha: Entry
    d: Entry
    theta: Entry
    lower: Entry
    upper: Entry


@dataclass(frozen=True)
class DesignVariable:
    """A design parameter: nominal value and bounds, in SI units."""

    name: str
    value: float
    lower: float
    upper: float
    kind: str  # "length" or "angle"


@dataclass(frozen=True)
class Collision:
    """Capsule radii of an arm's bodies [m] (``collision`` block of an arm file, or derived).

    ``radii[j-1]``: the body moved by joint j (the capsules between successive distinct frame
    origins ending at joint frame j); the end effector is its own capsule of radius
    ``end_effector_radius`` from the tool point back along the tool z by
    ``end_effector_length`` (0: a sphere at the tool point), its first ``end_effector_tip``
    (the blades or fingers that must touch the target) left out; a flange-to-tool-point segment
    (tool d) has the end effector's radius. ``ignore_pairs``: body pairs (names ``link<j>``,
    ``end_effector``) never checked against each other; ``source``: ``collision block``,
    ``construction tubes`` or ``default``."""

    radii: tuple[float, ...]
    end_effector_radius: float
    end_effector_length: float
    self_collision: bool = True
    end_effector_tip: float = 0.0  # [m] of the capsule's end kept short of the tool point (blades, fingers)
    ignore_pairs: tuple[tuple[str, str], ...] = ()
    source: str = "collision block"
    # the structural-pair test (pipeline.toolkit.collision.structural_pairs_many): a self pair in
    # collision in at least this share of this many seeded postures is not checked at that design
    always_colliding_samples: int = 256
    always_colliding_fraction: float = 0.95
    always_colliding_seed: int = 0

    def section(self, n: int) -> "Collision":
        return replace(self, radii=self.radii[:n]) if n < len(self.radii) else self


# stated default radii [m] of an arm file with neither a collision block nor construction tubes
DEFAULT_LINK_RADIUS_M = 0.04
DEFAULT_END_EFFECTOR_RADIUS_M = 0.03


@dataclass(frozen=True)
class Arm:
    """A validated arm model (all numbers SI)."""

    name: str
    convention: str
    joints: tuple[Joint, ...]
    design_variables: tuple[DesignVariable, ...]
    source: str = ""
    description: str = ""
    path: str = ""
    mount_height: float | None = None  # base above ground [m]
    tool_d: float = 0.0  # extra translation along the last z axis [m]
    end_effector_length: float | None = None  # [m], informative
    notes: tuple[str, ...] = field(default_factory=tuple)
    dynamics: Any = None  # inertia.Dynamics, or None for a kinematics-only arm
    origins: tuple = ()  # convention "general" (URDF): urdf.JointOrigin per joint, then the tool's
    collision: Collision | None = None  # None: derived (:meth:`collision_model`)

    def __post_init__(self):
        # A section of an arm (a view file, a baseline's positioning section) keeps the inertial
        # data of its first n joints only (inertia.section).
        if self.dynamics is not None:
            object.__setattr__(self, "dynamics", self.dynamics.section(len(self.joints)))
        if self.collision is not None:
            object.__setattr__(self, "collision", self.collision.section(len(self.joints)))

    def collision_model(self) -> Collision:
        """The arm's capsule radii: its ``collision`` block; else derived from the construction
        model's tube (radius outer_diameter / 2 for every body and the end effector, the
        end effector's length the file's ``end_effector_length``); else the stated defaults
        :data:`DEFAULT_LINK_RADIUS_M` and :data:`DEFAULT_END_EFFECTOR_RADIUS_M`."""
        if self.collision is not None:
            return self.collision
        ee_len = float(self.end_effector_length or 0.0)
        c = getattr(self.dynamics, "construction", None)
        if c is not None:
            r = float(c.outer_diameter) / 2
            return Collision(tuple([r] * self.n), r, ee_len, source="construction tubes")
        return Collision(tuple([DEFAULT_LINK_RADIUS_M] * self.n), DEFAULT_END_EFFECTOR_RADIUS_M, ee_len,
                         source="default")

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.joints)

    @property
    def joint_types(self) -> str:
        return "".join(j.type for j in self.joints)

    @property
    def design_names(self) -> tuple[str, ...]:
        return tuple(v.name for v in self.design_variables)

    @property
    def p0(self) -> np.ndarray:
        """Nominal design vector (SI units), in the order of ``design_variables``."""
        return np.array([v.value for v in self.design_variables], dtype=float)

    @property
    def design_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        lo = np.array([v.lower for v in self.design_variables], dtype=float)
        hi = np.array([v.upper for v in self.design_variables], dtype=float)
        return lo, hi

    def design_vector(self, values: Mapping[str, float] | Sequence[float] | None = None) -> np.ndarray:
        """Design vector from a mapping of overrides (SI) or a full sequence; None gives p0."""
        if values is None:
            return self.p0
        if isinstance(values, Mapping):
            unknown = set(values) - set(self.design_names)
            if unknown:
                raise ValueError(f"arm {self.name}: unknown design variable(s) {sorted(unknown)}; "
                                 f"allowed: {list(self.design_names)}")
            return np.array([float(values.get(v.name, v.value)) for v in self.design_variables])
        p = np.asarray(values, dtype=float).reshape(-1)
        if p.size != len(self.design_variables):
            raise ValueError(f"arm {self.name}: design vector has {p.size} entries, expected "
                             f"{len(self.design_variables)} {list(self.design_names)}")
        return p

    def resolve(self, entry: Entry, p: np.ndarray | None = None) -> float:
        """Numeric value of a table entry for design vector ``p`` (default p0)."""
        if isinstance(entry, str):
            p = self.p0 if p is None else p
            return float(p[self.design_names.index(entry)])
        return float(entry)

    def joint_limits(self, p: np.ndarray | Sequence[float] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper joint limits (rad or m) for design vector ``p``: the numeric entries,
        those naming a design variable taken from ``p`` (what :meth:`resolve` gives each)."""
        p = self.p0 if p is None else np.asarray(p, dtype=float)
        out = []
        for fixed, rows, names in self._limit_table:
            a = fixed.copy()
            a[rows] = p[names]
            out.append(a)
        return out[0], out[1]

    @property
    def fixed_limits(self) -> bool:
        """True when no joint limit names a design variable: :meth:`joint_limits` gives the same
        arrays for every design vector."""
        return all(rows.size == 0 for _, rows, _ in self._limit_table)

    @cached_property
    def _limit_table(self) -> tuple[tuple[np.ndarray, np.ndarray, np.ndarray], ...]:
        """Per bound (lower, upper): the numeric entries (0 where a design variable is named),
        the joints naming one and the variables' places in the design vector."""
        names = self.design_names

        def table(entries: list[Entry]):
            named = [i for i, e in enumerate(entries) if isinstance(e, str)]
            return (np.array([0.0 if isinstance(e, str) else float(e) for e in entries]),
                    np.array(named, dtype=int), np.array([names.index(entries[i]) for i in named], dtype=int))
        return table([j.lower for j in self.joints]), table([j.upper for j in self.joints])


def implied_reach(arm: Arm) -> float:
    """Upper bound of the base-to-tool distance [m] over joint ranges and design bounds.

    Each DH row translates by sqrt(a^2 + d^2) (d including a prismatic joint's
    variable), so their sum plus the tool offset bounds the distance.
    """
    lo_b, hi_b = arm.design_bounds
    corners = [arm.p0] + ([lo_b, hi_b] if arm.design_variables else [])
    reach = 0.0
    for j in arm.joints:
        a = max(abs(arm.resolve(j.a, p)) for p in corners)
        d = max(abs(arm.resolve(j.d, p)) for p in corners)
        if j.type == "P":
            d = max(abs(arm.resolve(j.d, p) + arm.resolve(q, p)) for p in corners for q in (j.lower, j.upper))
        reach += math.hypot(a, d)
    return reach + abs(arm.tool_d)
