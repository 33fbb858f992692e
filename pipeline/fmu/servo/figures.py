"""Figures of the FMU check: reference vs simulated joints, tool paths, reference-result match."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.ticker import NullFormatter

from casadi_models import build_kinematics, load_arm
from pipeline.fmu.servo.model import joint_unit
from pipeline.fmu.simulate import SimResult
from pipeline.core.plotting import FAIL, STUDY_COLOURS, plt, save, set_equal_3d
from pipeline.toolkit.trajectory import joint_arrays, read_trajectory


def _nothing(check: dict, out: str | Path) -> bool:
    """An empty manifest (a codesign case that reaches nothing): a figure saying so, True."""
    if check["trajectories"]:
        return False
    fig, ax = plt.subplots(figsize=(6, 2.5))
    ax.text(0.5, 0.5, f"{check['study']}: no trajectory to co-simulate", ha="center", va="center",
            transform=ax.transAxes)
    ax.set_axis_off()
    save(fig, out)
    return True


def plot_joints(check: dict, sims: dict[str, SimResult], out: str | Path) -> None:
    """One row per trajectory: reference (dashed) and simulated (solid) joints, and the tracking error."""
    if _nothing(check, out):
        return
    arm = load_arm(check["arm"])
    rows = check["trajectories"]
    # drawn at the printed width (170 mm), each row tall enough for its title, tick labels and
    # x label; constrained layout keeps titles, labels and the suptitle apart
    fig, axes = plt.subplots(len(rows), 2, figsize=(6.7, min(1.9 * len(rows) + 0.9, 7.4)), squeeze=False,
                             layout="constrained")
    cmap = plt.get_cmap("tab10")
    unit = {"R": "rad", "P": "m"}.get(arm.joint_types[0], "") if len(set(arm.joint_types)) == 1 else "rad or m"
    for (ax, ax_e), r in zip(axes, rows):
        t, q, _, _ = joint_arrays(read_trajectory(Path(check["manifest"]).parent / r["file"]))
        sim = sims[r["name"]]
        for i in range(arm.n):
            ax.plot(t, q[:, i], "--", color=cmap(i), lw=1)
            if sim.ok:
                ax.plot(sim.t, sim.q[:, i], "-", color=cmap(i), lw=1, label=f"q{i + 1} [{joint_unit(arm, i)}]")
                err = np.abs(sim.q[:, i] - np.interp(sim.t, t, q[:, i]))
                ax_e.semilogy(sim.t, np.maximum(err, 1e-12), color=cmap(i), lw=1, label=f"joint {i + 1}")
        why = str((r.get("reasons") or [r.get("reason") or ""])[0])
        verdict = "PASS" if r["passed"] else f"FAIL ({why if len(why) <= 40 else why[:39].rstrip(' ,([') + '…'})"
        # the study is in the suptitle; a long case name or reason goes on a second line
        title = f"{r['name']}: {verdict}" if len(r["name"]) + len(verdict) <= 40 else f"{r['name']}:\n{verdict}"
        ax.set_title(title, color="k" if r["passed"] else FAIL, fontsize=8)
        ax.set_xlabel("t [s]"); ax.set_ylabel(f"joint position [{unit}]")
        ax_e.set_title("tracking error |q - q_ref|" if sim.ok else f"FMU error: {r['reason'][:40]}", fontsize=8)
        ax_e.set_xlabel("t [s]"); ax_e.set_ylabel(f"error [{unit}]")
        if sim.ok:  # decades only: the floor of the plotted error is 1e-12
            ax_e.set_ylim(bottom=1e-13)
            ax_e.yaxis.set_minor_formatter(NullFormatter())
        for ev in r.get("picks", []):
            for a in (ax, ax_e):
                a.axvline(ev["t_s"], color="0.5", lw=0.6, ls=":")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    if handles:  # one legend for the figure, below the rows (the joints' colours are the same in every row)
        fig.legend(handles, labels, loc="outside lower center", ncol=min(len(labels), 7), fontsize=7)
    fig.suptitle(f"{check['study']}: reference (dashed) vs FMU (solid), arm {arm.name}, "
                 f"step {check['communication_step_s']} s", fontsize=9)
    save(fig, out)


def plot_tool_paths(check: dict, sims: dict[str, SimResult], out: str | Path) -> None:
    """3-D tool paths of every trajectory: planned (FK of the reference) and simulated, pick points marked."""
    if _nothing(check, out):
        return
    arm = load_arm(check["arm"])
    kin = build_kinematics(arm)
    p = arm.design_vector(check["design"])
    fig = plt.figure(figsize=(6.7, 6.0), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    # passed trajectories in blues and greys; a failed one in the failure colour, its largest
    # tool error marked (planned and simulated points joined, with the error written beside)
    ok_colours = ["#0072b2", "#56b4e9", "#009e73", "#444444", "#7b3294", "#999999", "#cc79a7", "#8c510a"]
    pts, n_ok = [], 0
    for k, r in enumerate(check["trajectories"]):
        t, q, _, _ = joint_arrays(read_trajectory(Path(check["manifest"]).parent / r["file"]))
        good = np.all(np.isfinite(q), axis=1)
        P = kin.positions(q[good], p)
        colour = FAIL if not r["passed"] else ok_colours[n_ok % len(ok_colours)]
        n_ok += bool(r["passed"])
        tag = "" if r["passed"] else " FAILED"
        ax.plot(P[:, 0], P[:, 1], P[:, 2], "--", color=colour, lw=1, label=f"{r['name']} planned{tag}")
        pts.append(P)
        sim = sims[r["name"]]
        if sim.ok:
            S = sim.pose[:, :3]
            ax.plot(S[:, 0], S[:, 1], S[:, 2], "-", color=colour, lw=2.0 if not r["passed"] else 1.5,
                    label=f"{r['name']} FMU{tag}")
            pts.append(S)
            if not r["passed"]:
                ref = kin.positions(np.column_stack([np.interp(sim.t, t[good], q[good][:, i]) for i in range(arm.n)]), p)
                i = int(np.argmax(np.linalg.norm(S - ref, axis=1)))
                ax.plot(*np.column_stack([ref[i], S[i]]), color=FAIL, lw=2.5)
                ax.scatter(*S[i], color=FAIL, marker="X", s=70, zorder=5,
                           label=f"largest error {np.linalg.norm(S[i] - ref[i]):.3g} m")
        for ev in r.get("picks", []):
            qe = np.array([[np.interp(ev["t_s"], t, q[:, i]) for i in range(arm.n)]])
            pe = kin.positions(qe, p)[0]
            ax.scatter(*pe, color=colour, marker="o", s=20)
    if pts:
        set_equal_3d(ax, np.vstack(pts))
    ax.set_xlabel("x [m]"); ax.set_ylabel("y [m]"); ax.set_zlabel("z [m]")
    n_fail = sum(not r["passed"] for r in check["trajectories"])
    ax.set_title(f"Tool paths, {check['study']}\n({arm.name}); dots: pick points"
                 + (f"; {n_fail} FAILED" if n_fail else ""), color="k" if not n_fail else FAIL)
    fig.legend(fontsize=7, loc="outside lower center", ncol=2)  # below the view: clear of the axes' labels
    save(fig, out)


def plot_reference(ref: pd.DataFrame, sim: pd.DataFrame, out: str | Path) -> None:
    """Stored scipy reference vs FMU on the reference case: joints and velocities, with differences."""
    n = sum(1 for c in ref.columns if c.startswith("q") and c[1:].isdigit())
    fig, axes = plt.subplots(2, 2, figsize=(6.7, 5.4), sharex=True, layout="constrained")
    cmap = plt.get_cmap("tab10")
    for i in range(n):
        for row, v, unit in ((0, "q", "rad"), (1, "qd", "rad/s")):
            c = f"{v}{i + 1}"
            axes[row, 0].plot(ref["time"], ref[c], color=cmap(i), lw=1.5, label=f"joint {i + 1}")
            axes[row, 0].plot(sim["time"], sim[c], "k:", lw=0.8)
            axes[row, 0].set_ylabel(f"{v} [{unit}]")
            axes[row, 1].semilogy(sim["time"], np.maximum(np.abs(sim[c] - ref[c]), 1e-16), color=cmap(i), lw=1)
            axes[row, 1].set_ylabel(f"|{v} FMU - {v} scipy| [{unit}]")
            axes[row, 1].set_ylim(bottom=1e-17)  # the plotted floor is 1e-16
            axes[row, 1].yaxis.set_minor_formatter(NullFormatter())
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=7, ncol=min(len(labels), 7), loc="outside lower center")
    axes[0, 0].set_title("scipy reference (colour)\nand FMU (dotted)", fontsize=8)
    axes[0, 1].set_title("difference FMU - scipy", fontsize=8)
    for ax in axes[1]:
        ax.set_xlabel("t [s]")
    fig.suptitle("arm_servo reference result (fmus/arm_servo/arm_servo_ref.csv)", color=STUDY_COLOURS["fmu_check"],
                 fontsize=9)
    save(fig, out)


def plot_torque_ratio(check: dict, sims: dict, out: str | Path) -> None:
    """Torque demand / peak torque vs time per joint for the study's worst trajectory (dynamics FMU).

    ``check`` is a :func:`pipeline.fmu.dynamics.check.check_torques` record, ``sims`` its
    simulations by trajectory name.
    """
    from pipeline.fmu.dynamics.check import worst_trajectory

    fig, ax = plt.subplots(figsize=(6.7, 4.4), layout="constrained")
    worst = worst_trajectory(check)
    if worst is None:
        ax.text(0.5, 0.5, "no trajectory co-simulated without an FMU error", ha="center", va="center",
                transform=ax.transAxes)
        ax.set_xlabel("t [s]"); ax.set_ylabel("|tau_cmd| / tau_peak [-]")
    else:
        sim = sims[worst["name"]]
        load = sim.signals["load"]
        cmap = plt.get_cmap("tab10")
        for i in range(load.shape[1]):
            ax.plot(sim.t, load[:, i], color=cmap(i), lw=1.2,
                    label=f"joint {i + 1} (peak {worst['peak_limit'][i]:.4g} {worst['joint_units'][i]})")
            ts, tv = worst["first_saturation_s"][i], worst["first_speed_limit_s"][i]
            if ts is not None:
                ax.axvline(ts, color=cmap(i), lw=0.8, ls=":")
            if tv is not None:
                ax.axvline(tv, color=cmap(i), lw=0.8, ls="-.")
        ax.axhline(1.0, color="k", lw=1, ls="--", label="peak torque")
        ax.plot([], [], "k:", lw=0.8, label="first torque saturation")
        ax.plot([], [], "k-.", lw=0.8, label="first speed beyond max")
        why = "PASS" if worst["passed"] else "FAIL (" + "; ".join(
            ("torque" if w.startswith("torque") else "speed") for w in worst["reasons"]) + ")"
        ax.set_title(f"{worst['name']} (worst of {len(check['trajectories'])}): {why}\n"
                     f"max {worst['max_peak_ratio']:.3g} x peak torque, {worst['max_speed_ratio']:.3g} x max speed",
                     fontsize=8)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("|tau_cmd| / tau_peak [-]")
        ax.set_ylim(bottom=0.0, top=max(1.1, 1.05 * float(load.max())))
        fig.legend(fontsize=7, loc="outside lower center", ncol=2)  # below: the curves fill the axes
    controller = check["controller"].replace("_", " ")
    fig.suptitle(f"{check['study']}: torque demand of the arm_dynamics FMU,\narm {check['arm']}, {controller} control",
                 color=STUDY_COLOURS["fmu_check"], fontsize=9)
    save(fig, out)


def plot_clearance(check: dict, sims: dict[str, SimResult], manifest: dict, out: str | Path) -> None:
    """The clearance [mm] of the arm's bodies to each trajectory's scene along the simulated path
    over time (:func:`pipeline.fmu.servo.check.clearance_along`), the first entry into an
    obstacle's margin marked; a figure saying so where the manifest has no scene."""
    from pipeline.fmu.servo.check import clearance_along
    if _nothing(check, out):
        return
    arm = load_arm(check["arm"])
    p = arm.design_vector(check["design"])
    scenes = {tr["name"]: tr.get("collision", manifest.get("collision")) for tr in manifest["trajectories"]}
    rows = [r for r in check["trajectories"] if scenes.get(r["name"]) is not None and r["name"] in sims
            and sims[r["name"]].ok]
    fig, ax = plt.subplots(figsize=(7.5, 3.8))
    if not rows:
        ax.text(0.5, 0.5, f"{check['study']}: its motions carry no obstacle scene (not collision-checked here)",
                ha="center", va="center", transform=ax.transAxes)
        ax.set_axis_off()
        save(fig, out)
        return
    for r in rows:
        sim = sims[r["name"]]
        c = clearance_along(sim.t, sim.q, arm, p, scenes[r["name"]])
        line, = ax.plot(sim.t, 1e3 * c["clearance_m"], lw=1.0,
                        label=f"{r['name']}: min {1e3 * c['min_clearance_m']:.1f} mm ({c['min_clearance_body']} - "
                              f"{c['min_clearance_obstacle']})")
        if c["first_contact_t_s"] is not None:
            ax.axvline(c["first_contact_t_s"], color=line.get_color(), ls=":", lw=0.8)
    ax.axhline(0.0, color="r", ls="--", lw=0.8)
    ax.set_xlabel("t [s]"), ax.set_ylabel("clearance less margin [mm]")
    ax.set_title(f"{check['study']}: clearance along the co-simulated paths", fontsize=10)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(0.0, -0.2))  # below: one line per trajectory
    save(fig, out)
