"""Rule report_pdf: the PDF report from every summary.json and registered figure."""
from pathlib import Path

from pipeline.core.logs import redirect_log
from pipeline.reporting.pdf import build_report

with redirect_log(snakemake.log[0]):
    build_report(
        config=snakemake.config, figures=snakemake.params.figures, root=Path.cwd(),
        results=snakemake.params.results, paper_notes=snakemake.input.paper_notes,
        pdf=snakemake.output.pdf, html=snakemake.output.html, manifest=snakemake.output.manifest,
        workflow_rst=snakemake.input.workflow_rst, summaries=snakemake.params.summaries,
    )
