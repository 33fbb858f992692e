"""summary.json of study baselines: per task, the paper's arm and each commercial arm."""
from __future__ import annotations

from typing import Any, Mapping

from pipeline.core.summary import Headline, with_primary, with_tolerances, write_summary

STUDY = "baselines"
METHOD = (
    "Commercial arms given as data files (UR5e, KUKA LBR iiwa 14 R820, Franka Panda; "
    "manufacturers' DH tables and joint ranges, checked at their zero postures) are put on the "
    "papers' own task sets, read from the studies' outputs: tomato_harvest's picking poses with "
    "the 60-120 deg free-rotation rule (free angle about the pose's y axis, widening bands), "
    "apple_pick's orchard apples (pick and pre-pick poses, roll free about the approach, any of "
    "the study's approach directions) and vine_prune's cut-points with the study's own reach rule "
    "(approach cone, roll free, straight retreat to the pre-pruning point). Every arm is solved "
    "by the same batched numeric IK engine from the same seeds, carries the paper's end-effector "
    "on its flange and stands where the paper's arm stands; for tomato_harvest a small seeded "
    "search over base offsets is reported as well. The vine arm sections' global translational "
    "isotropy uses vine_prune's index functions on a seeded Monte Carlo grid."
)
# The papers' own values for their arms (headline 'paper'): Peng et al. 2024 report 92.88 %
# reachability of their optimum; Molaei & Ghatrehsamani 2022 report 100 % of the cut-points.
PAPER_VALUES = {("tomato_harvest", "tomato7", "paper optimum"): 92.88,
                ("vine_prune", "prubot7"): 100.0}


def paper_value(row: Mapping[str, Any]) -> float | None:
    return PAPER_VALUES.get((row["task"], row["arm"], row["design"]), PAPER_VALUES.get((row["task"], row["arm"])))


def _note(row: Mapping[str, Any]) -> str:
    if row["task"] == "tomato_harvest":
        off = row["base_offset_mm"]
        base = "" if not any(off) else f"base shifted by {[round(v) for v in off]} mm; "
        return f"{base}sigma {row['sigma_deg']:.2f} deg; solved at any angle {row['solved_any_angle_pct']:.1f} %"
    if row["task"] == "apple_pick":
        return (f"study's {row['n_study_apples']} apples: {row['reachability_study_apples_pct']:.1f} %; "
                f"with the nominal horizontal approach {row['reachable_nominal_approach_pct']:.1f} %")
    kinds = ", ".join(f"{k} {row[f'{k}_pct']:.0f} %" for k in ("trunk", "head", "cane") if row[f"{k}_pct"] is not None)
    return f"{kinds}; arm-section isotropy {row['iso_volume']:.3f}"


# Tolerances of the rows that reproduce a paper's own arm (stated before looking at our values).
TOLERANCES = {
    "tomato_harvest: tomato7": (2.0, "2 pp: the sampling error of a share over the sampled task poses is ~1-3 pp"),
    "apple_pick: apple6": (2.0, "2 pp: a share over the seeded orchard apples"),
    "vine_prune: prubot7": (1.0, "1 pp: a success share over seeded cut-points (the paper simulates one vine)"),
}


# Primary rows, most important first (pipeline.core.summary.with_primary).
PRIMARY_RULE = ("Primary: every arm's reachability on every task (the study's result); the papers' own arms "
                "first, as they check the task sets against the papers.")
PRIMARY = ("tomato_harvest: tomato7 (paper optimum)", "apple_pick: apple6", "vine_prune: prubot7", "")


def headline(results: list[Mapping[str, Any]]) -> list[Headline]:
    out = []
    for res in results:
        for r in res["rows"]:
            q = f"{res['task']}: {r['arm']} ({r['design']}), reachability of {r['n_targets']} targets"
            out.append(Headline(q, "%", paper_value(r), r["reachability_pct"], _note(r)))
    return with_primary(with_tolerances(out, TOLERANCES, strict=False), PRIMARY, strict=False)


def assumptions(c: Mapping[str, Any]) -> list[str]:
    t, a, v = c["tomato_harvest"], c["apple_pick"], c["vine_prune"]
    return [
        f"tomato_harvest: the commercial arms carry the paper's {t['end_effector_mm']:g} mm cutting end-effector on "
        "their flange and stand in tomato7's base frame (origin at the base bottom 653 mm above the floor, z up); "
        f"a seeded search over {t['base_search']['n_candidates']} base offsets in x {t['base_search']['offset_mm']['x']}, "
        f"y {t['base_search']['offset_mm']['y']}, z {t['base_search']['offset_mm']['z']} mm is reported beside it.",
        "tomato_harvest: commercial arms are solved with the study's banded free-angle rule without tomato7's "
        "wrist pre-filter (it holds only for tomato7's geometry); tomato7 uses the study's own evaluation.",
        f"apple_pick: the pick pose is the flange ({a['end_effector_mm']:g} mm gripper added), as for apple6 whose file "
        "has no tool offset; the UR5e stands at apple6's base position with the same orientation.",
        f"apple_pick: {a['extra_apples']} extra apples are drawn on the study's canopy (seeded) beside the study's own.",
        "apple_pick: a fruit is reachable when pick and pre-pick poses of one approach direction have IK solutions "
        "within the joint ranges (roll free); no collision or trajectory check, for every arm alike.",
        f"vine_prune: each commercial arm carries the paper's 44 cm shears ({v['end_effector_mm']:g} mm on its flange), "
        "its shoulder where Prubot's is (R = 0.96 m from the trunk, 1.0 m high) and its base d1 behind it on the wall.",
        "vine_prune: the commercial arm sections are joints 1-4 with the origin of frame 5 (wrist centre; on Panda the "
        "offset elbow's wrist point) as the point; prubot7's reached cut-points are vine_prune's own result.",
        "tomato_prune is not included: its reachability functions are written for the PRRPR closed form; a 6R arm on "
        "a rail would need its own posture search, left for later.",
    ]


def write_baselines_summary(path, c: Mapping[str, Any], config_name: str, seed: int,
                            results: list[Mapping[str, Any]], runtime_s: float) -> dict[str, Any]:
    details = {res["task"]: {k: v for k, v in res.items() if k != "task"} for res in results}
    return write_summary(path, study=STUDY, config_name=config_name, seed=seed, runtime_s=runtime_s,
                         headline=headline(results), details=details, assumptions=assumptions(c), method=METHOD,
                         primary_rule=PRIMARY_RULE)
