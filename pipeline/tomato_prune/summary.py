"""``results/tomato_prune/summary.json``: the headline numbers beside the paper's."""
from __future__ import annotations

from typing import Any, Mapping

from pipeline.summary import Headline, write_summary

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
    "penalty + golden section + Powell solver runs on a seeded subsample as a baseline."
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
    ]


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


def write_prune_summary(path: str, section: Mapping[str, Any], run_name: str, seed: int, runtime_s: float,
                        posture: Mapping[str, Any], opt: Mapping[str, Any]) -> dict[str, Any]:
    """Write results/tomato_prune/summary.json."""
    paper = section["paper"]
    details = {"posture": {k: v for k, v in posture.items() if k != "baseline"},
               "baseline": {k: v for k, v in posture["baseline"].items() if not isinstance(v, list)},
               "optimisation": {k: v for k, v in opt.items() if not k.startswith("front")}}
    return write_summary(path, study=STUDY, config_name=run_name, seed=seed, runtime_s=runtime_s,
                         headline=headline(posture, opt, paper), details=details,
                         assumptions=assumptions(section), method=METHOD)
