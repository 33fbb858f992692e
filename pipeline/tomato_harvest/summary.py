"""``results/tomato_harvest/summary.json``: the headline numbers beside the paper's."""
from __future__ import annotations

from typing import Any, Mapping, NamedTuple

from pipeline.core.summary import Headline, with_primary, with_tolerances, write_summary

from .settings import DESIGN_NAMES

STUDY = "tomato_harvest"
PAPER = {"d1": 122.3, "d3": 363.3, "d5": 600.0, "d7": 287.0, "sigma": 6.275, "L_text": 403.3507,
         "L_table4": 1372.9, "reach": 92.88}  # Peng et al. 2024, Section 2.3.2 and Table 4


class SweepPeak(NamedTuple):
    """One single-length sweep of the paper's Fig. 7 (Section 3.1 text): where its reachability
    peaks and what the paper's optimum takes. They differ only for d5, whose sweep peaks at
    623.2 mm (95.23 %), beyond Eq. 14's 600 mm bound; the optimum keeps d5 = 600 mm (92.88 %)."""

    peak_mm: float          # length at the sweep's peak [mm]
    peak_pct: float         # reachability at that peak [%]
    optimum_mm: float       # the paper's optimum for this length [mm]
    optimum_pct: float      # reachability the paper gives there [%]


# Peng et al. 2024, Fig. 7: the one table of the sweep peaks (used by the figure and the summary).
PAPER_SWEEP_PEAKS = {"d1": SweepPeak(122.3, 93.02, 122.3, 93.02), "d3": SweepPeak(363.3, 93.22, 363.3, 93.22),
                     "d5": SweepPeak(623.2, 95.23, 600.0, 92.88), "d7": SweepPeak(287.0, 93.29, 287.0, 93.29)}


def assumptions(section: Mapping[str, Any]) -> list[str]:
    """The readings of the paper behind this study's numbers (each also in the config)."""
    ts, pk, ch = section["task_space"], section["picking"], section["choice"]
    return [
        "Eq. 1 as printed (Y_e = X_e x Z_e) is left-handed (det -1); we use Y_e = Z_e x X_e (det +1).",
        "The workspace Z range 497-977 mm (base frame) is the ripe-fruit band 1150-1630 mm above the ground minus "
        "the 653 mm base height.",
        f"Main stem: unit vector at {ts['stem_angle_deg']} deg to +X, azimuth about +X {ts['stem_azimuth_deg']} deg "
        "from +Y (90 = in the row plane x-z, pointing up): the stem leans along the row.",
        "Peduncle endpoints are uniform directions on the sphere about the crossing point A; 'unreasonable' vectors "
        f"are those within {ts['min_angle_to_stem_deg']} deg of the stem axis or whose picking point O lies outside "
        "the workspace. A bunch whose regions lack candidates is redrawn (new A and stem), counted in the details.",
        "Regions (Fig. 3a missing): sectors of 90 deg in the plane normal to the stem around back = +Y (away from the "
        "robot), right = back x stem (towards +X and down), front = -back, left = -right: I front, II back, III left, "
        f"IV right; {ts['region_counts']} peduncles drawn per bunch without replacement.",
        "Picking point O 10 mm along the peduncle from A; |AB| = 30 mm, |OC| = 20 mm (Section 2.1.3). The "
        "task poses (paper: 100 x 16 = 1600) are the ideal postures (Eq. 1); acceptable postures R_s Rot(y_e, eps), eps = 90 deg - alpha.",
        "Algorithm 1's discrete inner loop (alpha from 90 deg outwards in 2 deg steps) is replaced by the IK "
        f"engine's continuous free angle about y_e within widening bands |eps| <= {pk['bands_deg']} deg; a pose "
        "is solved in the first band that admits a solution. The discrete loop is run too for comparison.",
        "Eq. 11 is garbled: alpha_n = 90 deg - |eps_n| in [0, 90] deg, sigma = mean(90 deg - alpha_n) in DEGREES "
        "(the paper's 6.275 fits degrees); a pose unsolved within the last band gets alpha_n = 0 (Algorithm 1's "
        "loop ends at alpha = 0), i.e. contributes 90 deg. Two other readings are reported beside it, not used for "
        "the optimisation (pipeline/tomato_harvest/sigma.py): the band edge alpha = 60 deg of a search limited to "
        "60-120 deg, and unsolved poses excluded.",
        "Reachable (Eq. 15) = IK solved with the tool Z axis at 60-120 deg to the peduncle (|eps| <= 30 deg); "
        "IK success = position error <= 0.01 mm and rotation error <= 0.001 deg within the Eq. 4 joint limits "
        f"(numeric LM engine with {pk['restarts']} seeded restarts per band instead of the paper's PSO).",
        "L (Eq. 12) is the sum d1 + d3 + d5 + d7 [mm]: the text's L = 403.3507 is not this sum (122.3 + 363.3 + "
        "600 + 287 = 1372.6; Table 4 prints 1372.9 with d3 = 363.6). We report the sum and show both printed values.",
        "NSGA-II (pymoo): SBX crossover with probability pc, polynomial mutation with per-variable probability pm; "
        "the random initial population is drawn within Eq. 14 (the initial design, d7 = 400.3 mm > 300 mm, is "
        "outside the bounds and is only evaluated for comparison); the paper's convergence stop (1e-6) is not used.",
        f"Design chosen from the front by rule '{ch['rule']}' (weight on normalised L = {ch['weight_L']}, on "
        "normalised sigma 1 - that): our reading of the paper's 'optimal individual coefficient lambda = 0.3'.",
        "Fig. 8 points (positions not published): A(4i+j), x = -200, 0, 200 mm, j = front-top, rear-top, "
        "front-bottom, rear-bottom corners of the y-z section; stem at 45 deg in the row plane; only the stem-angle "
        "filter applies there.",
        "Fig. 9 / Table 4 traversal: crossing points on a grid over the workspace, one bunch of 2/2/1/11 peduncles "
        "each (picking points on the faces may lie up to 10 mm outside); reachability = share of reachable poses.",
        "d7 includes the 175 mm end-effector (arm file): the tool frame is DH frame 7.",
    ]


