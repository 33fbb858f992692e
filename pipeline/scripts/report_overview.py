"""Rule report_overview: the verdict overview of every summary.json (HTML page and fragment)."""
from pathlib import Path

from pipeline.core.logs import redirect_log
from pipeline.reporting.cards import CSS as CARD_CSS, load_cards, render_html as cards_html
from pipeline.reporting.executive import CSS as EXEC_CSS, FRONT_PAGE_CSS, render_assumptions_html, render_notes_html, executive, grouped_rows, render_grouped_html
from pipeline.reporting.executive import render_html as executive_html
from pipeline.reporting.overview import overview, render_html, alerts_html
from pipeline.reporting.pdf import load_paper_notes, load_summaries

# The front page of Snakemake's report centres its content vertically in a box of the
# window's height: a page taller than the window loses its top (it cannot be scrolled to).
# Top-aligned and scrollable instead; wide tables scroll inside their column.
FRONT_CSS = FRONT_PAGE_CSS

with redirect_log(snakemake.log[0]):
    cfg = snakemake.config
    summaries = load_summaries(snakemake.params.results, only=snakemake.input.summaries)
    order = cfg["report"]["study_order"]
    view = overview(summaries, order)
    Path(snakemake.output.page).write_text(render_html(view, cfg["report"]["title"], cfg["run_name"]))
    # The fragment goes into the HTML report's front page (pipeline/reporting/workflow.rst):
    # the executive summary first, then every row grouped by study.
    ex = executive(summaries, order)
    cards = load_cards(snakemake.params.results, snakemake.params.designs)
    notes = load_paper_notes(snakemake.input.paper_notes)["notes"]
    shown = {k.split("/")[0] for k in summaries}
    Path(snakemake.output.fragment).write_text(
        f"<style>{EXEC_CSS}{CARD_CSS}{FRONT_CSS}</style>\n<h2 id='executive'>Executive summary</h2>\n"
        + executive_html(ex) + "\n" + alerts_html(view)
        + ("\n<h2 id='designs'>Designed arms</h2>\n" + cards_html(cards, Path.cwd()) if cards else "")
        + "\n<h2>Every headline row, by study</h2>\n" + render_grouped_html(grouped_rows(summaries, order))
        + "\n<h2 id='inconsistencies'>Paper inconsistencies and how we handled them</h2>\n"
        + render_notes_html(n for n in notes if n["study"] in shown)
        + "\n<h2 id='assumptions'>Assumptions stated by the studies</h2>\n" + render_assumptions_html(summaries, order)
        + "\n")
    print(f"{len(view['rows'])} headline rows of {len(view['studies'])} studies: {view['counts']}; "
          f"{ex['n_primary']} primary: {ex['counts']}")
