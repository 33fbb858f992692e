"""``results/vine_prune/summary.json``: the headline numbers beside the paper's."""
from __future__ import annotations

from typing import Any, Mapping

from pipeline.core.summary import Headline, with_primary, with_tolerances, write_summary

from . import STUDY


def assumptions(section: Mapping[str, Any]) -> list[str]:
    """The readings of the paper behind the numbers (each also commented in the config)."""
    c, e = section["indices"], section["evaluation"]
    return [
        "Eq. 3's 1.28 m ~= 1.3 m is read as the reach rounded up to 0.1 m; the upper bound 1.4 m as lower + 0.1 m.",
        "|Det(J)| of the 3x4 translational Jacobian J'_T is read as sqrt(det(J J^T)) (its 3-D volume element).",
        "Integrals run over joints 2-4 of the Table 2 arm within the KUKA ranges (+-120, +-170, +-120 deg); "
        "joint 1 rotates the whole arm about the base axis and leaves the singular values unchanged.",
        "Eq. 15 is a degree-6 polynomial, so it is read as the joint-box mean of det(J J^T) = w^2 (Eq. 13's A "
        "with P = w over the joint-box volume). The Gosselin-Angeles ratio int w^2 / int w (degree 3) is reported too"
        f"; objective 1 uses the '{c['manipulability_form']}' form.",
        f"Global isotropy weighting: '{c['isotropy_weighting']}' (volume = Eq. 12-14 with |Det J| = w).",
        "Eq. 19 is enforced as two constraints g <= 0 with pymoo's constrained dominance, not as a penalty; NSGA-II "
        "uses SBX crossover (eta 15) and polynomial mutation (eta 20), which the paper does not name.",
        f"'Approximately l2 = l3 = 0.7 m' is read as both lengths within {section['optimisation']['near_tolerance_m']} m.",
        "prubot7 twist of joint 2 read as -pi/2 (Table 1 prints an over-lined pi/2): only then is the zero posture "
        "straight along the base axis and the elbow clears the wall by l1 - l2 sin 30 deg = 0.10 m at the joint-2 "
        "limits, the paper's reason for l1 = 0.45 m. The arm section (prubot_arm4) is a view of prubot7 (one source); "
        "its indices do not depend on this sign; Table 2's +pi/2 is computed as reading twist2_plus90.",
        "The arm section's q4 is Table 2's (zero at the 90-deg elbow, a4 = l3) with the iiwa range +-120 deg, the joint "
        "box that reproduces Eq. 15's printed digits (reading workspace_mean); prubot7's q4 (zero at the straight "
        "elbow) is computed as reading q4_zero_straight.",
        f"World model: trunk at the origin, shoulder R = {e['R_m']} m in front at h1 = {e['shoulder_height_m']} m, "
        "base on the platform wall l1 behind the shoulder, z0 towards the vine.",
        f"Cut-points (Fig. 12 is not in the text): {e['n_vines']} seeded vines with "
        f"{_counts(e['cut_points_per_vine'])} points; trunk radius {e['trunk_radius_m']} m, head box "
        f"+-{e['head_size_m']} m, kept canes of length B leaning up to {e['cane_lean_deg']} deg.",
        f"A cut-point counts as reached if the tool point reaches it with the tool axis within "
        f"{e['approach_cone_deg']} deg of the horizontal towards the vine and the straight retreat to the "
        f"pre-pruning point {e['pre_cut_distance_m']} m back is followed in {e['path_steps']} IK steps, within the "
        f"joint ranges; up to {e['attempts']} cut postures are tried. No collision checking.",
    ] + planning_assumptions(section)


