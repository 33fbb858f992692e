"""The steps of study apple_pick, one function per rule: workspace, IK check,
trajectories, checks. Each returns JSON-ready results plus the arrays its figures need."""
from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from casadi_models import kinematics, load_arm
from pipeline.toolkit.sampling import rng_from, sample_joints
from pipeline.toolkit.motion import (Limits, build_manifest, segment_durations as timed_durations, torque_check,
                                     torque_report, torque_timing)

from . import settings
from .analytic_ik import BRANCH_NAMES, admissible, analytic_ik
from .orchard import INTO_CANOPY, Canopy, Orchard, apples_from_config, orchard_from_config, sample_apples, sample_canopy
from .motions import Plan, order_greedy, plan_picks
from .workspace import (AXES, cone_directions, extent_table, extents, grid, reachable_directions,
                        sample_workspace)

log = logging.getLogger("pipeline.apple_pick")
STUDY = "apple_pick"


# --------------------------------------------------------------------------- workspace
@dataclass
class WorkspaceData:
    """Arrays behind the workspace figures (base frame, m)."""

    points: np.ndarray      # Monte Carlo tool points (subsample)
    grid: np.ndarray        # dexterity grid cell centres
    counts: np.ndarray      # approach directions reachable per cell
    k: int
    target_lo: np.ndarray   # orchard target volume (base frame)
    target_hi: np.ndarray
    canopy_lo: np.ndarray   # a nominal crown (base frame) for orientation
    canopy_hi: np.ndarray


def target_volume(orchard: Orchard) -> tuple[np.ndarray, np.ndarray]:
    """The orchard target volume (world, m): the gripper's horizontal working space along
    the row centred on the crown, the fruit depth band behind the crown face, and the
    gripper's vertical working space."""
    half = (orchard.gripper_horizontal[1] - orchard.gripper_horizontal[0]) / 2
    face = -orchard.base_to_canopy
    lo = np.array([orchard.crown_centre_x - half, face - orchard.fruit_depth[1], orchard.gripper_vertical[0]])
    hi = np.array([orchard.crown_centre_x + half, face - orchard.fruit_depth[0], orchard.gripper_vertical[1]])
    return lo, hi


def workspace_study(section: Mapping[str, Any], seed: int) -> tuple[dict, WorkspaceData]:
    """Monte Carlo workspace, extent hypotheses and the dexterous workspace."""
    t0 = time.perf_counter()
    arm = load_arm(section["arm"])
    kin = kinematics(section["arm"])
    ws = section["workspace"]
    lo, hi = arm.joint_limits()
    P = sample_workspace(kin, lo, hi, ws["n_samples"], rng_from(seed, STUDY, "workspace"))
    ext = extents(P)
    log.info("Monte Carlo workspace: %d samples, spans %s", len(P), {a: round(ext[a]["span"], 3) for a in AXES})
    rows = extent_table(arm, kin, settings.hypotheses(ws), ws["n_samples_hypothesis"],
                        lambda name: rng_from(seed, STUDY, "workspace_hypothesis", name), ws["paper_span_m"])
    log.info("extent hypotheses done: %s", [(r["hypothesis"], round(r["max_abs_rel_diff"], 3)) for r in rows])
    step, half, n_ring, k = settings.dexterous_settings(section["dexterous"])
    orchard = orchard_from_config(section["orchard"], section["base_height_m"])
    base = orchard.base_offset
    cells = grid(np.floor(P.min(0) / step) * step, np.ceil(P.max(0) / step) * step, step)
    D = cone_directions(INTO_CANOPY, half, n_ring)
    counts = reachable_directions(arm, cells, D).sum(axis=1)
    log.info("dexterity grid: %d cells x %d directions", len(cells), len(D))
    t_lo, t_hi = target_volume(orchard)
    tcells = grid(t_lo - base, t_hi - base, step)
    tcounts = reachable_directions(arm, tcells, D).sum(axis=1)
    occupied = np.unique(np.floor(P / step).astype(np.int64), axis=0).shape[0]
    v = step**3
    result = {
        "n_samples": int(len(P)), "extents_base_frame_m": ext,
        "paper_span_m": dict(ws["paper_span_m"]), "hypotheses": rows,
        "best_hypothesis": min(rows, key=lambda r: r["max_abs_rel_diff"])["hypothesis"],
        "reachable_volume_m3_occupied_cells": occupied * v,
        "dexterous": {
            "definition": (f"grid cells (step {step} m) where the closed-form IK reaches the cell centre with at "
                           f"least {k} of {len(D)} gripper approach directions (the horizontal direction into the "
                           f"crown and {n_ring} directions tilted {np.degrees(half):g} deg around it), joints 1-5 "
                           "within the Table 2 ranges, roll (joint 6) free"),
            "grid_step_m": step, "n_directions": int(len(D)), "min_directions": k,
            "volume_m3": float((counts >= k).sum() * v),
            "volume_any_direction_m3": float((counts >= 1).sum() * v),
            "target_volume_world_m": {"lo": t_lo.tolist(), "hi": t_hi.tolist()},
            "target_volume_m3": float(np.prod(t_hi - t_lo)),
            "target_fraction_dexterous": float((tcounts >= k).mean()),
            "target_fraction_any_direction": float((tcounts >= 1).mean()),
        },
        "runtime_s": time.perf_counter() - t0,
    }
    keep = rng_from(seed, STUDY, "workspace_plot").choice(len(P), min(ws["plot_points"], len(P)), replace=False)
    nominal = sample_canopy(orchard, rng_from(seed, STUDY, "canopy"))
    data = WorkspaceData(P[keep], cells, counts, k, t_lo - base, t_hi - base, nominal.lo - base, nominal.hi - base)
    return result, data


