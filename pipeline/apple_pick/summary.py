"""``results/apple_pick/summary.json``: the headline numbers beside the paper's."""
from __future__ import annotations

from typing import Any, Mapping

from pipeline.core.summary import Headline, with_primary, with_tolerances, write_summary

from .study import STUDY, cycle_times

PAPER_CYCLE_S = 7.59     # Guo et al. 2023, Results: mean time per fruit (3.26 s + 4.33 s)
PAPER_TWO_APPLE_S = 12.0  # Guo et al. 2023, Fig. 9


def assumptions(section: Mapping[str, Any]) -> list[str]:
    """The readings of the paper behind this study's numbers (each also in the config)."""
    o, tr = section["orchard"], section["trajectory"]
    return [
        f"Arm base {section['base_height_m']} m above the ground (not stated): the shoulder (base + d1 = 0.09 m) "
        "sits near the middle of the fruit band 0.6-2.6 m.",
        "Workspace extents are the X/Y/Z spans of the Monte Carlo tool points (DH tool point, d6 = 80 mm, no "
        "gripper length), joints uniform within the Table 2 ranges; the paper's 'travel' is read as span.",
        "Eq. 4-9 are garbled in places (Eq. 9 and the d6 term of m; n_y in Eq. 3); the closed form is re-derived "
        "(pipeline/apple_pick/analytic_ik.py) and checked by FK round trips.",
        f"World frame: x along the row, crown on the -y side with its face {o['base_to_canopy_m']} m from the arm "
        f"axis and its centre {o['crown_centre_x_m']} m ahead of the base along the row; the arm's zero posture "
        "(H0) stretches along +x with the gripper facing the crown. Horizontal approaches need |theta1| = "
        "|theta5| <= 90 deg, so only the +x side of the base is reachable with them.",
        "The paper's horizontal working space 0-1.5 m is read as the span along the row (it equals the largest "
        "crown width), centred on the crown; the vertical 0.5-2.8 m as height above the ground.",
        f"Crown modelled as a box (width, thickness and height drawn in the paper's ranges; crown base "
        f"{o['crown_base_height_m']} m); fruit uniform over the crown width, 0.6-2.6 m height, 0-0.4 m depth.",
        f"Pick pose P: the DH tool point at the fruit centre, approach = the first reachable of "
        f"{1 + 8 * o['approach_rings']} directions within {o['approach_cone_deg']} deg of the horizontal into the "
        "crown (nominal first); roll about the approach free (joint 6 held). Pre-pick Pr: P backed off along the "
        f"approach to {o['pre_pick_clearance_m']} m outside the crown face. Safe point H: on the plane "
        f"{o['safe_clearance_m']} m outside the face, the reachable point nearest the mean of the two Pr.",
        f"Every segment is a jtraj quintic of {tr['segment_duration_s']} s (paper: 2 s), sampled every "
        f"{tr['dt_s']} s; no dwell for gripping or placing the fruit in the box (the paper's Fig. 7 plan has none). "
        f"The *_timed sequences follow the same via points with each segment stretched until its peaks are within "
        f"{tr.get('limit_margin', 0.95)} of the limits (our addition: the paper's 2 s segments exceed them).",
        "Joint speed and acceleration limits are not published; the config values are typical of small 6R arms. "
        "The tool speed limit is the paper's arm speed setting of 1.5 m/s.",
        "Orchard fruits are visited nearest-first from H0; fruits without an admissible IK branch at any via "
        "point are listed as skipped, not dropped silently.",
    ]


# Tolerances, stated before looking at our values (pipeline.core.summary.with_tolerances).
TOLERANCES = {
    "workspace ": (0.1, "the paper gives its Fig. 5 spans as 'about' values to 0.1 m"),
    "cycle time per fruit": ("10%", "the paper's 7.59 s is a field-measured mean; 10 % is the spread of such a mean"),
    "two-apple sequence duration": ("printed", "a planned duration (6 jtraj segments)"),
    "peak tool speed": ("10%", "the paper's arm speed setting; within 10 % is the same speed"),
}


# Primary rows, most important first (pipeline.core.summary.with_primary).
PRIMARY_RULE = ("Primary: the workspace extents (Fig. 5), the cycle time per fruit, the peak tool speed and the "
                "trajectory check violations. Not primary: the two-apple sequence duration (6 segments of the "
                "configured 2 s: an echo of the input), the limit-keeping timings (our reading beside the paper's), "
                "the IK branch counts and the dexterous workspace (intermediate numbers), peak joint rates, torques "
                "and energies (no published value to stand on).")
