"""``results/tomato_prune/summary.json``: the headline numbers beside the paper's."""
from __future__ import annotations

import math
from typing import Any, Mapping

from pipeline.core.summary import Headline, with_primary, with_tolerances, write_summary

from .sensitivity import closest_reading
from .study import STUDY

METHOD = (
    "Seeded cut points in the target pruning space (1000 at full scale) times 210 fixed branch directions give "
    "210,000 branch growth forms. For the PRRPR arm (Table 1) the tool axis is the telescope axis, so a cut point and "
    "a slide position d1 fix the whole posture in closed form; the posture-optimal IK (Eq. 11-13) searches d1 "
    "on a dense grid for all forms at once and refines by golden section, maximising the angle between tool "
    "axis and branch within the joint limits. A running minimum of the telescope extension over the admissible "
    "slide positions gives the exact reachability v(d1max, d4max) (Section 5.1) on the whole design grid in one "
    "pass; the Fig. 6/7 sweeps are its sections and the design is the smallest d1max + d4max keeping v near its "
    "value at the design bounds. Every solution is checked by the CasADi forward kinematics; the paper's "
    "penalty + golden section + Powell solver runs on a seeded subsample as a baseline. The same posture problem "
    "is also built as a CasADi NLP from the arm file (a batched feasible-path SQP whose KKT step is generated C, "
    "warm-started along the directions; IPOPT on a subset for the speed ratio) and checked against the closed form "
    "on every form; the minimax of the two lengths is solved as CasADi problems over the forms the NLP reaches: "
    "the all-reachable front with the posture NLP as oracle, the coupled epigraph NLP (postures free) started from "
    "it, and an LP with the posture-optimal postures fixed. A sensitivity table gives v "
    "at the paper's design and the designed lengths under each reading of the unstated task-space geometry."
)


def assumptions(section: Mapping[str, Any]) -> list[str]:
    """The readings of the paper behind the numbers (each also commented in config.yaml)."""
    t, o = section["task_space"], section["optimisation"]
    return [
        f"Task space (no base position is given): slide axis on the rail centre line, stems {t['row_distance_mm']} mm "
        f"across (half the 915 mm row spacing), cut points uniform within +-{t['stem_band_mm']} mm of the stem line, "
        f"along {t['row_span_mm']} mm of row from the slide start, at {t['height_above_ground_mm']} mm above the ground "
        f"with the arm base {t['base_height_mm']} mm above the ground.",
        f"The 210 directions: {t['n_opening']} opening angles {t['opening_deg'][0]}-{t['opening_deg'][1]} deg from the "
        f"upright main stem (Section 2.2) x {t['n_azimuth']} evenly spaced azimuths; the paper gives only the count.",
        "'Maximum angle alpha' (Eq. 13) is read as the largest acute angle between tool z axis and branch (alpha "
        "closest to 90 deg): Eq. 12 taken literally would favour alpha -> 180 deg, which Eq. 16 (alpha in 90 +- 60 deg) "
        "and Section 2.4 (shear plane at the largest angle to the branch) contradict.",
        "X5 = l x Z5 (Section 2.4); X5 and -X5 give the same shear plane, so theta5 is folded into 0..180 deg.",
        "Reachable = some posture within all joint limits (d1 <= d1max, d4 <= d4max hard) reaches the cut point with "
        "alpha in 30..150 deg; the posture-optimal IK finds one whenever one exists.",
        f"Minimax (Section 4) solved as: the smallest d1max + d4max keeping v within {o['reachability_loss_pct']} "
        "percentage points of v at the arm file's design bounds (1200 / 1000 mm); with 0 the design lands on the "
        "bounds. Designs for other tolerances are in details.",
        "The Fig. 6/7 text swaps which length is held fixed; the sweeps use d1max = 953.149 mm (Fig. 6) and "
        "d4max = 632.320 mm (Fig. 7), the paper's optimum.",
        "The paper quotes both 89.94 % (Fig. 8, Section 5.3) and 89.98 % (Fig. 6, Conclusions) for v at the optimum; "
        "both are shown beside our single value.",
    ] + ([
        f"CasADi posture NLP (issue 15) on "
        f"{'every cut point' if not section['casadi']['nlp_points'] else 'the first %d cut points' % section['casadi']['nlp_points']}"
        f" x all directions: tool x axis perpendicular to the branch as an equality (Section 2.4), "
        f"success = FK within {section['casadi']['tol_pos_mm']} mm of the cut point inside the limits; each direction "
        f"warm-started from the previous one at the same cut point plus one of {section['casadi']['n_cold_starts']} "
        f"seeded cold starts, {section['casadi']['sweeps']} sweeps; solver {section['casadi'].get('method', 'sqp')}.",
        f"CasADi minimax on {section['casadi']['minimax_forms']} seeded forms (5 variables per form), weights "
        f"{section['casadi']['minimax_weights']} on (d1max, d4max), the alpha band as |cos alpha| <= cos 30 deg; the "
        f"front on {section['casadi'].get('minimax_grid', 8)} d1max values, {section['casadi'].get('minimax_bisections', 10)} "
        f"bisections each, {section['casadi'].get('minimax_starts', 8)} seeded oracle starts.",
        f"Sensitivity readings (issue 13 item 5) on {section['sensitivity']['n_points']} cut points each, design grid "
        f"{section['sensitivity']['d1_step_mm']} / {section['sensitivity']['d4_step_mm']} mm; the paper's solver on "
        f"{section['sensitivity']['paper_solver_forms']} seeded forms per reading.",
    ] if "casadi" in section and "sensitivity" in section else [])