# --------------------------------------------------------------------------- IK check
def _angle_dist(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """Largest joint difference [rad] modulo 2 pi along the last axis."""
    d = np.mod(A - B + np.pi, 2 * np.pi) - np.pi
    return np.max(np.abs(d), axis=-1)


def ik_round_trip(arm, kin, Q: np.ndarray) -> dict[str, Any]:
    """Closed-form IK of FK(Q): round-trip errors of every branch and branch statistics."""
    T = kin.fk(Q)
    S, exists = analytic_ik(arm, T)
    F = kin.fk(np.nan_to_num(S.reshape(-1, 6))).reshape(len(Q), 8, 4, 4)
    pos = np.linalg.norm(F[:, :, :3, 3] - T[:, None, :3, 3], axis=2)
    rot = np.abs(F[:, :, :3, :3] - T[:, None, :3, :3]).max(axis=(2, 3))
    _, ok = admissible(arm, S)
    recovered = np.nanmin(np.where(exists, _angle_dist(S, Q[:, None, :]), np.inf), axis=1) < 1e-7
    return {
        "n_poses": int(len(Q)),
        "max_position_error_m": float(pos[exists].max()), "max_rotation_error": float(rot[exists].max()),
        "fraction_original_recovered": float(recovered.mean()),
        "existing_branches_histogram": np.bincount(exists.sum(1), minlength=9).tolist(),
        "admissible_branches_histogram": np.bincount(ok.sum(1), minlength=9).tolist(),
        "mean_existing_branches": float(exists.sum(1).mean()),
        "mean_admissible_branches": float(ok.sum(1).mean()),
        "admissible_fraction_per_branch": dict(zip(BRANCH_NAMES, ok.mean(0).round(6).tolist())),
    }, T, S, exists, ok


def numeric_cross_check(arm, kin, T: np.ndarray, S: np.ndarray, ok: np.ndarray, q_true: np.ndarray, seed: int,
                        match_rad: float) -> dict[str, Any]:
    """Numeric IK (casadi_models.ik.solve_ik, seeded random starts) against the branches.

    Every successful numeric solution lies within the joint ranges, so it should equal
    one admissible closed-form branch (modulo 2 pi).
    """
    from casadi_models.ik import solve_ik

    q0 = sample_joints(arm, len(T), rng_from(seed, STUDY, "ik_numeric_start"))
    res = solve_ik(kin, T, q0=q0, seed=seed)
    d = np.where(ok, _angle_dist(S, res.q[:, None, :]), np.inf).min(axis=1)
    succ = res.success
    # A successful numeric solution off every branch: show how close the pose is to a
    # singularity (smallest singular value of the Jacobian at the generating posture).
    miss = np.flatnonzero(succ & (d > match_rad))
    sigma = np.linalg.svd(kin.jacobian(q_true[miss]), compute_uv=False)[:, -1] if miss.size else np.array([])
    return {
        "solver": "casadi_models.ik.solve_ik (projected Levenberg-Marquardt, seeded random starts)",
        "n_targets": int(len(T)), "n_success": int(succ.sum()),
        "n_matching_branch": int((succ & (d <= match_rad)).sum()), "match_tolerance_rad": match_rad,
        "max_distance_to_nearest_branch_rad": float(d[succ].max()) if succ.any() else None,
        "max_position_error_mm": float(res.pos_err_mm[succ].max()) if succ.any() else None,
        "distances_rad": d[succ].tolist(),
        "mismatches": [{"target": int(i), "distance_rad": float(d[i]), "position_error_mm": float(res.pos_err_mm[i]),
                        "min_singular_value_jacobian": float(sv)} for i, sv in zip(miss, sigma)],
    }


def ik_study(section: Mapping[str, Any], seed: int) -> tuple[dict, dict]:
    """Round trips on random reachable poses and the numeric cross-check."""
    t0 = time.perf_counter()
    arm = load_arm(section["arm"])
    kin = kinematics(section["arm"])
    c = section["ik_check"]
    Q = sample_joints(arm, c["n_poses"], rng_from(seed, STUDY, "ik_poses"))
    trip, T, S, exists, ok = ik_round_trip(arm, kin, Q)
    trip["passed"] = bool(trip["max_position_error_m"] <= c["tolerance_m"]
                          and trip["max_rotation_error"] <= c["tolerance_m"] and trip["fraction_original_recovered"] == 1.0)
    log.info("round trips: %s", {k: v for k, v in trip.items() if not isinstance(v, (list, dict))})
    m = min(c["n_numeric"], len(T))
    numeric = numeric_cross_check(arm, kin, T[:m], S[:m], ok[:m], Q[:m], seed, c["numeric_match_rad"])
    log.info("numeric cross-check: %d/%d succeeded, %d match a branch", numeric["n_success"], m,
             numeric["n_matching_branch"])
    example = int(np.argmax(exists.sum(1) + 0.5 * ok.sum(1)))
    result = {"round_trip": trip, "numeric": numeric, "runtime_s": time.perf_counter() - t0}
    return result, {"T": T[example], "S": S[example], "exists": exists[example], "ok": ok[example], "kin": kin}


# --------------------------------------------------------------------------- trajectories
TRAJECTORIES = {
    "segment": ("segment.csv", "Fig. 8: one quintic segment Pr0 -> P0 of the two-apple scene"),
    "two_apple": ("two_apple.csv", "Fig. 9: two apples at different heights, H0 -> Pr0 -> P0 -> Pr0 -> H1 -> Pr1 -> P1"),
    "orchard": ("orchard.csv", "N apples sampled in the orchard model, visited nearest-first"),
    "two_apple_timed": ("two_apple_timed.csv", "the two-apple plan, each segment stretched until it keeps the "
                        "joint speed, acceleration and tool speed limits"),
    "orchard_timed": ("orchard_timed.csv", "the orchard plan, each segment stretched until it keeps the "
                      "joint speed, acceleration and tool speed limits"),
}
TIMED_SUFFIX = "_timed"  # a sequence "<plan>_timed" reuses the via points of <plan>


def segment_durations(name: str, plan: Plan, ts, lim, kin) -> np.ndarray | float:
    """The paper's fixed duration, or for a ``*_timed`` sequence the shortest limit-keeping ones
    (joint torques too with ``trajectory.torque_limits.use``)."""
    if not name.endswith(TIMED_SUFFIX):
        return ts.T
    return timed_durations(plan.Q, ts.T, ts.dt, Limits(lim.qd_max, lim.qdd_max, lim.v_tool_max, ts.margin), kin,
                           torque=torque_timing(kin.arm, ts.torque))


@dataclass
class Scene:
    """Task model, sampled crown and the three plans."""

    orchard: Orchard
    canopy: Canopy
    plans: dict[str, Plan]
    apples: dict[str, list]


def _scene(section: Mapping[str, Any], seed: int, kin) -> Scene:
    arm = kin.arm
    orchard = orchard_from_config(section["orchard"], section["base_height_m"])
    canopy = sample_canopy(orchard, rng_from(seed, STUDY, "canopy"))
    two = apples_from_config(section["two_apple"]["apples"], canopy, f"{STUDY}.two_apple.apples")
    two_plan = plan_picks(arm, kin, two, orchard, canopy)
    seg_plan = Plan(via=[v for v in two_plan.via if v.label in ("Pr0", "P0")][:2])
    sampled = sample_apples(orchard, canopy, section["orchard"]["n_apples"], rng_from(seed, STUDY, "apples"))
    order = order_greedy(sampled, two_plan.via[0].T[:3, 3])
    ordered = [sampled[k] for k in order]
    orch_plan = plan_picks(arm, kin, ordered, orchard, canopy, skip_unreachable=True)
    return Scene(orchard, canopy, {"segment": seg_plan, "two_apple": two_plan, "orchard": orch_plan},
                 {"two_apple": two, "orchard": ordered})


def trajectory_study(section: Mapping[str, Any], seed: int) -> tuple[dict, dict, Scene]:
    """Plans, trajectory tables and the manifest of the three sequences."""
    t0 = time.perf_counter()
    arm = load_arm(section["arm"])
    kin = kinematics(section["arm"])
    ts = settings.trajectory_settings(section["trajectory"])
    scene = _scene(section, seed, kin)
    lim = settings.limits(section["limits"])
    motions = []
    for name, (file, desc) in TRAJECTORIES.items():
        plan = scene.plans[name.removesuffix(TIMED_SUFFIX)]
        motions.append(plan.motion(name, desc, segment_durations(name, plan, ts, lim, kin)))
        log.info("%s: %d via points, %.2f s", name, len(plan.via), motions[-1].duration)
    lo, hi = scene.canopy.keep_out(scene.orchard.keep_out_margin)
    scene_record = {
        "base_position_world_m": scene.orchard.base_offset.tolist(),
        "canopy_world_m": {"lo": scene.canopy.lo.tolist(), "hi": scene.canopy.hi.tolist(),
                           "height": scene.canopy.height, "width": scene.canopy.width,
                           "thickness": scene.canopy.thickness},
        "keep_out_world_m": {"lo": lo.tolist(), "hi": hi.tolist()},
        "keep_out_margin_m": float(scene.orchard.keep_out_margin),
        "segment_duration_s": ts.T, "dt_s": ts.dt,
        "orchard_apples": [a.position.tolist() for a in scene.apples["orchard"]],
        "orchard_skipped": scene.plans["orchard"].skipped}
    manifest, tables = build_manifest(STUDY, arm.name, {}, motions, ts.dt, {"scene": scene_record})
    for name, df in tables.items():
        log.info("%s: %d samples", name, len(df))
    manifest["runtime_s"] = time.perf_counter() - t0
    return manifest, tables, scene


# --------------------------------------------------------------------------- checks
def checks_study(section: Mapping[str, Any], manifest: dict, tables: dict) -> tuple[dict, list, dict]:
    """Run every check on every trajectory of the manifest.

    Returns the JSON-ready result, the violations (all of them) and, per trajectory,
    the tool positions, speeds and keep-out depths for the figure.
    """
    from . import checks as ck

    t0 = time.perf_counter()
    arm = load_arm(section["arm"])
    kin = kinematics(section["arm"])
    lim = settings.limits(section["limits"])
    tt = torque_check(arm, settings.trajectory_settings(section["trajectory"]).torque)
    lo, hi = arm.joint_limits()
    base = np.asarray(manifest["scene"]["base_position_world_m"])
    ko_lo, ko_hi = (np.asarray(manifest["scene"]["keep_out_world_m"][k]) for k in ("lo", "hi"))
    violations, per, motion = [], {}, {}
    for entry in manifest["trajectories"]:
        name, df = entry["name"], tables[entry["name"]]
        P, v = ck.tool_motion(df, kin, base)
        found = (ck.check_continuity(df, name) + ck.check_joint_ranges(df, name, lo, hi)
                 + ck.check_peaks(df, name, lim.qd_max, lim.qdd_max) + ck.check_tool_speed(df, name, v, lim.v_tool_max)
                 + ck.check_keep_out(df, name, P, entry["segments"], ko_lo, ko_hi))
        transfer = np.isin(df["segment"].to_numpy(), [s["id"] for s in entry["segments"] if s["kind"] == "transfer"])
        depth = ck.penetration(P, ko_lo, ko_hi)
        crown = manifest["scene"]["canopy_world_m"]
        margin = float(manifest["scene"].get("keep_out_margin_m", 0.0))
        clear, body, _ = ck.body_clearance(df, kin, base, np.asarray(crown["lo"]), np.asarray(crown["hi"]), margin)
        found += ck.check_clearance(df, name, clear, entry["segments"])
        k_min = int(np.argmin(np.where(transfer, clear, np.inf))) if transfer.any() else None
        per[name] = {**ck.peaks(df), "tool_speed_peak_m_s": float(v.max()),
                     "min_keep_out_clearance_transfer_m": float(-depth[transfer].max()) if transfer.any() else None,
                     "min_body_clearance_transfer_m": float(clear[k_min]) if k_min is not None else None,
                     "min_body_clearance_transfer_body": str(body[k_min]) if k_min is not None else None,
                     "min_body_clearance_transfer_t_s": float(df["t"].iloc[k_min]) if k_min is not None else None,
                     "max_approach_deviation_m": ck.approach_deviation(P, df["segment"].to_numpy(), entry["segments"]),
                     "duration_s": float(df["t"].iloc[-1]), "n_samples": int(len(df)),
                     "torque": torque_report(df, tt),
                     "n_violations": len(found), "violations_by_check": _count(found)}
        violations += found
        motion[name] = {"t": df["t"].to_numpy(), "P": P, "v": v, "depth": depth, "transfer": transfer}
        log.info("%s: %d violations %s", name, len(found), per[name]["violations_by_check"])
    result = {"limits": {"max_joint_speed_rad_s": lim.qd_max.tolist(), "max_joint_accel_rad_s2": lim.qdd_max.tolist(),
                         "max_tool_speed_m_s": lim.v_tool_max},
              "trajectories": per, "n_violations": len(violations), "violations_by_check": _count(violations),
              "runtime_s": time.perf_counter() - t0}
    return result, violations, motion


def _count(violations: list) -> dict[str, int]:
    out: dict[str, int] = {}
    for v in violations:
        out[v.check] = out.get(v.check, 0) + 1
    return out


def cycle_times(manifest: dict, name: str = "orchard") -> dict[str, Any]:
    """Pick instants of an orchard sequence and the time between consecutive picks [s]."""
    entry = next(e for e in manifest["trajectories"] if e["name"] == name)
    t = np.array([e["t"] for e in entry["events"]])
    gaps = np.diff(t)
    return {"n_picked": int(t.size), "first_pick_s": float(t[0]) if t.size else None,
            "mean_cycle_s": float(gaps.mean()) if gaps.size else None,
            "total_s": float(entry["segments"][-1]["t1"]) if entry["segments"] else 0.0,
            "per_fruit_including_first_s": float(entry["segments"][-1]["t1"] / t.size) if t.size else None}