PRIMARY = ("cycle time per fruit$", "workspace X", "workspace Y", "workspace Z", "peak tool speed",
           "trajectory check violations")


def headline(ws: dict, ik: dict, manifest: dict, checks: dict) -> list[Headline]:
    """Headline rows: extents, dexterous volume, IK branches, cycle times, peaks, violations."""
    ext, paper = ws["extents_base_frame_m"], ws["paper_span_m"]
    best = ws["best_hypothesis"]
    rows = [Headline(f"workspace {a.upper()} extent", "m", paper[a], ext[a]["span"],
                     f"Monte Carlo span with Table 2 ranges; closest reading of the paper: '{best}' (see details)")
            for a in ("x", "y", "z")]
    d = ws["dexterous"]
    rows.append(Headline("dexterous workspace volume", "m^3", None, d["volume_m3"], d["definition"]))
    rows.append(Headline("orchard target volume covered by the dexterous workspace", "%", None,
                         100 * d["target_fraction_dexterous"], "paper shows Fig. 6 but gives no number"))
    rt = ik["round_trip"]
    rows.append(Headline("closed-form IK solutions per reachable pose (mean)", "-", None, rt["mean_existing_branches"],
                         "up to 8 (shoulder, wrist, elbow signs), joint limits not applied"))
    rows.append(Headline("closed-form IK solutions within the Table 2 ranges (mean)", "-", None,
                         rt["mean_admissible_branches"], "theta4 in +-30 deg removes most branches"))
    nm = ik["numeric"]
    rows.append(Headline("numeric IK solutions equal to a closed-form branch", "%", None,
                         100 * nm["n_matching_branch"] / max(nm["n_success"], 1),
                         _numeric_note(nm)))
    cyc = cycle_times(manifest)
    two = next(e for e in manifest["trajectories"] if e["name"] == "two_apple")
    rows.append(Headline("cycle time per fruit", "s", PAPER_CYCLE_S, cyc["mean_cycle_s"],
                         "ours: arm motion only between consecutive pick instants P(i-1) -> Pr -> H -> Pr -> P(i), 4 "
                         "quintic segments; no recognition, gripping, pull-off or placing in the box. The paper's "
                         "7.59 s is measured: 3.26 s recognise-and-move + 4.33 s pick-and-collect"))
    rows.append(Headline("two-apple sequence duration", "s", PAPER_TWO_APPLE_S, two["segments"][-1]["t1"],
                         "6 segments H0 -> Pr0 -> P0 -> Pr0 -> H1 -> Pr1 -> P1 of the configured duration"))
    timed = {e["name"]: e for e in manifest["trajectories"] if e["name"].endswith("_timed")}
    if "orchard_timed" in timed:
        cyc_t = cycle_times(manifest, "orchard_timed")
        rows.append(Headline("cycle time per fruit, limit-keeping timing", "s", PAPER_CYCLE_S, cyc_t["mean_cycle_s"],
                             "the same orchard plan with each segment stretched (never below the configured "
                             "duration) until its peaks keep the joint speed, acceleration and tool speed limits; "
                             "arm motion only, as the row above"))
    if "two_apple_timed" in timed:
        rows.append(Headline("two-apple sequence duration, limit-keeping timing", "s", PAPER_TWO_APPLE_S,
                             timed["two_apple_timed"]["segments"][-1]["t1"],
                             "the Fig. 9 plan with limit-keeping segment durations"))
    o = checks["trajectories"]["orchard"]
    rows.append(Headline("peak joint speed (orchard sequence)", "rad/s", None, max(o["qd_peak_rad_s"]), ""))
    rows.append(Headline("peak joint acceleration (orchard sequence)", "rad/s^2", None, max(o["qdd_peak_rad_s2"]), ""))
    rows.append(Headline("peak tool speed (orchard sequence)", "m/s", 1.5, o["tool_speed_peak_m_s"],
                         "paper: arm speed set to 1.5 m/s in the test"))
    for name in ("orchard", "orchard_timed"):
        tq = checks["trajectories"].get(name, {}).get("torque")
        if tq is None:
            continue
        rows.append(Headline(f"peak joint torque / motor limit ({name} sequence)", "-", None, tq["peak_ratio"],
                             f"joint {tq['peak_joint']} at t = {tq['peak_t_s']:.2f} s; {tq['which']} torques of the "
                             f"arm file's motors, construction-model inertia with its {tq['payload_kg']:g} kg payload"))
        rows.append(Headline(f"mechanical energy ({name} sequence)", "J", None, tq["energy_J"],
                             "int sum |tau qd| dt over the trajectory table (no regeneration)"))
    clear = {n: tr for n, tr in checks["trajectories"].items() if tr.get("min_body_clearance_transfer_m") is not None}
    if clear:
        per = "; ".join(f"{n}: {tr['min_body_clearance_transfer_m']:.4g} m ({tr['min_body_clearance_transfer_body']} at "
                        f"t = {tr['min_body_clearance_transfer_t_s']:.2f} s; tool point "
                        f"{tr['min_keep_out_clearance_transfer_m']:.4g} m)" for n, tr in clear.items())
        rows.append(Headline("smallest clearance of the arm's bodies to the crown on transfers", "m", None,
                             min(tr["min_body_clearance_transfer_m"] for tr in clear.values()),
                             "capsules of the arm file against the crown box less the keep-out margin (negative: a "
                             f"violation 'clearance'); per sequence {per}"))
    rows.append(Headline("trajectory check violations (all trajectories)", "-", None, checks["n_violations"],
                         ", ".join(f"{k}: {v}" for k, v in checks["violations_by_check"].items()) or "none"))
    return with_primary(with_tolerances(rows, TOLERANCES), PRIMARY)


