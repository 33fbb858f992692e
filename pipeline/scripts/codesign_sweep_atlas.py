"""Rule codesign_sweep_atlas: the atlas of one design sweep from its cases' summaries and fronts."""
import pandas as pd

from pipeline.codesign.atlas import write_atlas
from pipeline.core.io import read_json
from pipeline.core.logs import redirect_log

with redirect_log(snakemake.log[0]):
    spec, i = snakemake.params.spec, snakemake.input
    names = [c["name"] for c in spec["cases"]]
    summaries = {n: read_json(f) for n, f in zip(names, i.summaries)}
    fronts = {n: pd.read_csv(f) for n, f in zip(names, i.fronts)}
    result = write_atlas(spec, summaries, fronts, snakemake.output)
    print(f"sweep {spec['name']}: {result['n_cases']} cases, failing a check: {result['failing_cases'] or 'none'}")
