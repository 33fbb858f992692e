"""Rule vine_motions: Test 1's OMPL paths as quintic motions with limit-keeping timing, and the FMU manifest."""
import json
from pathlib import Path

from pipeline.core.logs import redirect_log
from pipeline.toolkit.motion import write_manifest
from pipeline.vine_prune.motions import motions_study
from pipeline.core.io import read_json

with redirect_log(snakemake.log[0]):
    i = snakemake.input
    planning = read_json(i.planning)
    paths = read_json(i.paths)
    manifest, tables = motions_study(snakemake.params.section, snakemake.params.seed, planning, paths)
    write_manifest(snakemake.output.manifest, manifest, tables)