def _rows_design(opt: Mapping) -> list[Headline]:
    ch = opt["chosen"]
    rows = [Headline(f"optimum {k}", "mm", PAPER[k], ch[k], "chosen from our Pareto front (rule in config)")
            for k in DESIGN_NAMES]
    rows.append(Headline("optimum sigma (Eq. 11)", "deg", PAPER["sigma"], ch["sigma_deg"],
                         "paper's unit not stated; our sigma in degrees on our sampled task poses"))
    rows.append(Headline("optimum L = d1 + d3 + d5 + d7 (Eq. 12)", "mm", PAPER["L_table4"], ch["L_mm"],
                         "paper: Table 4 sum 1372.9; the text's L = 403.3507 is not the sum of its lengths (1372.6)"))
    return rows


def headline(task: Mapping, opt: Mapping, cmp: Mapping, val: Mapping) -> list[Headline]:
    """Headline rows: optimum, sigma, L, reachability of the designs, traversal, discrete search."""
    D = cmp["designs"]
    rows = _rows_design(opt)
    rows.append(Headline("L stated in the text", "mm", PAPER["L_text"], opt["reference_designs"]["paper_optimum"]["L_mm"],
                         "ours: the sum of the paper's optimum lengths; 403.3507 matches no sum of them"))
    p = D["paper_optimum"]["continuous"]
    rows.append(Headline("sigma of the paper's optimum, our model", "deg", PAPER["sigma"], p["sigma_deg"],
                         f"same {task['n_poses']} poses; discrete Algorithm 1: {D['paper_optimum']['discrete']['sigma_deg']:.3f} deg. "
                         "If every reached pose were at alpha = 90 deg, sigma = 90 deg x unreached share"))
    for name, label in (("initial", "initial design"), ("paper_optimum", "paper's optimum"), ("ours", "our optimum")):
        label = label if label.startswith("our") else f"the {label}"
        paper = PAPER["reach"] if name == "paper_optimum" else None
        rows.append(Headline(f"reachability of {label}, {task['n_poses']} task poses", "%", paper,
                             100 * D[name]["continuous"]["reachability"],
                             f"discrete Algorithm 1: {100 * D[name]['discrete']['reachability']:.2f} %"
                             + ("; paper: 92.88 % over its workspace traversal" if paper else "; not in the paper")))
    tr = val["traversal"]["reachability"]
    rows.append(Headline("workspace traversal reachability, paper's optimum", "%", PAPER["reach"],
                         100 * tr["paper_optimum"], f"{val['traversal']['n_grid_points']} grid crossing points x 16 "
                         f"peduncles = {val['traversal']['n_poses']} poses (paper: over 12,000 picking points)"))
    rows.append(Headline("workspace traversal reachability, our optimum", "%", PAPER["reach"], 100 * tr["ours"],
                         "paper's value is for its own optimum"))
    rows.append(Headline("workspace traversal reachability, initial design", "%", None, 100 * tr["initial"],
                         "not reported in the paper"))
    d5 = val["sweep_peaks"]["d5"]
    p5 = PAPER_SWEEP_PEAKS["d5"]
    rows.append(Headline("d5 sweep: best d5", "mm", p5.peak_mm, d5["best_value_mm"],
                         f"reachability {100 * d5['best_reachability']:.2f} % there; paper's Fig. 7c sweep peak: "
                         f"{p5.peak_pct} % at {p5.peak_mm} mm (beyond Eq. 14's bound), its optimum keeps "
                         f"d5 = {p5.optimum_mm:g} mm at {p5.optimum_pct} %; sweep range in config"))
    by = val["spheres"]["by_region"]
    order = " > ".join(k.removeprefix("region_") for k, _ in sorted(by.items(), key=lambda kv: -kv[1]))
    rows.append(Headline("Fig. 8 points: mean reachability", "%", None, 100 * val["spheres"]["mean_reachability"],
                         f"region order ours: {order}; paper: II > I > IV > III"))
    rows.append(Headline("task-space sampling: poses", "-", 1600, task["n_poses"],
                         f"{task['n_models']} bunches x 16; det R in [{task['det_R_range'][0]:.6f}, "
                         f"{task['det_R_range'][1]:.6f}]"))
    return rows


