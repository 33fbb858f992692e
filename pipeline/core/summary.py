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
from typing import Any, Iterable, Mapping, Sequence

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
    #: A number the study stands on (shown in the reports' executive summary); readings,
    #: echoes of inputs and per-trajectory rows are not. Set by :func:`with_primary`.
    primary: bool = False
    #: Order of a primary row in its study (1 = the most important); None for other rows.
    rank: int | None = None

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
        d["primary"] = bool(self.primary)
        if self.primary and self.rank is not None:
            d["rank"] = int(self.rank)
        return d


#: How a tolerance that only an exact computation can meet starts its reason; the reports
#: print such a tolerance as "exact" instead of a tiny number (± 5e-16).
EXACT = "exact"


def printed_precision(paper: float) -> tuple[float, str]:
    """Tolerance of a value the pipeline should reproduce exactly: half a unit of the
    paper's last printed digit (89.98 -> 0.005), with its reason (which starts with
    :data:`EXACT`: only an exact computation meets it)."""
    s = repr(float(paper))
    decimals = 0 if s.endswith(".0") or "." not in s or "e" in s else len(s.split(".")[1])
    return 0.5 * 10.0 ** -decimals, f"{EXACT}: half a unit of the paper's last printed digit"


def is_exact(row: Mapping[str, Any]) -> bool:
    """A row (summary.json dict) whose tolerance only an exact computation can meet."""
    return row.get("tolerance") is not None and str(row.get("tolerance_reason", "")).startswith(EXACT)


def with_primary(rows: Iterable[Headline], prefixes: Sequence[str], strict: bool = True) -> list[Headline]:
    """Rows with the ``primary`` flag and ``rank`` a study states once, as quantity prefixes.

    A row is primary when its quantity starts with one of ``prefixes`` (the numbers the
    study stands on; its rule is stated beside the list in its summary.py), or equals one
    that ends in ``$`` (``"Eq. 15 coefficient a$"`` leaves out "..., reading X"); ranks follow
    the order of the prefixes, then the order of the rows. With ``strict``, a prefix that
    matches no row is an error, so a renamed row cannot silently drop out of the
    executive summary.
    """
    from dataclasses import replace

    rows = list(rows)
    hits = {}
    for i, h in enumerate(rows):
        k = next((j for j, p in enumerate(prefixes)
                  if (h.quantity == p[:-1] if p.endswith("$") else h.quantity.startswith(p))), None)
        if k is not None:
            hits[i] = k
    unused = [p for j, p in enumerate(prefixes) if j not in hits.values()]
    if unused and strict:
        raise ValueError(f"primary prefixes matching no headline row: {unused}")
    order = sorted(hits, key=lambda i: (hits[i], i))
    rank = {i: n + 1 for n, i in enumerate(order)}
    return [replace(h, primary=i in rank, rank=rank.get(i)) for i, h in enumerate(rows)]


def _consecutive_ranks(rows: list[Headline]) -> list[Headline]:
    # Rows joined from several with_primary calls: ranks 1..n over the primary rows, by
    # (rank, position), rows without a rank last; the row order stays the study's own.
    from dataclasses import replace

    prim = sorted((i for i, h in enumerate(rows) if h.primary),
                  key=lambda i: (rows[i].rank is None, rows[i].rank or 0, i))
    rank = {i: n + 1 for n, i in enumerate(prim)}
    return [replace(h, rank=rank.get(i)) for i, h in enumerate(rows)]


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
                  assumptions: Iterable[str], method: str, alerts: Iterable[str] = (),
                  primary_rule: str = "") -> dict[str, Any]:
    """Write a study's summary.json in the shape of docs/summary-json.md and return it.

    ``method`` is a few plain sentences on what the study computes; it is stored as
    ``details["method"]`` and printed at the head of the study's section in the PDF.
    ``alerts`` name failed checks and unconverged runs; they are
    stored as ``details["alerts"]`` and listed in the reports' overview.
    ``primary_rule``: which rows are primary and why (stored as ``details["primary_rule"]``,
    printed beside the study's rows in the reports' appendix). At least one row must be
    primary (:func:`with_primary`); primary rows without a rank are ranked after the
    ranked ones in headline order.
    """
    if not method.strip():
        raise ValueError(f"summary of {study}: method text is empty")
    headline = list(headline)
    if not any(h.primary for h in headline):
        raise ValueError(f"summary of {study}: no primary headline row (pipeline.core.summary.with_primary)")
    headline = _consecutive_ranks(headline)
    if primary_rule.strip():
        details = {**details, "primary_rule": " ".join(primary_rule.split())}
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
