"""Rule report_overview: the verdict overview of every summary.json (HTML page and fragment)."""
from pathlib import Path

from pipeline.core.logs import redirect_log
from pipeline.reporting.overview import overview, render_html, table_html, alerts_html
from pipeline.reporting.pdf import load_summaries

with redirect_log(snakemake.log[0]):
    cfg = snakemake.config
    view = overview(load_summaries(snakemake.params.results, only=snakemake.input.summaries), cfg["report"]["study_order"])
    Path(snakemake.output.page).write_text(render_html(view, cfg["report"]["title"], cfg["run_name"]))
    # The fragment goes into the HTML report's front page (pipeline/reporting/workflow.rst).
    Path(snakemake.output.fragment).write_text(
        "<style>.overview .agrees{color:#006d2c}.overview .differs{color:#b30000}"
        ".overview .no-tolerance{color:#b35900}.overview .beyond{color:#555}"
        ".overview td.num{text-align:right;white-space:nowrap}</style>\n"
        + table_html(view, links=False) + "\n" + alerts_html(view) + "\n")
    print(f"{len(view['rows'])} headline rows of {len(view['studies'])} studies: {view['counts']}")
