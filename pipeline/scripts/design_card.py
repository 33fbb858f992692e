"""Rule design_card: the card of one chosen design, its drawing, key-frame strip and 3-D view."""
from pipeline.arms.designs import build_card
from pipeline.core.logs import redirect_log

with redirect_log(snakemake.log[0]):
    build_card(snakemake.params.spec, snakemake.input, snakemake.output)