def headline(ix: dict, opt: dict, ev: dict) -> list[Headline]:
    """Headline rows: Eq. 3-4, Eq. 15 a and b, Pareto extremes, count near 0.7/0.7, workspace, success."""
    ts, fit, paper = ix["task_space"], ix["eq15_fit"], ix["paper"]
    e = opt["extremes"]
    p1, p2 = opt["paper_point1_m"], opt["paper_point2_m"]
    m = opt["eq15_max_on_upper_reach"]
    cf = (ix.get("eq15_closed_form") or {}).get("workspace_mean")
    exact = (ix.get("eq15_exact") or {}).get("workspace_mean")
    halves = (f" (exact halves {_half(exact['a'])}, {_half(exact['b'])}: the printed digits)") if exact else ""
    explained = (f"; the printed a, b are {paper['a'] / cf['a']:.15f} and {paper['b'] / cf['b']:.15f} times the "
                 f"closed-form Gosselin-Angeles workspace mean{halves} (reading workspace_mean, rows below)") if cf else ""
    note_ab = (f"default: joint-box mean of det(J J^T); fit over {len(fit['points'])} quadrature points, max relative "
               f"residual {fit['max_rel_residual']:.1e}, cross term c = {fit['c_cross']:.1e}; a has the closed form "
               f"mean(sin^2 q2) mean(cos^2 q4) = {ix['a_closed_form']:.12f} over the KUKA ranges{explained}")
    ad = ix["at_design"]
    return [
        Headline("minimum reach sqrt(R^2 + h^2) (Eq. 3)", "m", 1.28, ts["reach_m"], ""),
        Headline("lower bound on l2 + l3 (Eq. 4)", "m", 1.3, ts["lower_m"], ""),
        Headline("upper bound on l2 + l3 (Eq. 4)", "m", 1.4, ts["upper_m"], ""),
        Headline("Eq. 15 coefficient a", "m^0", paper["a"], fit["a"], note_ab),
        Headline("Eq. 15 coefficient b", "m^0", paper["b"], fit["b"], "see a"),
        Headline("w'_T,Global at l2 = l3 = 0.7 m (Eq. 15 form)", "m^6", None, ad["gauss_legendre"]["w2_mean"],
                 f"Monte Carlo {ad['monte_carlo']['w2_mean']:.5f} +- {ad['monte_carlo_stderr']['w2_mean']:.5f}"),
        Headline("Delta'_T,Global at l2 = l3 = 0.7 m", "-", None, ad["gauss_legendre"]["iso_volume"],
                 f"volume-weighted; joint-box mean {ad['gauss_legendre']['iso_uniform']:.4f}"),
        Headline("Pareto point 1 l2 (max manipulability)", "m", p1[0], e["point1"][0],
                 f"the exact maximiser of Eq. 15 on l2 + l3 = {opt['design_space']['reach_upper_m']} m is "
                 f"({m['ours'][0]:.4f}, {m['ours'][1]:.4f}) with our a, b and ({m['paper_ab'][0]:.4f}, "
                 f"{m['paper_ab'][1]:.4f}) with the printed a, b: the difference in point 1 comes from a, b"),
        Headline("Pareto point 1 l3", "m", p1[1], e["point1"][1], "see point 1 l2"),
        Headline("Pareto point 2 l2 (max isotropy)", "m", p2[0], e["point2"][0],
                 f"l3/l2 = {e['point2'][1] / e['point2'][0]:.3f} (paper {p2[1] / p2[0]:.3f})"),
        Headline("Pareto point 2 l3", "m", p2[1], e["point2"][1], ""),
        Headline("Pareto front members near l2 = l3 = 0.7 m", "-", opt["paper_near_count"], opt["n_near_design"],
                 f"both lengths within {opt['near_tolerance_m']} m, of {opt['n_front']} front members (paper: "
                 "'approximately', of 250); the count depends on that tolerance"),
        Headline("chosen design l2 = l3 = 0.7 m dominated by front members", "-", None,
                 opt["chosen_design"]["dominated_by_front_members"], ""),
        Headline("Prubot workspace reach from the shoulder", "m", None, ev["reach_from_shoulder_m"],
                 "l2 + l3 + l4 = 1.84 m"),
        Headline("cut-points inside the reach (farthest cut-point distance)", "m", None,
                 ev["cut_point_distance_from_shoulder_m"][1], "paper: the workspace holds the vine completely"),
        Headline("cut-points reached (kinematic success)", "%", section_success(ev), ev["success_pct"],
                 f"{ev['n_cut_points']} seeded cut-points, first cut posture {ev['first_attempt_success_pct']:.1f} %; "
                 "paper: ~100 % path-planning success with collision checking (Lazy RRT), not comparable one to one"),
        Headline("elbow-to-wall clearance at the joint-2 limits", "m", 0.1, ev["elbow_wall_clearance_m"],
                 "paper: l1 = 0.45 m keeps the elbow off the wall; link radius 0.1 m"),
    ]


def _half(decimal: str) -> str:
    """Half of a decimal string, rounded to 15 decimals (exact: no binary round-off)."""
    from decimal import ROUND_HALF_EVEN, Decimal

    return str((Decimal(decimal) / 2).quantize(Decimal("1e-15"), rounding=ROUND_HALF_EVEN))


