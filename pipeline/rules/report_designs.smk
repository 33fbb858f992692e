# Designed-arm cards: every chosen design (each codesign case, the tomato_harvest and
# tomato_prune optima) drawn over the arm file's design among its targets, its FMU-co-simulated
# motion as a key-frame strip (PDF) and as an interactive 3-D view (HTML report). Included
# after fmu_check.smk (rule files in name order): the cards need its FMU studies.

from pipeline.workflow.designs import design_cards

# FMU_PARTS (common.smk, set by fmu_check.smk): the FMU studies whose servo check runs
DESIGN_CARDS = design_cards(config, STUDIES, RESULTS, FMU_PARTS["servo"] if FMU_PARTS else [])
DESIGN_DIR = f"{RESULTS}/designs/{{design}}"
FIGURE_VALUES["design"] = list(DESIGN_CARDS)  # the reports show this run's cards only


# no card, no rule: its figures are registered only when there is a design to draw
if DESIGN_CARDS:

    rule design_card:
        input:
            design=lambda w: DESIGN_CARDS[w.design]["design"],
            targets=lambda w: DESIGN_CARDS[w.design]["targets"],
            summary=lambda w: DESIGN_CARDS[w.design]["summary"],
            check=lambda w: DESIGN_CARDS[w.design]["check"],
            simulated=lambda w: DESIGN_CARDS[w.design]["simulated"],
        output:
            card=f"{DESIGN_DIR}/card.json",
            drawing=figure(
                f"{DESIGN_DIR}/drawing.png",
                "design_drawing.rst",
                category="designed arms",
                subcategory="drawings",
                design="{design}",
            ),
            keyframes=figure(
                f"{DESIGN_DIR}/keyframes.png",
                "design_keyframes.rst",
                category="designed arms",
                subcategory="motions",
                design="{design}",
            ),
            view=figure(
                f"{DESIGN_DIR}/view3d.html",
                "design_view3d.rst",
                category="designed arms",
                subcategory="3-D views",
                design="{design}",
            ),
        params:
            spec=lambda w: DESIGN_CARDS[w.design],
        wildcard_constraints:
            design="|".join(DESIGN_CARDS) or "^$",
        log:
            f"{RESULTS}/logs/design_card/{{design}}.log",
        benchmark:
            f"{RESULTS}/benchmarks/design_card/{{design}}.tsv"
        conda:
            ENV
        script:
            "../scripts/design_card.py"


TARGETS += expand(f"{RESULTS}/designs/{{design}}/card.json", design=list(DESIGN_CARDS))
