"""Rule apple_checks: continuity, joint ranges, limits and keep-out on every trajectory."""
import json
from pathlib import Path

import pandas as pd

from pipeline.apple_pick.checks import Violation
from pipeline.apple_pick.figures import plot_checks
from pipeline.apple_pick.study import checks_study
from pipeline.core.io import read_json, write_json
from pipeline.core.logs import redirect_log
from pipeline.toolkit.trajectory import read_trajectory

with redirect_log(snakemake.log[0]):
    manifest = read_json(snakemake.input.manifest)
    folder = Path(snakemake.input.manifest).parent
    tables = {e["name"]: read_trajectory(folder / e["file"]) for e in manifest["trajectories"]}
    result, violations, motion = checks_study(snakemake.params.section, manifest, tables)
    write_json(result, snakemake.output.result)
    pd.DataFrame([v.as_dict() for v in violations], columns=list(Violation.__dataclass_fields__)).to_csv(
        snakemake.output.violations, index=False)
    plot_checks(result["trajectories"], result["limits"], motion, snakemake.output.checks_fig)
