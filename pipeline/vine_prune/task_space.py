"""Task-space constraint on the arm reach l2 + l3 (Molaei & Ghatrehsamani 2022, Section 4)."""
from __future__ import annotations

import math


def reach_bounds(A: float, B: float, R: float, rounding: float = 0.1, margin: float = 0.1) -> dict:
    """Bounds on l2 + l3 from the vine task space (Eq. 2-4).

    The shoulder S is R [m] from the trunk at height h1; the arm must reach O1 (trunk at
    the ground, distance D) and O2 (cane cut-points A + B above the ground, distance C).
    max(C, D) is smallest when h1 = h2 = (A + B)/2 (Eq. 2), giving sqrt(R^2 + h^2) (Eq. 3).
    The lower bound is that reach rounded up to ``rounding`` [m], the upper bound the
    lower plus ``margin`` [m] (Eq. 4).
    """
    for name, v in (("A", A), ("B", B), ("R", R), ("rounding", rounding)):
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"reach_bounds: {name} = {v!r}; must be a finite number > 0 (m)")
    h = (A + B) / 2.0  # Eq. 2
    reach = math.hypot(R, h)  # Eq. 3
    lower = math.ceil(round(reach / rounding, 9)) * rounding
    return {"h1_m": h, "h2_m": A + B - h, "reach_m": reach, "lower_m": round(lower, 12),
            "upper_m": round(lower + margin, 12)}


def reach_for_shoulder_height(A: float, B: float, R: float, h1: float) -> float:
    """max(C, D) [m] for a shoulder h1 [m] above the ground (the quantity Eq. 2 minimises)."""
    return max(math.hypot(R, h1), math.hypot(R, A + B - h1))