def _pct(x: float) -> float:
    return 100.0 * x


def headline(posture: Mapping[str, Any], opt: Mapping[str, Any], paper: Mapping[str, float]) -> list[Headline]:
    """Headline rows; notes computed from the numbers."""
    d1, d4 = (1e3 * x for x in opt["design_m"])
    vp = _pct(opt["v_paper_design"])
    gap = "task-space geometry assumed (no base position published); our arm reaches more forms"
    b = posture["baseline"]
    return [
        Headline("optimal d1max (slide travel)", "mm", paper["d1max_mm"], d1,
                 f"smallest d1max + d4max keeping v >= {_pct(opt['v_target']):.2f} %; literal minimax of the "
                 f"optimal postures gives {1e3 * opt['literal_minimax_m'][0]:.0f} mm (the search bound)"),
        Headline("optimal d4max (telescope extension)", "mm", paper["d4max_mm"], d4,
                 f"literal minimax gives {1e3 * opt['literal_minimax_m'][1]:.0f} mm"),
        Headline("reachability v at our design", "%", None, _pct(opt["v_design"]), ""),
        Headline("reachability v at the paper's design", "%", paper["v_pct"], vp,
                 f"{gap}; paper also quotes {paper['v_fig8_pct']} % (Fig. 8)"),
        Headline("Fig. 8 reachability at the paper's design", "%", paper["v_fig8_pct"],
                 _pct(posture["reachable_share"]), "posture IK per form with golden refinement (the map uses the grid)"),
        Headline("Fig. 6 plateau (d1max = 953.149 mm, d4max large)", "%", paper["v_pct"], _pct(opt["fig6_plateau"]),
                 f"reached at d4max = {1e3 * opt['fig6_first_max_d4_m']:.0f} mm (paper: 632.320 mm)"),
        Headline("Fig. 7 plateau (d4max = 632.320 mm, d1max 895-970 mm)", "%", paper["fig7_plateau_pct"],
                 _pct(opt["fig7_plateau"]),
                 "v is monotone in d1max (a larger feasible set); the paper's drop above 970 mm is not reproduced"
                 if opt["fig7_monotone"] else "v not monotone: check the map"),
        Headline("cumulative-count shortcut at the paper's design", "%", None, _pct(opt["v_cum_paper_design"]),
                 "required (d1, d4) of the optimal posture at the bounds: underestimates v, the optimal posture "
                 "often sits at a slide end while other admissible postures need less"),
        Headline("paper's solver vs ours: same reachable verdict", "%", None, _pct(b["reach_agreement"]),
                 f"{b['n_forms']} forms; ours never worse than the paper's by more than "
                 f"{max(b['paper_better_deg_max'], 0):.2g} deg, {b['speedup']:.0f}x faster per form"),
    ]


