"""``results/fmu_check/summary.json`` and the combined pass/fail table."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from pipeline.fmu.check import pass_fail_table
from pipeline.summary import Headline, write_summary

ASSUMPTIONS = [
    "Joint dynamics are a cascade P position / P velocity servo with the velocity command's "
    "derivative as feedforward and saturation of velocity command and acceleration; the papers "
    "give no drive model (fmus/arm_servo/README.md).",
    "Joint velocity and acceleration limits (config fmu_check.limits) are assumed: Guo et al. 2023 "
    "state only a 1.5 m/s arm speed in the picking test, no joint limits.",
    "Within a communication step the FMU holds the reference as a second-order Taylor expansion "
    "of the (q_ref, qd_ref, qdd_ref) it was given at the step start.",
    "Limit flags are reported at communication-step resolution: the first flagged output time is the "
    "end of the step in which the condition first held.",
    "Pass limits (config fmu_check.tolerances) are assumptions: 2 mm at pick points for a 72 mm apple.",
]


def _load(paths) -> list[dict[str, Any]]:
    return [json.loads(Path(p).read_text()) for p in paths]


def summarise(checks: list[str], verifies: list[str], reference: str, skipped: list[str], out_json: str,
              out_table: str, config_name: str, seed: int) -> dict[str, Any]:
    """Write the pass/fail table and the summary from the per-study checks and per-arm verifications."""
    checks_d, ver_d, ref = _load(checks), _load(verifies), json.loads(Path(reference).read_text())
    table = pass_fail_table(checks_d)
    Path(out_table).parent.mkdir(parents=True, exist_ok=True)
    table.to_csv(out_table, index=False, float_format="%.6g")
    rows = [r for c in checks_d for r in c["trajectories"]]
    ok = [r for r in rows if r["status"] == "ok"]
    mx = lambda key: max((r[key] for r in ok if r.get(key) is not None), default=None)  # noqa: E731
    n_pass = sum(r["passed"] for r in rows)
    note_none = "" if rows else "no trajectory manifest available yet: " + ", ".join(skipped)
    headline = [
        Headline("trajectories passed", "count", None, float(n_pass), f"of {len(rows)} co-simulated. {note_none}".strip()),
        Headline("max joint tracking error (revolute)", "rad", None, mx("max_joint_error_rad"), ""),
        Headline("max tool position error during motion", "m", None, mx("max_tool_position_error_m"), ""),
        Headline("max tool position error at pick points", "m", None, mx("max_pick_position_error_m"), ""),
        Headline("FMU vs scipy reference, max joint difference", "rad", None, ref["fmu_vs_reference"]["q"],
                 f"tolerance {ref['tolerance']['q']:g} rad"),
        Headline("FMU FK vs pipeline FK, max pose difference", "m", None,
                 max(v["fk_max_error"] for v in ver_d), f"{len(ver_d)} arms"),
    ]
    headline = [h for h in headline if h.ours is not None]  # rows without a value yet (no trajectories)
    details = {
        "trajectories": table.astype(object).where(table.notna(), None).to_dict(orient="records"),
        "verification": {v["arm"]: {k: v[k] for k in ("validate_fmu_problems", "fk_max_error", "passed")} for v in ver_d},
        "reference": ref,
        "skipped_manifests": skipped,
        "fmus": {v["arm"]: v["fmu"] for v in ver_d},
    }
    runtime = sum(c.get("runtime_s", 0.0) for c in checks_d) + sum(v.get("runtime_s", 0.0) for v in ver_d)
    return write_summary(out_json, study="fmu_check", config_name=config_name, seed=seed, runtime_s=runtime,
                         headline=headline, details=details, assumptions=ASSUMPTIONS)
