# Design sweeps (config codesign.sweeps): the pre-check (pipeline/workflow/sweeps.py) has expanded
# each sweep into ordinary cases of codesign.cases, run by the rules of codesign.smk like any
# hand-written case; here, per sweep, the atlas that compares its cases.

from pipeline.workflow.sweeps import sweep_specs

SWEEPS = sweep_specs(config)
SW_DIR = f"{RESULTS}/codesign/sweeps/{{sweep}}"
FIGURE_VALUES["sweep"] = list(SWEEPS)


# The two tables, registered per sweep (a table's HTML page, pipeline/rules/tables.smk, is one
# rule per file, without wildcards).
for _sweep in SWEEPS:
    for _file, _caption, _what in (("atlas.csv", "codesign_sweep_table.rst", "cases side by side"),
                                   ("trade_offs.csv", "codesign_sweep_trade_offs.rst", "trade-off per axis")):
        figure(f"{RESULTS}/codesign/sweeps/{_sweep}/{_file}", _caption, category=f"codesign/sweeps/{_sweep}",
               subcategory="atlas", sweep=_sweep, figure=_what)


localrules:
    codesign_sweep_atlas,


rule codesign_sweep_atlas:
    input:
        summaries=lambda w: [f"{RESULTS}/codesign/{c['name']}/summary.json" for c in SWEEPS[w.sweep]["cases"]],
        fronts=lambda w: [f"{RESULTS}/codesign/{c['name']}/pareto_front.csv" for c in SWEEPS[w.sweep]["cases"]],
    output:
        json=f"{SW_DIR}/atlas.json",
        table=f"{SW_DIR}/atlas.csv",
        trade_offs=f"{SW_DIR}/trade_offs.csv",
        vs_axes=figure(
            f"{SW_DIR}/vs_axes.png",
            "codesign_sweep_vs_axes.rst",
            category="codesign/sweeps/{sweep}",
            subcategory="atlas",
            sweep="{sweep}",
            figure="chosen design vs each axis",
        ),
        fronts=figure(
            f"{SW_DIR}/fronts.png",
            "codesign_sweep_fronts.rst",
            category="codesign/sweeps/{sweep}",
            subcategory="atlas",
            sweep="{sweep}",
            figure="fronts overlaid",
        ),
    params:
        spec=lambda w: SWEEPS[w.sweep],
    wildcard_constraints:
        sweep="|".join(SWEEPS) or "^$",
    log:
        f"{RESULTS}/logs/codesign/sweeps/{{sweep}}_atlas.log",
    benchmark:
        f"{RESULTS}/benchmarks/codesign/sweeps/{{sweep}}_atlas.tsv"
    conda:
        ENV
    script:
        "../scripts/codesign_sweep_atlas.py"


if "codesign" in STUDIES:
    TARGETS += expand(f"{RESULTS}/codesign/sweeps/{{sweep}}/atlas.json", sweep=list(SWEEPS))
