"""Rule apple_trajectories: orchard scene, picking plans, quintic tables and manifest."""
from casadi_models import build_kinematics
from pipeline.apple_pick.checks import tool_motion
from pipeline.apple_pick.figures import plot_segment, plot_sequence
from pipeline.apple_pick.study import trajectory_study
from pipeline.core.logs import redirect_log
from pipeline.toolkit.motion import write_manifest

with redirect_log(snakemake.log[0]):
    out = snakemake.output
    manifest, tables, scene = trajectory_study(snakemake.params.section, snakemake.params.seed)
    write_manifest(out.manifest, manifest, tables)
    entries = {e["name"]: e for e in manifest["trajectories"]}
    kin = build_kinematics(manifest["arm"])
    plot_segment(tables["segment"], entries["segment"], out.segment_fig)
    for name, fig, title in (("two_apple", out.two_apple_fig, "Fig. 9: two-apple picking sequence"),
                             ("orchard", out.orchard_fig, "N-apple sequence in the sampled orchard")):
        P, _ = tool_motion(tables[name], kin, scene.orchard.base_offset)
        labels = None if name == "two_apple" else ("H0",) + tuple(e["label"] for e in entries[name]["events"])
        plot_sequence(tables[name], entries[name], scene, kin, P, scene.apples[name], fig, title, labels)
