"""The steps of study baselines, one function per rule: one per task (tomato_harvest,
apple_pick, vine_prune), each returning JSON-ready results with one comparison row per
arm; the summary step joins them."""
from __future__ import annotations

import logging
import time
from pathlib import Path
from typing import Any, Mapping

import numpy as np
import pandas as pd

from casadi_models import kinematics, load_arm
from casadi_models.ik import IKOptions
from pipeline.toolkit.sampling import rng_from, seed_from
from pipeline.toolkit.reach import banded_spec
from pipeline.toolkit.stems import poses

from . import apple, tomato, vine
from .mounting import mount_tool

log = logging.getLogger("pipeline.baselines")


def mounted_arms(arms: list[str], tool_m: float, out_dir: str | Path) -> dict[str, str]:
    """Arm files with the task's end-effector, ``out_dir/<arm>_tool<mm>mm.yaml``; name -> path."""
    return {a: str(mount_tool(a, tool_m, Path(out_dir) / f"{a}_tool{round(tool_m * 1e3)}mm.yaml")) for a in arms}


def design_m(mm: Mapping[str, float], names) -> np.ndarray:
    return np.array([float(mm[k]) for k in names]) * 1e-3


# --------------------------------------------------------------------------- tomato_harvest
def tomato_study(c: Mapping[str, Any], th: Mapping[str, Any], seed: int, table: pd.DataFrame,
                 optimum: Mapping[str, Any], arms_dir: str | Path, threads: int = 0) -> dict[str, Any]:
    """tomato7 (paper's optimum, ours) and each commercial arm on the study's picking poses."""
    t0 = time.perf_counter()
    spec = banded_spec(th["picking"], threads)
    T, regions = poses(table), table["region"].to_numpy()
    # tomato_harvest's IK seed (the stream it names, read from the config, not imported): common
    # random numbers for every arm
    s = seed_from(seed, "tomato_harvest", "ik")
    names = load_arm(th["arm"]).design_names
    designs = {"paper optimum": design_m(th["designs_mm"]["paper_optimum"], names),
               "our optimum": design_m(optimum["chosen"], names)}
    rows = tomato.tomato7_rows(kinematics(th["arm"]), T, designs, spec, s, regions)
    files = mounted_arms(c["arms"], c["end_effector_mm"] * 1e-3, arms_dir)
    searches = {}
    for name, f in files.items():
        kin = kinematics(f)
        zero = tomato.evaluate_banded(kin, T, spec, s)
        rows.append(tomato.arm_row(name, "same base frame", zero, np.zeros(3), regions))
        log.info("%s same base: reachability %.2f %%", name, rows[-1]["reachability_pct"])
        if c["base_search"]["n_candidates"] > 0:
            off, cand = tomato.search_base(kin, T, spec, c["base_search"], s)
            ev = tomato.evaluate_banded(kin, tomato.shift_base(T, off), spec, s)
            rows.append(tomato.arm_row(name, "best base offset", ev, off, regions))
            searches[name] = cand
            log.info("%s best base %s mm: reachability %.2f %%", name, np.round(off * 1e3, 1).tolist(),
                     rows[-1]["reachability_pct"])
    return {"task": "tomato_harvest", "n_poses": int(len(T)), "end_effector_mm": c["end_effector_mm"],
            "acceptable_deg": th["picking"]["acceptable_deg"], "rows": rows, "base_search": searches,
            "arm_files": files, "runtime_s": time.perf_counter() - t0}


