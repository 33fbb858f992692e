"""Rule design_card: the card of one chosen design, its drawing, key-frame strip and 3-D view."""
import json
from pathlib import Path

import numpy as np
import pandas as pd

from casadi_models import load_arm
from pipeline.arms import designs as D
from pipeline.arms.urdf_check import chosen_design
from pipeline.core.logs import redirect_log

with redirect_log(snakemake.log[0]):
    spec, inp, out = snakemake.params.spec, snakemake.input, snakemake.output
    arm = load_arm(spec["arm"])
    data, summary, check = (json.loads(Path(f).read_text()) for f in (inp.design, inp.summary, inp.check))
    kind = spec["kind"]
    chosen = arm.design_vector(chosen_design(kind, data, arm))
    obstacles = []
    if kind == "codesign":
        card = D.card_codesign(spec["case"], arm, data, summary, check)
        t = pd.read_parquet(inp.targets)
        targets = t[["T03", "T13", "T23"]].to_numpy(float)
        from pipeline.toolkit.tasks import load_task

        task = load_task(spec["task"])
        Minv = np.linalg.inv(task.mount) if task.frame == "world" else np.eye(4)
        for v in task.keep_out:
            if v["kind"] == "box":
                c = np.array([[a, b, z, 1] for a in v["x"] for b in v["y"] for z in v["z"]])
                cb = (Minv @ c.T).T[:, :3]
                obstacles += D.box_edges(cb.min(axis=0), cb.max(axis=0))
    elif kind == "tomato_harvest":
        card = D.card_tomato_harvest(arm, data, summary, check)
        targets = pd.read_parquet(inp.targets)[["O_x", "O_y", "O_z"]].to_numpy(float)
    else:
        card = D.card_tomato_prune(arm, data, summary, check)
        targets = np.load(inp.targets)["points"]
    motion = D.read_motion(inp.simulated, arm.n)
    tr = next((r for r in check["trajectories"] if r["name"] == motion["name"]), {})
    events = tr.get("picks", [])
    # the FMU's motion is of the design the check simulated (tomato_prune: the paper's travels)
    motion_p = arm.design_vector(check["design"]) if check.get("design") else chosen
    k0 = int(np.argmin(np.abs(motion["t"] - events[0]["t_s"]))) if events else 0
    q0 = motion["q"][k0]
    title = f"{card['title']} ({arm.name})"
    D.plot_design(arm.name, chosen, arm.p0, q0, targets, title, out.drawing,
                  posture=f"posture at t = {motion['t'][k0]:.2f} s of FMU motion {motion['name']}")
    failed = not tr.get("passed", True)
    D.plot_keyframes(arm.name, motion_p, motion["t"], motion["q"], targets, [e["t_s"] for e in events],
                     f"{card['title']}: FMU motion {motion['name']}" + (" (FAILED)" if failed else ""),
                     out.keyframes, failed=failed)
    view = D.viewer_data(arm.name, motion_p, motion["t"], motion["q"], targets, ghost=arm.p0,
                         obstacles=obstacles, events=events)
    view["colour"] = D.FAIL if failed else D.CHOSEN
    cap = (f"Arm {arm.name}, {card['fmu']['motion_design']}; FMU motion {motion['name']} "
           f"({motion['t'][-1]:.2f} s, {'FAILED: ' + card['fmu']['reason'] if failed else 'passed the FMU check'}); "
           f"{len(targets)} targets, base frame [m].")
    Path(out.view).write_text(D.viewer_html(view, title, cap))
    card.update({"motion": {"name": motion["name"], "duration_s": float(motion["t"][-1]), "passed": not failed},
                 "files": {"drawing": out.drawing, "keyframes": out.keyframes, "view": out.view}})
    Path(out.card).write_text(json.dumps(card, indent=2, allow_nan=False) + "\n")
    print(f"{card['title']}: {len(targets)} targets, motion {motion['name']}, FMU {card['fmu']}")