READING_WHY = {
    "workspace_mean": "Gosselin-Angeles workspace mean of det(J J^T) with dW = |det dp/d(q2,q3,q4)| dq = l2 l3^2 |cos q3| "
                      "cos^2 q4 dq (Eq. 12-14 with the square Jacobian of the integrated joints)",
    "workspace_measure": "both indices as workspace means, dW = |det dp/d(q2,q3,q4)| dq",
    "twist2_plus90": "joint 2's twist +pi/2 (Table 2 as printed) for the section and the 7R arm",
    "q4_zero_straight": "section's q4 from prubot7's straight elbow, iiwa range +-120 deg about it",
}


def readings_headline(ix: dict, opt: dict, rev: dict, paper_a: float, paper_b: float) -> list[Headline]:
    """Headline rows of each named reading (issue 13): a, b, the Pareto extremes, and for a twist
    reading the cut-point reachability and the elbow-wall clearance of the 7R arm."""
    out = []
    p1, p2 = opt["paper_point1_m"], opt["paper_point2_m"]
    for name, r in ix.get("readings", {}).items():
        why = READING_WHY.get(name, r.get("note", ""))
        fit, ratio = r["eq15_fit"], r["printed_over_ours"]
        form = f"{r['manipulability_form']}, isotropy {r['isotropy_weighting']}"
        cf = (ix.get("eq15_closed_form") or {}).get(r["manipulability_form"]) if not r["settings"].keys() & {
            "joint2_twist_deg", "q4_zero_shift_deg"} else None
        closed = (f"; closed form a = {cf['a']:.15f}, b = {cf['b']:.15f}, printed / closed form = "
                  f"{paper_a / cf['a']:.15f}, {paper_b / cf['b']:.15f}") if cf else ""
        out += [
            Headline(f"Eq. 15 coefficient a, reading {name}", "m^0", paper_a, fit["a"],
                     f"{why} ({form}); printed / this reading = {ratio['a']:.15f}; fit residual "
                     f"{fit['max_rel_residual']:.1e}, cross term c = {fit['c_cross']:.2e}{closed}"),
            Headline(f"Eq. 15 coefficient b, reading {name}", "m^0", paper_b, fit["b"],
                     f"printed / this reading = {ratio['b']:.15f}"),
        ]
        fr = opt.get("readings", {}).get(name)
        if fr:
            e = fr["extremes"]
            out += [
                Headline(f"Pareto point 1 l2 (max manipulability), reading {name}", "m", p1[0], e["point1"][0],
                         f"l3 = {e['point1'][1]:.4f} m (paper {p1[1]}); exact maximiser of the reading's Eq. 15 on "
                         f"l2 + l3 = upper reach: ({fr['eq15_max_on_upper_reach'][0]:.4f}, "
                         f"{fr['eq15_max_on_upper_reach'][1]:.4f}); {fr['n_front']} front members, "
                         f"{fr['n_near_design']} near 0.7/0.7"),
                Headline(f"Pareto point 2 l2 (max isotropy), reading {name}", "m", p2[0], e["point2"][0],
                         f"l3 = {e['point2'][1]:.4f} m, l3/l2 = {e['point2'][1] / e['point2'][0]:.3f} "
                         f"(paper {p2[1] / p2[0]:.3f})"),
            ]
        ev = rev.get(name)
        if ev:
            out += [
                Headline(f"cut-points reached (kinematic success), reading {name}", "%", 100.0, ev["success_pct"],
                         f"the default's {ev['n_cut_points']} seeded cut-points, 7R arm with joint 2's twist "
                         f"{ev['joint2_twist_deg']} deg ({ev['arm_file']})"),
                Headline(f"elbow-to-wall clearance over joint 2's range, reading {name}", "m", 0.1,
                         ev["elbow_wall_clearance_m"], "negative: the elbow passes behind the wall plane z0 = 0"),
            ]
    return out


def _counts(kinds: Mapping[str, int]) -> str:
    """'trunk 2, head 3, cane 2' (counts per kind, printed)."""
    return ", ".join(f"{k} {v}" for k, v in kinds.items())


