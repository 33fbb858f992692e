"""Rule baselines_apple_pick: apple6 and commercial 6R arms on the orchard apples."""
from pathlib import Path

from pipeline.core.io import write_json
from pipeline.baselines.figures import plot_apple
from pipeline.baselines.study import apple_study
from pipeline.core.logs import redirect_log

with redirect_log(snakemake.log[0]):
    p, out = snakemake.params, snakemake.output
    result, data = apple_study(p.section, p.study, p.seed, Path(out.arms[0]).parent)
    write_json(result, out.result)
    plot_apple(result, data, out.figure)
