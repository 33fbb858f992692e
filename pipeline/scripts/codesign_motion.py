"""Rule codesign_motion: quintic motions of the chosen design through seeded reached targets, and their FMU manifest."""
import json
from pathlib import Path

import pandas as pd

from pipeline.core.io import read_json, write_json
from pipeline.codesign.figures import plot_case_clearance, plot_motion
from pipeline.codesign.settings import case as case_settings
from pipeline.codesign.study import motion_study, read_targets
from pipeline.core.logs import redirect_log
from pipeline.toolkit.motion import write_manifest
from pipeline.toolkit.trajectory import write_trajectory

with redirect_log(snakemake.log[0]):
    out, p = snakemake.output, snakemake.params
    case = case_settings(p.case, 0)
    st = read_targets(pd.read_parquet(snakemake.input.targets), case)
    manifest, tables, result = motion_study(case, p.seed, st, read_json(snakemake.input.optimum),
                                            p.limits)
    write_manifest(out.manifest, manifest, tables)  # trajectories/<case>.csv beside it
    if not manifest["trajectories"]:  # nothing reached: an empty-but-valid manifest and a header-only table
        write_trajectory(tables[case.name], out.trajectory)
    write_json(result, out.result)
    plot_motion(tables[case.name], result, None, out.motion_fig)
    plot_case_clearance(case, st, tables[case.name], manifest, out.clearance_fig)