def planning_assumptions(section: Mapping[str, Any]) -> list[str]:
    """The readings behind the planner comparison (Section 10-11)."""
    c = section["planning"]
    sc = c["scene"]
    return [
        "Planner comparison with OMPL's C++ planners (Debian's libompl 1.5.2, all eight of the paper's: RRT, "
        "LazyRRT, RRTConnect, KPIECE1, BKPIECE1, LBKPIECE1, EST, SBL, default parameters) instead of CoppeliaSim "
        "4.1 (OMPL inside, version not stated); the capsule clearance is CasADi-generated C called by pointer, so "
        "no Python runs during a search.",
        f"Collision model: links as capsules of radius {section['evaluation']['link_radius_m']} m (Section 6), the "
        f"0.44 m end-effector as a capsule of radius {c['tool_radius_m']} m (not stated); trunk, wire 1 (radius "
        f"{sc['wire_radius_m']} m), posts at x = +-{sc['post_spacing_m'] / 2} m, kept canes leaning "
        f"+-{c['kept_cane_lean_deg']} deg, head sphere of radius {sc['head_radius_m']} m, ground, platform wall. "
        "Touching counts as free. The paper used meshes of SolidWorks models (not available).",
        "Self-collision of non-adjacent links is part of the validity check (the paper did not avoid it but "
        "repeated a run in which it happened)." if c["self_collision"] else "Self-collision is not checked.",
        f"Cut-points per side: {'; '.join(f'{side} {_counts(k)}' for side, k in c['cut_points'].items())} (paper: 7 left, 4 right; Fig. 12 is not in the text): seeded trunk "
        "and head points as in the evaluation step, cane points at the kept canes' ends; both sides planned with the "
        "same robot placement (the world model is symmetric about the row plane).",
        f"Test 2 start: the tool at {c['home_point_m']} m (world), 0.5 m in front of the vine plane, tool axis towards "
        "the vine. Test 1 starts there too and each run stops at its first failed segment.",
        "Goal: one IK pre-pruning posture per cut-point (a single goal state, OMPL's default 5 % goal bias); the "
        "paper does not say how many goal configurations its adjusted motionPlanningDemo1 script tried.",
        f"Each query stops after {c['max_checks']} state validity checks or {c['max_samples']} sampled states "
        f"(LazyRRT grows its tree without checking it) or {c['time_limit_s']} s (a safety cap, counted when it "
        "fires); motions checked every "
        f"{c['resolution_rad']} rad in joint space; the paper's time limit is not stated. Planners are ranked by "
        "Test 2 success, then Test 1 success, then mean validity checks per Test 2 query (a seeded, machine-"
        "independent effort); wall times are reported beside it, on this machine, not comparable to CoppeliaSim's.",
        "OMPL's RNG is seeded before every query from the run seed and the query's key (planner, test, side, run, "
        "cut-point), so each query's outcome and path repeat exactly.",
    ]