# --------------------------------------------------------------------------- apple_pick
def apple_study(c: Mapping[str, Any], ap: Mapping[str, Any], seed: int, arms_dir: str | Path) -> tuple[dict, dict]:
    """apple6 and each commercial arm on the study's orchard apples (+ extra seeded apples)."""
    t0 = time.perf_counter()
    orchard, canopy, study_apples, extra = apple.scene(ap, seed, int(c["extra_apples"]))
    pick_s, pre_s = apple.pick_targets(study_apples, orchard, canopy)
    pick_e, pre_e = apple.pick_targets(extra, orchard, canopy)
    opts = IKOptions(restarts=int(c["ik_restarts"]))
    s = int(rng_from(seed, "baselines", "apple_ik").integers(2**31))
    files = {ap["arm"]: ap["arm"], **mounted_arms(c["arms"], c["end_effector_mm"] * 1e-3, arms_dir)}
    rows, flags = [], {}
    for name, f in files.items():
        kin = kinematics(f)
        rs = apple.reachable(kin, pick_s, pre_s, orchard.base_offset, s, opts)
        re = apple.reachable(kin, pick_e, pre_e, orchard.base_offset, s, opts)
        rows.append(apple.arm_row(name, rs, re))
        flags[name] = np.concatenate([rs["reachable"], re["reachable"]])
        log.info("%s: %.1f %% of %d apples reachable", name, rows[-1]["reachability_pct"], len(flags[name]))
    P = np.array([a.position for a in study_apples + extra])
    result = {"task": "apple_pick", "n_study_apples": len(study_apples), "n_extra_apples": len(extra),
              "n_approach_directions": int(pick_s.shape[1]), "base_position_world_m": orchard.base_offset.tolist(),
              "canopy_world_m": {"lo": canopy.lo.tolist(), "hi": canopy.hi.tolist()},
              "end_effector_mm": c["end_effector_mm"], "rows": rows, "arm_files": files,
              "runtime_s": time.perf_counter() - t0}
    return result, {"apples": P, "reachable": flags, "base": orchard.base_offset}


# --------------------------------------------------------------------------- vine_prune
def vine_study(c: Mapping[str, Any], vp: Mapping[str, Any], seed: int, cut_points_csv: str | Path,
               arms_dir: str | Path) -> tuple[dict, dict]:
    """prubot7 (the study's result) and each commercial arm on the study's cut-points, plus
    the global translational indices of every arm section."""
    t0 = time.perf_counter()
    X, kinds, prubot_ok = vine.read_cut_points(cut_points_csv)
    ev = vp["evaluation"]
    n_mc = int(c["n_monte_carlo"])
    l2l3 = list(vp["optimisation"]["near_design_m"])
    prubot_ix = vine.section_indices(load_arm(vp["arm_section"]), 4, l2l3, n_mc, seed)
    rows = [vine.arm_row(vp["arm"], "l2 = l3 = 0.7 m (vine_prune result)", prubot_ok, kinds,
                         w2_mean_m6=prubot_ix["w2_mean"], iso_volume=prubot_ix["iso_volume"])]
    files = mounted_arms(c["arms"], c["end_effector_mm"] * 1e-3, arms_dir)
    flags = {vp["arm"]: prubot_ok}
    for name, f in files.items():
        ok = vine.reach(ev, f, X, seed)
        ixs = vine.section_indices(load_arm(name), 5, [], n_mc, seed)
        rows.append(vine.arm_row(name, "as built", ok, kinds, w2_mean_m6=ixs["w2_mean"], iso_volume=ixs["iso_volume"]))
        flags[name] = ok
        log.info("%s: %.1f %% of %d cut-points reached", name, rows[-1]["reachability_pct"], len(ok))
    result = {"task": "vine_prune", "n_cut_points": int(len(X)), "end_effector_mm": c["end_effector_mm"],
              "R_m": ev["R_m"], "shoulder_height_m": ev["shoulder_height_m"], "n_monte_carlo": n_mc,
              "rows": rows, "arm_files": files, "runtime_s": time.perf_counter() - t0}
    return result, {"X": X, "kinds": kinds, "reached": flags}


def comparison_table(results: list[Mapping[str, Any]]) -> pd.DataFrame:
    """One row per (task, arm, design) with the shared columns first."""
    rows = [r for res in results for r in res["rows"]]
    df = pd.DataFrame(rows)
    first = ["task", "arm", "design", "n_targets", "reachability_pct"]
    return df[first + [c for c in df.columns if c not in first]]