def _finite(x: Any) -> Any:
    """NaN and inf -> None (summary.json is strict JSON)."""
    if isinstance(x, Mapping):
        return {k: _finite(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_finite(v) for v in x]
    return None if isinstance(x, float) and not math.isfinite(x) else x


def _mm(x: float) -> float:
    return 1e3 * x


def casadi_headline(cas: Mapping[str, Any], opt: Mapping[str, Any], paper: Mapping[str, float]) -> list[Headline]:
    """Issue 15 rows: the posture NLP beside the closed form, the CasADi minimax designs."""
    a, m = cas["agreement"], cas["minimax"]
    d1, d4 = (_mm(x) for x in opt["design_m"])
    method = {"sqp": "batched SQP in generated C", "ipopt": "IPOPT"}[a.get("method", "ipopt")]
    rows = [
        Headline("CasADi posture NLP vs closed form: same reachable verdict", "%", None, _pct(a["same_verdict"]),
                 f"{method}, {a['n_forms']} forms at the paper's design; where both find a posture the NLP's line angle "
                 f"is at most {a['closed_form_better_deg_max']:.3g} deg worse "
                 f"({_pct(a['share_closed_form_better_0p1deg']):.2f} % of forms > 0.1 deg: local optima) and never better "
                 f"by more than {a['nlp_better_deg_max']:.1e} deg (the closed form is the global optimum to its grid); "
                 f"where the angles agree (beta < 89.9 deg) the joints agree within 1e-4 for "
                 f"{_pct(a['share_same_joints_1e-4']):.2f} % of forms (the others are distinct postures with the same "
                 f"angle, up to {max(a['joint_diff_max_isolated_optimum'], default=0):.2g} m or rad apart); "
                 f"required (issue 15): >= 99.5 %, "
                 f"{'met' if a['same_verdict'] >= 0.995 else 'NOT met'}"),
    ]
    sv = a.get("solvers")
    speed = f"{a['n_forms']} forms in {a['runtime_nlp_s']:.1f} s, {a['nlp_solves'] / a['n_forms']:.2f} starts per form"
    if sv:
        speed += (f"; timed in one process on the first {sv['n_forms']} forms, same driver and starts: IPOPT "
                  f"{sv['ipopt']['forms_per_s']:.0f} forms/s, SQP {sv['sqp']['forms_per_s']:.0f} forms/s "
                  f"({sv['speed_ratio_sqp_over_ipopt']:.0f}x IPOPT), closed form {sv['closed_form']['forms_per_s']:.0f} "
                  f"forms/s (SQP/closed form speed {sv['speed_ratio_sqp_over_closed_form']:.2f}); same verdict as the "
                  f"closed form there {_pct(sv['ipopt']['same_verdict']):.2f} % (IPOPT) / "
                  f"{_pct(sv['sqp']['same_verdict']):.2f} % (SQP)")
    rows.append(Headline(f"CasADi posture NLP speed ({method})", "forms/s", None, a["forms_per_s_nlp"], speed))
    rows.append(Headline("CasADi posture NLP: reachability at the paper's design", "%", paper["v_fig8_pct"],
                         _pct(a["reachable_nlp"]), f"closed form {_pct(a['reachable_closed_form']):.2f} %; same "
                         "task-space gap as the closed form (see the sensitivity rows)"))
    wsum = lambda x: _mm(sum(w * v for w, v in zip(m["weights"], x)))
    for key, what in (("search_bounds", "forms reached at the search bounds"),
                      ("paper_design", "forms reached at the paper's design")):
        k = m[key]
        c, e, fr = k["casadi_m"], k["closed_form_m"], k.get("front_m", k["casadi_m"])
        gap = 100 * (wsum(c) / wsum(e) - 1)
        for i, (name, pv) in enumerate((("d1max", paper["d1max_mm"]), ("d4max", paper["d4max_mm"]))):
            how = ("coupled epigraph NLP (min w.t, postures free, every form kept reachable; IPOPT), started from "
                   f"the all-reachable front found with the posture NLP as oracle ({_mm(fr[0]):.1f} / {_mm(fr[1]):.1f} mm)"
                   if k.get("coupled_taken", True) else
                   f"all-reachable front found with the posture NLP as oracle; the coupled epigraph NLP started there "
                   f"ended at {_mm(k['coupled_m'][0]):.1f} / {_mm(k['coupled_m'][1]):.1f} mm ({k['status']}), not taken")
            note = (f"{how}, {k['n_reached']} of {m['n_forms']} seeded forms ({k['status']}); "
                    f"closed-form brute force on the same forms {_mm(e[i]):.1f} mm (w.t {wsum(e):.1f} mm, the NLP "
                    f"{wsum(c):.1f}: {gap:+.2f} %, the brute force's {_mm(m.get('brute_force_d1_step_m', 1e-3)):g} mm slide grid)")
            if "local_from_optimal_postures_m" in k:
                lo_ = k["local_from_optimal_postures_m"]
                note += (f"; started from the posture-optimal postures instead IPOPT stops at {_mm(lo_[0]):.1f} / "
                         f"{_mm(lo_[1]):.1f} mm ({100 * (wsum(lo_) / wsum(e) - 1):+.1f} %): each form's admissible "
                         "slide positions form several intervals, and a local method keeps the interval it starts in")
            if key == "search_bounds":
                note += (f"; keeping every reachable form needs more than the paper's design; the map design "
                         f"{d1:.0f} / {d4:.0f} mm (all 210,000 forms) gives up {opt['loss_pct']} pp of v instead")
            else:
                note += "; at most the paper's design by construction: how much of its box the reached forms use"
            rows.append(Headline(f"CasADi minimax {name} ({what})", "mm", pv, _mm(c[i]), note))
    fx, fc = m["fixed_postures"]["casadi_m"], m["fixed_postures"]["closed_form_m"]
    rows.append(Headline("CasADi LP minimax, posture-optimal postures fixed: d1max", "mm", paper["d1max_mm"],
                         _mm(fx[0]), f"decoupled epigraph (smallest_limits, an LP) over the forms the NLP reaches at "
                         f"the search bounds, postures = the posture-optimal ones: the paper's procedure read "
                         f"literally; closed form {_mm(fc[0]):.1f} mm. It lands on the bound because the "
                         "squarest posture of many forms sits at a slide end, although other admissible postures "
                         f"need far less; the map design ({d1:.0f} / {d4:.0f} mm) lets each form use any admissible "
                         "posture, the paper's 953 / 632 mm lies below both under our task-space reading"))
    rows.append(Headline("CasADi LP minimax, posture-optimal postures fixed: d4max", "mm", paper["d4max_mm"],
                         _mm(fx[1]), f"closed form {_mm(fc[1]):.1f} mm; same reading as the d1max row"))
    return rows


def sensitivity_headline(rows: list[Mapping[str, Any]], paper: Mapping[str, float]) -> list[Headline]:
    """Issue 13 item 5 rows: the default reading, the nearest reading, the paper's solver."""
    default = next((r for r in rows if r["reading"] == "default"), rows[0])
    near = closest_reading(rows, paper["v_pct"], paper["d1max_mm"], paper["d4max_mm"])
    near_v = min(rows, key=lambda r: abs(_pct(r["v_paper_design"]) - paper["v_pct"]))
    within = [r["reading"] for r in rows if abs(_pct(r["v_paper_design"]) - paper["v_pct"]) <= 2.0]
    both = [r["reading"] for r in rows if r["reading"] in within and math.isfinite(r["design_d1max_m"])
            and abs(_mm(r["design_d1max_m"]) / paper["d1max_mm"] - 1) <= 0.1
            and abs(_mm(r["design_d4max_m"]) / paper["d4max_mm"] - 1) <= 0.1]
    verdict = (f"readings within 2 pp of {paper['v_pct']} %: {', '.join(within) or 'none'}; of these with both "
               f"lengths within 10 % of the paper's: {', '.join(both) or 'none'}")
    return [
        Headline("v at the paper's design, default reading (sensitivity grid)", "%", paper["v_pct"],
                 _pct(default["v_paper_design"]), f"{len(rows)} readings computed; {verdict}"),
        Headline("v at the paper's design, reading nearest in v", "%", paper["v_pct"],
                 _pct(near_v["v_paper_design"]),
                 f"reading {near_v['reading']} ({near_v['overrides']}); designed lengths {_mm(near_v['design_d1max_m']):.0f} / "
                 f"{_mm(near_v['design_d4max_m']):.0f} mm"),
        Headline("designed d1max, reading nearest the paper overall", "mm", paper["d1max_mm"],
                 _mm(near["design_d1max_m"]), f"reading {near['reading']} ({near['overrides']}); v at the paper's design "
                 f"{_pct(near['v_paper_design']):.2f} %; nearest = smallest |dv| [pp] + relative length errors [%]"),
        Headline("designed d4max, reading nearest the paper overall", "mm", paper["d4max_mm"],
                 _mm(near["design_d4max_m"]), f"reading {near['reading']}"),
        Headline("v at the paper's design with the paper's solver, default reading", "%", paper["v_pct"],
                 _pct(default["v_paper_solver_subsample"]),
                 f"penalty + golden + Powell on {default['n_subsample']} seeded forms (closed form on the same forms "
                 f"{_pct(default['v_closed_form_subsample']):.1f} %); its largest travel at the search bounds "
                 f"{_mm(default['paper_solver_minimax_d1_m']):.0f} / {_mm(default['paper_solver_minimax_d4_m']):.0f} mm"),
    ]


# Tolerances, stated before looking at our values (pipeline.core.summary.with_tolerances).
_LENGTH = ("5%", "the paper's plateaus (Figs. 6-7) fix the lengths only to within a few percent")
_REACH = (2.0, "2 pp: the sampling error of a share over 1000 seeded cut points x 210 directions is ~1 pp, "
               "and the paper resolves its plateaus to ~0.1-2 pp")
TOL_BASE = {"optimal d": _LENGTH, "reachability v at the paper": _REACH, "Fig. 8 reachability": _REACH,
            "Fig. 6 plateau": _REACH, "Fig. 7 plateau": _REACH}
TOL_CASADI = {"CasADi posture NLP: reachability": _REACH, "CasADi minimax": _LENGTH, "CasADi LP minimax": _LENGTH}
TOL_SENS = {"v at the paper's design": _REACH, "designed d": _LENGTH}
# Primary rows, most important first (pipeline.core.summary.with_primary).
PRIMARY_RULE = ("Primary: reachability v at the paper's design (Fig. 6 and Fig. 8), the designed lengths d1max and "
                "d4max, and the Fig. 6 / Fig. 7 plateaus. Not primary: the cumulative-count shortcut and the paper's "
                "solver on a subsample (method checks), the CasADi posture NLP and minimax (a second method for the "
                "same numbers), and the sensitivity readings of the unstated task space.")
PRIMARY = ("reachability v at the paper's design", "optimal d1max", "optimal d4max", "Fig. 8 reachability",
           "Fig. 6 plateau", "Fig. 7 plateau", "reachability v at our design")


def motion_rows(manifest: Mapping[str, Any] | None) -> list[Headline]:
    """The pruning motions' collision rows (motions/manifest.json of rule tomato_prune_motions): the
    share of the reachable cutting forms with a posture clearing their branch, and the smallest
    clearance along the motions as executed (planned segments' paths)."""
    col = (manifest or {}).get("scene", {}).get("collision")
    if not col or not col.get("use"):
        return []
    from pipeline.toolkit.planning import executed_clearance_row
    rows = [Headline("collision-free share of the reachable cutting forms (paper's design)", "%", None,
                     100.0 * col["collision_free_share"],
                     f"{col['collision_free_forms']} of {col['reachable_forms']} reachable forms have a cutting and "
                     "pre-approach posture whose bodies clear the form's branch capsule by its margin")]
    row = executed_clearance_row("smallest clearance along the pruning motions",
                                 [r for r in (col.get("planning") or {}).values() if r.get("use")], "the branches")
    rows += [row] if row else []
    return rows


def write_prune_summary(path: str, section: Mapping[str, Any], run_name: str, seed: int, runtime_s: float,
                        posture: Mapping[str, Any], opt: Mapping[str, Any], cas: Mapping[str, Any] | None = None,
                        sens: list[Mapping[str, Any]] | None = None,
                        motions: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """Write results/tomato_prune/summary.json (``motions``: the pruning motions' manifest, its
    collision rows: :func:`motion_rows`)."""
    paper = section["paper"]
    details = {"posture": {k: v for k, v in posture.items() if k != "baseline"},
               "baseline": {k: v for k, v in posture["baseline"].items() if not isinstance(v, list)},
               "optimisation": {k: v for k, v in opt.items() if not k.startswith("front")}}
    rows = with_tolerances(headline(posture, opt, paper), TOL_BASE)
    if cas is not None:
        rows += with_tolerances(casadi_headline(cas, opt, paper), TOL_CASADI)
        details["casadi"] = _finite(cas)
    if sens is not None:
        rows += with_tolerances(sensitivity_headline(sens, paper), TOL_SENS)
        details["sensitivity"] = _finite(list(sens))
    rows += motion_rows(motions)
    return write_summary(path, study=STUDY, config_name=run_name, seed=seed, runtime_s=runtime_s,
                         headline=with_primary(rows, PRIMARY), details=details, assumptions=assumptions(section),
                         method=METHOD, primary_rule=PRIMARY_RULE)