SIGMA_READING_WHY = {
    "alpha_zero": "unsolved pose at alpha = 0 (adds 90 deg; the default)",
    "band_edge": "search limited to alpha in 60-120 deg, a pose not reached there at the band edge alpha = 60 deg "
                 "(adds 30 deg)",
    "excluded": "mean over the poses reached in the 60-120 deg band only",
}


def sigma_rows(task: Mapping, cmp: Mapping, front=None) -> list[Headline]:
    """Eq. 11 under each reading of an unsolved pose, for the initial design, the paper's optimum
    and ours; then the designs on our front that dominate the paper's optimum under our model."""
    from .sigma import READINGS, dominating

    D = cmp["designs"]
    rows = []
    for name, label in (("paper_optimum", "the paper's optimum"), ("initial", "the initial design"),
                        ("ours", "our optimum")):
        r = D[name]["continuous"].get("sigma_readings")
        if not r:
            continue
        rd = D[name]["discrete"].get("sigma_readings", {})
        for reading in READINGS:
            rows.append(Headline(f"sigma of {label}, reading {reading}", "deg",
                                 PAPER["sigma"] if name == "paper_optimum" else None, r[reading],
                                 f"{SIGMA_READING_WHY[reading]}; {r['n_in_band']} of {r['n_poses']} poses reached in "
                                 f"the band, {r['n_solved']} solved at any angle; discrete Algorithm 1: "
                                 f"{rd.get(reading, float('nan')):.3f} deg"))
    if front is not None:
        p = D["paper_optimum"]["continuous"]
        dom = dominating(front, p["sigma_deg"], p["L_mm"])
        rows.append(Headline("designs on our front dominating the paper's optimum (our model)", "-", None, len(dom),
                             f"paper's optimum under our model: sigma {p['sigma_deg']:.3f} deg, L {p['L_mm']:.1f} mm; "
                             f"of {len(front)} front members"))
        for k, r in dom.iterrows():
            rows.append(Headline(f"front design {k + 1} dominating the paper's optimum: sigma", "deg", None,
                                 float(r["sigma_deg"]),
                                 f"d1, d3, d5, d7 = {r['d1_mm']:.1f}, {r['d3_mm']:.1f}, {r['d5_mm']:.1f}, "
                                 f"{r['d7_mm']:.1f} mm; L = {r['L_mm']:.1f} mm (paper's optimum {p['L_mm']:.1f} mm)"))
    return rows


METHOD = """
One hundred tomato picking models are sampled in the predefined workspace (Peng et al. 2024,
Section 2.3.1): crossing point, main stem at 30-60 deg to +X, 1000 uniform peduncle endpoints,
classified into four regions around the stem, 2/2/1/11 selected per bunch, picking point 10 mm
along each peduncle, ideal cutting posture from Eq. 1 made right-handed. For an arm design
(d1, d3, d5, d7) every pose is solved by the batched IK engine with the rotation about the tool y
axis free within widening bands (Algorithm 1's search for the picking angle, made continuous);
sigma (Eq. 11, degrees) and L (Eq. 12) are the objectives of a seeded NSGA-II (pymoo) within the
Eq. 14 bounds. The chosen design, the paper's optimum and the initial design are compared on the
task poses (continuous and discrete search), in single-parameter sweeps (Fig. 7), at 12 points
with uniform peduncle spheres (Fig. 8) and over a grid traversal of the workspace (Fig. 9, Table 4).
"""


