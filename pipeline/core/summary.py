"""``results/<study>/summary.json``: one shape for every study.

The reports build their paper-versus-ours tables from these files, so every study
writes them through :func:`write_summary`.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import Any, Iterable

PACKAGES = ("casadi", "numpy", "scipy", "pandas", "matplotlib", "pymoo", "fmpy", "snakemake")


VERDICTS = ("agrees", "differs", "beyond")


@dataclass(frozen=True)
class Headline:
    """One headline number: ours beside the paper's (``paper=None`` if unpublished).

    ``tolerance`` (same unit as the row) is how far ours may lie from the paper's value
    and still agree; it is a stated choice made before looking at the result (a reason
    belongs in the code or config that sets it). The verdict follows from it:
    ``beyond`` without a published value, ``agrees`` within the tolerance, else
    ``differs`` (the note says why). A row with a published value and no tolerance has
    no verdict yet (shown as "no tolerance" in the reports).
    """

    quantity: str
    unit: str
    paper: float | None
    ours: float | None
    note: str = ""
    tolerance: float | None = None
    tolerance_reason: str = ""

    def __post_init__(self) -> None:
        if self.tolerance is not None and not (math.isfinite(self.tolerance) and self.tolerance >= 0):
            raise ValueError(f"headline {self.quantity!r}: tolerance {self.tolerance} must be a finite number >= 0")
        if self.tolerance is not None and not self.tolerance_reason.strip():
            raise ValueError(f"headline {self.quantity!r}: a tolerance needs its reason (tolerance_reason)")

    @property
    def verdict(self) -> str | None:
        paper, ours = _num(self.paper), _num(self.ours)
        if paper is None:
            return "beyond"
        if self.tolerance is None or ours is None:
            return None
        return "agrees" if abs(ours - paper) <= self.tolerance * (1 + 1e-12) else "differs"

    def as_dict(self) -> dict[str, Any]:
        d = {"quantity": self.quantity, "unit": self.unit, "paper": _num(self.paper),
             "ours": _num(self.ours), "note": self.note}
        if self.verdict is not None:
            d["tolerance"] = None if self.tolerance is None else float(self.tolerance)
            d["verdict"] = self.verdict
        if self.tolerance_reason:
            d["tolerance_reason"] = self.tolerance_reason
        return d


def printed_precision(paper: float) -> tuple[float, str]:
    """Tolerance of a value the pipeline should reproduce exactly: half a unit of the
    paper's last printed digit (89.98 -> 0.005), with its reason."""
    s = repr(float(paper))
    decimals = 0 if s.endswith(".0") or "." not in s or "e" in s else len(s.split(".")[1])
    return 0.5 * 10.0 ** -decimals, "half a unit of the paper's last printed digit"


def relative_tolerance(paper: float, fraction: float, why: str) -> tuple[float, str]:
    """Tolerance ``fraction`` of |paper| (e.g. 0.05 for 5 %), with its reason."""
    return abs(float(paper)) * fraction, f"{100 * fraction:g} % of the paper's value: {why}"


def with_tolerances(rows: Iterable[Headline], table: dict[str, tuple[float | str, str]],
                    strict: bool = True) -> list[Headline]:
    """Rows with the tolerances a study states once, in a table keyed by quantity prefix.

    Each entry is ``prefix: (tolerance, reason)``; the tolerance is a number in the row's
    unit, ``"5%"`` (of the paper's value) or ``"printed"`` (half a unit of the paper's last
    printed digit). The longest matching prefix wins; rows that set their own tolerance
    keep it. With ``strict``, a prefix that matches no row with a published value is an
    error, so a renamed row cannot silently lose its verdict (pass ``strict=False`` for
    rows that only some runs produce).
    """
    from dataclasses import replace

    rows, used = list(rows), set()
    out = []
    for h in rows:
        keys = [k for k in table if h.quantity.startswith(k)]
        if not keys or h.tolerance is not None or h.paper is None:
            out.append(h)
            continue
        key = max(keys, key=len)
        used.add(key)
        spec, reason = table[key]
        if spec == "printed":
            tol, why = printed_precision(h.paper)
            reason = f"{why}; {reason}" if reason else why
        elif isinstance(spec, str) and spec.endswith("%"):
            tol = abs(float(h.paper)) * float(spec[:-1]) / 100.0
            reason = f"{spec} of the paper's value: {reason}"
        else:
            tol = float(spec)
        out.append(replace(h, tolerance=tol, tolerance_reason=reason))
    unused = sorted(set(table) - used)
    if unused and strict:
        raise ValueError(f"tolerances for no headline row with a published value: {unused}")
    return out


def _num(x: float | None) -> float | None:
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def versions(packages: Iterable[str] = PACKAGES) -> dict[str, str]:
    """Installed versions of the packages that produced a result."""
    out = {}
    for name in packages:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            pass
    return out


def write_summary(path: str | Path, *, study: str, config_name: str, seed: int, runtime_s: float,
                  headline: Iterable[Headline], details: dict[str, Any],
                  assumptions: Iterable[str], method: str, alerts: Iterable[str] = ()) -> dict[str, Any]:
    """Write a study's summary.json in the shape of docs/summary-json.md and return it.

    ``method`` is a few plain sentences on what the study computes; it is stored as
    ``details["method"]`` and printed at the head of the study's section in the PDF.
    ``alerts`` name failed checks and unconverged runs; they are
    stored as ``details["alerts"]`` and listed in the reports' overview.
    """
    if not method.strip():
        raise ValueError(f"summary of {study}: method text is empty")
    details = {"method": " ".join(method.split()), **details}
    alerts = [str(a) for a in alerts]
    if alerts:
        details["alerts"] = alerts
    data = {
        "study": study, "config": config_name, "seed": int(seed), "runtime_s": round(float(runtime_s), 3),
        "headline": [h.as_dict() for h in headline],
        "details": details,
        "assumptions": [str(a) for a in assumptions],
        "versions": versions(),
    }
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text(json.dumps(data, indent=2, allow_nan=False) + "\n")
    return data
