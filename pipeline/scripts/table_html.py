"""Rule table_html_<n>: one registered CSV/TSV table as an HTML page for the HTML report."""
from pipeline.core.logs import redirect_log
from pipeline.reporting.tables import write_table_html

with redirect_log(snakemake.log[0]):
    write_table_html(snakemake.input.table, snakemake.output.html, snakemake.params.digits)