# Tolerances, stated before looking at our values (pipeline.core.summary.with_tolerances).
_DESIGN = ("5%", "a stochastic optimiser's chosen design is reproducible to a few percent of each length")
_SIGMA = (0.5, "0.5 deg: sigma is a mean over sampled task poses and the paper's sample is not published")
_REACH = (2.0, "2 pp: the sampling error of a share over 1600 task poses is ~0.7 pp; the sample is not published")
TOLERANCES = {
    "optimum d": _DESIGN, "optimum L": _DESIGN, "d5 sweep": _DESIGN, "optimum sigma": _SIGMA,
    "L stated in the text": ("printed", "the text's L should equal the sum of the printed lengths"),
    "sigma of the paper's optimum": _SIGMA, "reachability of": _REACH, "workspace traversal reachability": _REACH,
    "task-space sampling": ("printed", "the paper's task-space size"),
}
TOL_SIGMA = {"sigma of": _SIGMA}
# Primary rows, most important first (pipeline.core.summary.with_primary).
PRIMARY_RULE = ("Primary: the paper's optimum under our model (sigma, reachability over the task poses and the "
                "workspace traversal) and the design our NSGA-II chooses (sigma, lengths, L). Not primary: the other "
                "readings of Eq. 11, the text's L (an arithmetic check of the paper's print), the task-pose count "
                "(an input), the d5 sweep and Fig. 8 points (intermediate figures), the initial design, and front "
                "designs the paper does not have.")
PRIMARY = ("sigma of the paper's optimum, our model", "reachability of the paper's optimum", "optimum sigma",
           "workspace traversal reachability, paper's optimum", "optimum d", "optimum L")
BETA = 1e-6  # Peng et al. 2024: NSGA-II stops when the front changes by less than beta


def alerts(opt: Mapping[str, Any]) -> list[str]:
    """NSGA-II stopped at its generation cap while the front still changed (beta rule unmet)."""
    change = opt.get("last_change")
    if change is not None and change >= BETA:
        return [f"NSGA-II stopped at its generation cap ({opt['nsga2']['n_gen']}) with the best weighted "
                f"objective still changing by {change:.3g} in the last generation (the paper's beta = 1e-6 is not met); "
                "the codesign study's tomato_harvest case runs to convergence"]
    return []


def motion_rows(manifest: Mapping[str, Any] | None) -> list[Headline]:
    """The picking motions' collision rows (motions/manifest.json of rule tomato_harvest_motions):
    the share of the peduncles tried whose picking and pre-approach postures clear the plant, and
    the smallest clearance along the motions as executed (planned segments' paths)."""
    if not manifest:
        return []
    from pipeline.toolkit.planning import executed_clearance_row
    bunches = manifest["scene"]["bunches"]
    picked = sum(len(b["picked_rows"]) for b in bunches)
    tried = picked + sum(len(b["skipped_rows"]) for b in bunches)
    reports = [b["planning"] for b in bunches if b.get("planning", {}).get("use")]
    rows = []
    if tried:
        rows.append(Headline("collision-free picks of the sampled bunches (chosen design)", "%", None,
                             100.0 * picked / tried,
                             f"{picked} of {tried} peduncles tried in {len(bunches)} bunches got a picking and "
                             "pre-approach posture whose bodies clear the bunch's main stem (a capsule) by its margin "
                             "and each other; the others were skipped"
                             + ("" if reports else "; collision check off (tomato_harvest.motions.collision.use)")))
    row = executed_clearance_row("smallest clearance along the picking motions", reports, "the plant")
    rows += [row] if row else []
    return rows


def write_tomato_summary(path, section: Mapping[str, Any], config_name: str, seed: int, task: dict, opt: dict,
                         cmp: dict, val: dict, front=None, motions: Mapping[str, Any] | None = None) -> dict:
    """Write the study's summary.json (runtime = the sum of the steps' runtimes); ``front``: our
    Pareto front (DataFrame of pareto_front.csv) for the rows of designs dominating the paper's;
    ``motions``: the picking motions' manifest (its collision rows, :func:`motion_rows`)."""
    details = {"task_space": task, "optimisation": {k: v for k, v in opt.items()}, "comparison": cmp,
               "validation": val, "paper": {**PAPER, "fig7_peaks": {k: v._asdict() for k, v in PAPER_SWEEP_PEAKS.items()},
                                            "fig8_region_order": "II > I > IV > III"}}
    runtime = sum(x.get("runtime_s", 0.0) for x in (task, opt, cmp, val))
    return write_summary(path, study=STUDY, config_name=config_name, seed=seed, runtime_s=runtime,
                         headline=with_primary(with_tolerances(headline(task, opt, cmp, val), TOLERANCES)
                                               + with_tolerances(sigma_rows(task, cmp, front), TOL_SIGMA, strict=False)
                                               + motion_rows(motions),
                                               PRIMARY), details=details,
                         assumptions=assumptions(section), method=METHOD, alerts=alerts(opt),
                         primary_rule=PRIMARY_RULE)
