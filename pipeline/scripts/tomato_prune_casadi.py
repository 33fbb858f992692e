"""Rule tomato_prune_casadi: the posture NLP from the arm file on every form against the closed
form, and the minimax as CasADi problems (issue 15); one figure."""
import json
from pathlib import Path

import numpy as np

from pipeline.core.io import read_json, write_json
from pipeline.core.logs import redirect_log
from pipeline.tomato_prune.figures import plot_casadi
from pipeline.tomato_prune.study import casadi_study, posture_result

with redirect_log(snakemake.log[0]):
    section, out = snakemake.params.section, snakemake.output
    with np.load(snakemake.input.task) as z:
        task = dict(z)
    with np.load(snakemake.input.posture) as z:      # the posture rule's closed form on every form
        closed_form = posture_result(dict(z), section)
    result, arrays = casadi_study(section, task, snakemake.params.seed, closed_form)
    write_json(result, out.result)
    np.savez_compressed(out.arrays, **arrays)
    opt = read_json(snakemake.input.optimise)
    plot_casadi(arrays, result, opt, section["paper"], out.figure)
