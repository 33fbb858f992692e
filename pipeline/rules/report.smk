# The PDF report: every summary.json and registered figure on printable pages.
# (The HTML report is Snakemake's own: snakemake --report results/report/report.html.)

PDF_REPORT = f"{RESULTS}/report/report.pdf"


# Jobs of a few seconds run in the main Snakemake process, not as cluster jobs
# (profiles/: cluster resources; Snakemake has no profile key for this).
localrules:
    report_pdf, report_overview, speed_record,


rule report_overview:
    input:
        summaries=lambda wildcards: run_summaries(),
        # the designed-arm cards (pipeline/rules/report_designs.smk, included after this file)
        cards=lambda wildcards: expand(f"{RESULTS}/designs/{{design}}/{{f}}", design=list(DESIGN_CARDS),
                                       f=["card.json", "drawing.png", "keyframes.png"]),
        paper_notes=config["report"]["paper_notes"],
    output:
        page=f"{RESULTS}/report/overview.html",
        fragment=f"{RESULTS}/report/overview_table.html",
    params:
        results=lambda wildcards, output: str(Path(output.page).parents[1]),
        designs=lambda wildcards: list(DESIGN_CARDS),
    log:
        f"{RESULTS}/logs/report_pdf/report_overview.log",
    benchmark:
        f"{RESULTS}/benchmarks/report_pdf/report_overview.tsv"
    conda:
        ENV
    script:
        "../scripts/report_overview.py"


rule report_pdf:
    input:
        # Every other final output: evaluated when the DAG is built, after all rule files.
        targets=lambda wildcards: [t for t in TARGETS if t != PDF_REPORT],
        overview=rules.report_overview.output.page,
        paper_notes=config["report"]["paper_notes"],
        workflow_rst="pipeline/reporting/workflow.rst",
        template="pipeline/reporting/templates/report.html.j2",
        css="pipeline/reporting/templates/report.css",
    output:
        pdf=PDF_REPORT,
        html=f"{RESULTS}/report/report_pdf.html",
        manifest=f"{RESULTS}/report/figures.json",
    params:
        # the figures and summaries of what this run builds (config `studies`), not every file on disk
        figures=lambda wildcards: RUN_FIGURES,
        summaries=lambda wildcards: run_summaries(),
        results=lambda wildcards, output: str(Path(output.pdf).parents[1]),
    log:
        f"{RESULTS}/logs/report_pdf/report_pdf.log",
    benchmark:
        f"{RESULTS}/benchmarks/report_pdf/report_pdf.tsv"
    conda:
        ENV
    script:
        "../scripts/report_pdf.py"


TARGETS += [PDF_REPORT]  # (overview.html is its input)


# The speed record (pipeline/reporting/speed.py) of a run with a study that measures rates.
SPEED_STUDIES = {"ik", "tomato_prune", "vine_prune", "tomato_harvest", "codesign"}
if STUDIES & SPEED_STUDIES:

    rule speed_record:
        input:
            summaries=lambda wildcards: run_summaries(),
        output:
            table=figure(
                f"{RESULTS}/speed/speed.csv",
                "speed_record.rst",
                category="speed",
                subcategory="measured rates",
                figure="speed record",
            ),
            figure=figure(
                f"{RESULTS}/speed/speed.png",
                "speed_record_figure.rst",
                category="speed",
                subcategory="measured rates",
                figure="speed ratios",
            ),
            record=f"{RESULTS}/speed/speed.json",
        params:
            results=lambda wildcards, output: str(Path(output.record).parents[1]),
        log:
            f"{RESULTS}/logs/report_pdf/speed_record.log",
        benchmark:
            f"{RESULTS}/benchmarks/report_pdf/speed_record.tsv"
        conda:
            ENV
        script:
            "../scripts/speed_record.py"


    TARGETS += [f"{RESULTS}/speed/speed.csv"]
