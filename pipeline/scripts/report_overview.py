"""Rule report_overview: the verdict overview of every summary.json (HTML page and fragment)."""
from pathlib import Path

from pipeline.core.logs import redirect_log
from pipeline.reporting.executive import CSS as EXEC_CSS, executive, grouped_rows, render_grouped_html
from pipeline.reporting.executive import render_html as executive_html
from pipeline.reporting.overview import overview, render_html, alerts_html
from pipeline.reporting.pdf import load_summaries

with redirect_log(snakemake.log[0]):
    cfg = snakemake.config
    summaries = load_summaries(snakemake.params.results, only=snakemake.input.summaries)
    order = cfg["report"]["study_order"]
    view = overview(summaries, order)
    Path(snakemake.output.page).write_text(render_html(view, cfg["report"]["title"], cfg["run_name"]))
    # The fragment goes into the HTML report's front page (pipeline/reporting/workflow.rst):
    # the executive summary first, then every row grouped by study.
    ex = executive(summaries, order)
    Path(snakemake.output.fragment).write_text(
        f"<style>{EXEC_CSS}</style>\n<h2 id='executive'>Executive summary</h2>\n" + executive_html(ex)
        + "\n<h2>Every headline row, by study</h2>\n" + render_grouped_html(grouped_rows(summaries, order))
        + "\n" + alerts_html(view) + "\n")
    print(f"{len(view['rows'])} headline rows of {len(view['studies'])} studies: {view['counts']}; "
          f"{ex['n_primary']} primary: {ex['counts']}")