def planning_headline(pl: dict) -> list[Headline]:
    """Headline rows of the planner comparison (paper: Lazy RRT best, KPIECE worst).

    Every planner named in a quantity is fixed by the config, the paper or the deterministic
    ranking, never by a measured time; only rows in s carry times.
    """
    t = {r["planner"]: r for r in pl["table"]}
    rk = pl["ranking"]
    if not t:
        return []
    best_p, worst_p = pl["paper"]["best"], pl["paper"]["worst"]
    order = ", ".join(f"{n} {t[n]['test2_success_pct']:.0f} % / {t[n]['test2_checks_mean']:.0f}" for n in rk["order"])
    budget = pl["termination"]["max_checks"]
    lazy = f" (LazyRRT here: {t['LazyRRT']['test2_checks_mean']:.0f} checks per query)" if "LazyRRT" in t else ""
    why = ("reasons for differences, not tuned away: (1) collision model: capsules and primitives instead of the "
           "paper's meshes; (2) termination: a validity-check and sample budget instead of an unstated time limit; in "
           "CoppeliaSim mesh collision checks dominate the time, which favours LazyRRT's lazy checking" + lazy +
           "; (3) goal sampling: one exact IK goal posture per cut-point, which the one-tree planners (RRT, LazyRRT) "
           "reach only through their 5 % goal bias; the paper does not say how many goal configurations its adjusted "
           "motionPlanningDemo1 script tried")
    out = [Headline("paper planners run (native OMPL)", "-", 8, len(t),
                    f"OMPL {pl['ompl_version']} C++: " + ", ".join(t))]
    for name, role, paper_t2 in ((best_p, "best", 100), (worst_p, "worst", 72)):
        if name not in t:
            continue
        r = t[name]
        out += [
            Headline(f"rank of {name} (paper's {role})", "-", 1 if role == "best" else 8, rk["rank"][name],
                     f"of {len(t)}, by Test 2 success, Test 1 success, then mean validity checks (Test 2 "
                     f"success / checks: {order}); {why}"),
            Headline(f"Test 1 success, {name}", "%", r["paper_test1_success_pct"], r["test1_success_pct"],
                     f"{r['test1_runs']} runs"),
            Headline(f"Test 2 success, {name} (paper's {role})", "%", paper_t2, r["test2_success_pct"],
                     f"{r['test2_queries']} queries, budget {budget} validity checks or "
                     f"{pl['termination']['max_samples']} samples each"),
            Headline(f"Test 2 median planner time, {name} (paper's {role})", "s", 5 if role == "best" else 15,
                     r["wall_test2_median_s"],
                     f"native C++ on this machine; paper: CoppeliaSim on a 1.8 GHz laptop, "
                     f"{'<= 5' if role == 'best' else '>= 15'} s. No tolerance: an absolute time measures the "
                     "machine and its load as much as the planner; the ratio row below is compared instead"),
        ]
    if best_p in t and worst_p in t and t[best_p]["wall_test2_median_s"] > 0:
        # Both medians come from the same job on the same machine: their ratio cancels the
        # machine's speed and (to first order) its load, unlike either time alone.
        out.append(Headline(f"{RATIO_ROW}, {worst_p} / {best_p} (paper's worst / best)", "-", 15 / 5,
                            t[worst_p]["wall_test2_median_s"] / t[best_p]["wall_test2_median_s"],
                            "paper: >= 15 s against <= 5 s; ours: both medians timed in the same job"))
    b, w = t[rk["best"]], t[rk["worst"]]
    out += [
        Headline(f"Test 2 success, best-ranked planner ({b['planner']})", "%", 100, b["test2_success_pct"],
                 f"paper best: {best_p} (~100 %)"),
        Headline(f"Test 2 mean validity checks, best-ranked planner ({b['planner']})", "-", None,
                 b["test2_checks_mean"], "seeded, machine-independent effort"),
        Headline(f"Test 2 success, worst-ranked planner ({w['planner']})", "%", 72, w["test2_success_pct"],
                 f"paper worst: {worst_p} (~72 %)"),
        Headline(f"Test 2 mean validity checks, worst-ranked planner ({w['planner']})", "-", None,
                 w["test2_checks_mean"], f"a failed query counts the checks it spent (budget {budget})"),
    ]
    return out


def section_success(ev: dict) -> float:
    return ev.get("paper_success_pct", 100.0)


METHOD = """
The l2 + l3 bounds follow from the vine task space (Eq. 2-4). The translational Jacobian of the 4R
arm section (Table 2) is a CasADi Function with (l2, l3) as inputs; local manipulability and isotropy
(Eq. 5, 7-9) are integrated over joints 2-4 by composite Gauss-Legendre quadrature split at the
singular postures and cross-checked by seeded Monte Carlo. The closed form of Eq. 15 is derived from
the Jacobian's structure and its coefficients fitted on a grid of designs; Eq. 16 follows from
homogeneity, so the isotropy is tabulated over l3/l2. NSGA-II (pymoo) solves Eq. 17-20 with these
closed forms; 1,000,000 random feasible designs map the objective space. The 7R Prubot with the
chosen design is placed in front of a vine model; its workspace is sampled by Monte Carlo and each
seeded cut-point is checked by batched IK for a cut pose and a straight 10 cm retreat. The planner
comparison (Tests 1-2) plans phase 1 in joint space with all eight of OMPL's planners in C++ against a
capsule model of the arm and the vine row (clearances as one CasADi Function, generated to C), from IK
pre-pruning postures, each query seeded and bounded by a number of validity checks so that the run is
reproducible; planners are ranked by success and validity checks, with wall times beside.
"""


