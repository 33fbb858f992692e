"""Rule speed_record: every computing rate the run measured, beside its baseline (pipeline/reporting/speed.py)."""
from pipeline.core.logs import redirect_log
from pipeline.reporting.pdf import load_summaries
from pipeline.reporting.speed import plot, speed_record, write

with redirect_log(snakemake.log[0]):
    summaries = load_summaries(snakemake.params.results, only=snakemake.input.summaries)
    rows = speed_record(summaries)
    write(rows, snakemake.output.table, snakemake.output.record)
    plot(rows, snakemake.output.figure)
    print(f"{len(rows)} measured rates of {len({r['study'] for r in rows})} studies")
