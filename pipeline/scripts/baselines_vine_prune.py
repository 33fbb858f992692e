"""Rule baselines_vine_prune: prubot7 and commercial 7R arms on the vine cut-points."""
from pathlib import Path

from pipeline.core.io import write_json
from pipeline.baselines.figures import plot_vine
from pipeline.baselines.study import vine_study
from pipeline.core.logs import redirect_log

with redirect_log(snakemake.log[0]):
    p, out = snakemake.params, snakemake.output
    result, _ = vine_study(p.section, p.study, p.seed, snakemake.input.cut_points, Path(out.arms[0]).parent)
    write_json(result, out.result)
    plot_vine(result, out.figure)