# Tolerances, stated before looking at our values (pipeline.core.summary.with_tolerances).
_PRINTED = ("printed", "the pipeline recomputes the paper's own arithmetic")
TOL_DESIGN = {
    "minimum reach": _PRINTED, "lower bound on l2": _PRINTED, "upper bound on l2": _PRINTED,
    "Eq. 15 coefficient": ("printed", "the paper prints 15 digits; a derivation should reproduce them"),
    "Pareto point": (0.02, "2 cm: the extreme points of a stochastic optimiser's front are reproducible to a few cm"),
    "Pareto front members near": ("50%", "a count of front members depends on the population and the sampling"),
    "cut-points reached": (1.0, "1 pp: a success share over seeded cut-points (the paper simulates one vine)"),
    "elbow-to-wall clearance": (0.01, "1 cm: the paper states the clearance to the centimetre"),
}
RATIO_ROW = "Test 2 median planner time ratio"
TOL_PLANNING = {
    "paper planners run": ("printed", "all eight of the paper's planners should run"),
    "rank of": (1.0, "one place in a ranking of eight"),
    "Test 1 success": (10.0, "10 pp: a success share over a few queries moves in steps of 7-14 pp"),
    "Test 2 success": (10.0, "10 pp: a success share over a few queries moves in steps of 7-14 pp"),
    # Timings decide no verdict on their own (absolute times carry no tolerance): only the ratio
    # of two planners timed in the same job is compared.
    RATIO_ROW: ("50%", "a ratio of two planners' times in one job; the collision model "
                                         "(capsules, not meshes) changes what a check costs"),
}


# Primary rows, most important first (pipeline.core.summary.with_primary).
PRIMARY_RULE = ("Primary: the Eq. 15 coefficients and the Pareto extremes of the default reading, the cut-points "
                "reached and the elbow clearance of the 7R arm, and the planner comparison's ranks and Test 2 success "
                "rates. Not primary: the task-space bounds (the paper's own arithmetic on its stated inputs), the "
                "other readings of the twist and the manipulability (reported beside the default), the count of "
                "planners run (an input), planner times and validity checks (no verdict or no published value), "
                "and the front counts.")
PRIMARY = ("Eq. 15 coefficient a$", "Pareto point 2 l2 (max isotropy)$", "cut-points reached (kinematic success)$",
           "Eq. 15 coefficient b$", "Pareto point 1 l2 (max manipulability)$", "Pareto point 1 l3$",
           "Pareto point 2 l3$", "elbow-to-wall clearance at the joint-2 limits")
PRIMARY_PLANNING = ("rank of", "Test 2 success")


def _planning_rows(pl: dict) -> list[Headline]:
    rows = planning_headline(pl)
    ratio = any(h.quantity.startswith(RATIO_ROW) for h in rows)  # absent unless both of the paper's planners ran
    return with_tolerances(rows, {k: v for k, v in TOL_PLANNING.items() if ratio or k != RATIO_ROW})


def write_vine_summary(path, section: Mapping[str, Any], config_name: str, seed: int, ix: dict, opt: dict,
                       ev: dict, pl: dict | None = None, rev: dict | None = None) -> dict:
    """Write the study's summary.json (runtime = the sum of the steps' runtimes).

    ``rev``: the 7R arm's cut-point reachability under each twist reading (readings_evaluation.json).
    """
    ev = {**ev, "paper_success_pct": section["evaluation"]["paper_success_pct"]}
    rev = rev or {}
    readings = {k: {kk: vv for kk, vv in v.items() if kk != "table"} for k, v in ix.get("readings", {}).items()}
    details = {"task_space": ix["task_space"],
               "indices": {**{k: v for k, v in ix.items() if k not in ("task_space", "readings")},
                           "readings": readings},
               "optimisation": opt, "evaluation": ev, "readings_evaluation": rev,
               "planning": pl if pl is not None else "not run"}
    runtime = sum(x.get("runtime_s", 0.0) for x in (ix, opt, ev, pl or {})) + \
        sum(r.get("runtime_s", 0.0) for r in rev.values())
    c = section["indices"]
    rows = (with_tolerances(headline(ix, opt, ev), TOL_DESIGN)
            + (_planning_rows(pl) if pl else [])
            + with_tolerances(readings_headline(ix, opt, rev, c["paper_a"], c["paper_b"]), TOL_DESIGN, strict=False))
    rows = with_primary(rows, PRIMARY + (PRIMARY_PLANNING if pl else ()))
    return write_summary(path, study=STUDY, config_name=config_name, seed=seed, runtime_s=runtime,
                         headline=rows, details=details, assumptions=assumptions(section) + readings_assumptions(section),
                         method=METHOD, primary_rule=PRIMARY_RULE)


def readings_assumptions(section: Mapping[str, Any]) -> list[str]:
    """One line per named reading: what it changes (all are computed; the default is the config's)."""
    return [f"Reading {r['name']} (reported beside the default, not used for it): "
            f"{READING_WHY.get(r['name'], r.get('note', ''))}." for r in section.get("readings", [])]