def _numeric_note(nm: dict) -> str:
    note = f"{nm['n_success']} of {nm['n_targets']} numeric solves succeeded"
    miss = nm.get("mismatches", [])
    if miss:
        worst = max(m["min_singular_value_jacobian"] for m in miss)
        note += (f"; {len(miss)} off every branch by up to {max(m['distance_rad'] for m in miss):.3g} rad, all at "
                 f"poses whose Jacobian's smallest singular value is <= {worst:.3g} (near-singular: a pose error "
                 "within the numeric tolerance allows a joint difference)")
    return note


METHOD = """
Forward kinematics of the 6R arm from the standard DH table (Guo et al. 2023, Table 2), checked
against the printed closed form (Eq. 3). The closed-form inverse kinematics (Eq. 4-9, re-derived
where garbled) returns all eight branches, filtered by the joint ranges and cross-checked against
the numeric IK engine. The reachable workspace is a seeded Monte Carlo sample of the joint box; the
dexterous workspace is the set of grid cells reached with every one of a fan of gripper approach
directions. Apples are sampled in a box-crown orchard model; each is picked by joint-space quintic
segments (as MATLAB's jtraj) through pre-pick and safe via points, choosing at every via point the
admissible branch nearest the previous posture, and every trajectory is checked for continuity,
joint ranges, speed and acceleration limits and canopy keep-out.
"""


def write_apple_summary(path, section: Mapping[str, Any], config_name: str, seed: int, ws: dict, ik: dict,
                        manifest: dict, checks: dict, violations: list[dict]) -> dict:
    """Write the study's summary.json (runtime = the sum of the steps' runtimes)."""
    cyc = {name: cycle_times(manifest, name) for name in ("orchard", "orchard_timed")
           if any(e["name"] == name for e in manifest["trajectories"])}
    skipped = manifest["scene"]["orchard_skipped"]
    details = {
        "workspace": {k: ws[k] for k in ("n_samples", "extents_base_frame_m", "paper_span_m", "hypotheses",
                                         "best_hypothesis", "reachable_volume_m3_occupied_cells", "dexterous")},
        "ik": {"round_trip": ik["round_trip"], "numeric": {k: v for k, v in ik["numeric"].items() if k != "distances_rad"}},
        "cycle_times": cyc,
        "orchard": {"n_sampled": len(manifest["scene"]["orchard_apples"]), "n_picked": cyc["orchard"]["n_picked"],
                    "n_skipped": len(skipped), "skipped": skipped, "canopy_world_m": manifest["scene"]["canopy_world_m"]},
        "checks": checks["trajectories"], "limits": checks["limits"],
        "violations": violations[:100], "n_violations": len(violations),
    }
    runtime = sum(x.get("runtime_s", 0.0) for x in (ws, ik, manifest, checks))
    return write_summary(path, study=STUDY, config_name=config_name, seed=seed, runtime_s=runtime,
                         headline=headline(ws, ik, manifest, checks), details=details,
                         assumptions=assumptions(section), method=METHOD, primary_rule=PRIMARY_RULE,
                         alerts=[f"{n} trajectory check violation(s) of kind {k} (violations.csv)"
                                 for k, n in checks["violations_by_check"].items() if n]
                         + [f"{name} needs {t['torque']['peak_ratio']:.3g} x the {t['torque']['which']} torque of "
                            f"joint {t['torque']['peak_joint']}" for name, t in checks["trajectories"].items()
                            if t.get("torque", {}).get("peak_ratio", 0) > 1])
