# Registered CSV/TSV tables as HTML pages for Snakemake's report (where a CSV would only
# download). Included last by the Snakefile, after every rule file has registered its
# figures; one rule per table, named table_html_<n>.

from pipeline.workflow.selection import run_figures

# The registered figures this run produces (config `studies`; pipeline/workflow/selection.py): the
# reports show these, and a table's HTML page is a target only when its table is one of them.
RUN_FIGURES = run_figures(FIGURES, RESULTS, STUDIES, FMU_PARTS, FIGURE_VALUES)
_RUN_TABLES = {f["path"] for f in RUN_FIGURES if f.get("html")}

_TABLES = [f for f in FIGURES if f.get("html")]

for _n, _fig in enumerate(_TABLES):

    rule:
        name:
            f"table_html_{_n}"
        input:
            table=_fig["path"],
        output:
            html=report(_fig["html"], caption=_fig["caption"].replace("pipeline/", "../", 1),
                        category=_fig["category"], subcategory=_fig["subcategory"],
                        labels=_fig["labels"] or None),
        params:
            digits=config["report"]["significant_digits"],
        log:
            f"{RESULTS}/logs/report_pdf/table_html_{_n}.log",
        conda:
            ENV
        script:
            "../scripts/table_html.py"

    if _fig["path"] in _RUN_TABLES:
        TARGETS.append(_fig["html"])


# Seconds each: run in the main Snakemake process, not as cluster jobs.
workflow.localrules(*(f"table_html_{_n}" for _n in range(len(_TABLES))))
