"""Figures of study codesign, per case: task space, NSGA-II front, convergence, motion."""
from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from pipeline.core.plotting import save  # noqa: E402
from pipeline.toolkit.tasks import SampledTask  # noqa: E402

C = "#6a3d9a"


def _box_edges(ax, lo, hi, **kw) -> None:
    x, y, z = (np.array([lo[k], hi[k]]) for k in range(3))
    for a in x:
        for b in y:
            ax.plot([a, a], [b, b], z, **kw)
    for a in x:
        for c in z:
            ax.plot([a, a], y, [c, c], **kw)
    for b in y:
        for c in z:
            ax.plot(x, [b, b], [c, c], **kw)


def plot_task(st: SampledTask, title: str, path: str | Path) -> None:
    """Targets (base frame) coloured by set, approach arrows of a few, keep-out boxes and the base."""
    fig = plt.figure(figsize=(6.5, 5.5))
    ax = fig.add_subplot(projection="3d")
    Minv = np.linalg.inv(st.task.mount) if st.task.frame == "world" else np.eye(4)
    for i, s in enumerate(st.task.sets):
        T = st.T[st.set_index == i]
        ax.scatter(*(T[:, :3, 3].T * 1e3), s=4, label=f"{s.name} ({s.kind}, {len(T)})")
        k = T[:: max(1, len(T) // 40)]
        ax.quiver(*(k[:, :3, 3].T * 1e3), *(k[:, :3, 2].T * 60), color="k", lw=0.5, arrow_length_ratio=0.2)
    for v in st.task.keep_out:
        if v["kind"] == "box":
            lo = np.array([v["x"][0], v["y"][0], v["z"][0]])
            hi = np.array([v["x"][1], v["y"][1], v["z"][1]])
            corners = np.array([[a, b, c, 1] for a in (lo[0], hi[0]) for b in (lo[1], hi[1]) for c in (lo[2], hi[2])])
            cb = (Minv @ corners.T).T[:, :3]
            _box_edges(ax, cb.min(axis=0) * 1e3, cb.max(axis=0) * 1e3, color="grey", lw=0.6)
    ax.scatter([0], [0], [0], marker="^", s=60, color="k", label="arm base")
    ax.set_xlabel("x [mm]"), ax.set_ylabel("y [mm]"), ax.set_zlabel("z [mm]")
    ax.set_title(title)
    ax.legend(loc="upper left", fontsize=7)
    save(fig, path)


def plot_front(evaluated: pd.DataFrame, front: pd.DataFrame, optimum: Mapping[str, Any], path: str | Path) -> None:
    """The first two objectives of every evaluated design, the front, the chosen and initial designs."""
    names = list(optimum["objectives"])
    fig, ax = plt.subplots(figsize=(6, 4.2))
    if len(names) == 1:
        names = names * 2
    a, b = names[0], names[1]
    ua, ub = (optimum["objectives"][n]["unit"] for n in (a, b))
    ax.scatter(evaluated[b], evaluated[a], s=5, color="0.7", label=f"evaluated ({len(evaluated)})")
    ax.plot(front[b], front[a], "o", color=C, ms=3, label=f"front ({len(front)})")
    ch, ini = optimum["chosen"], optimum["initial"]
    ax.plot(ch[b], ch[a], "*", color="r", ms=12, label="chosen (weights " + ", ".join(f"{w:g}" for w in optimum["rule"]["weights"]) + ")")
    ax.plot(ini[b], ini[a], "s", color="k", ms=6, label="initial (arm file)")
    for name, row in optimum.get("reference_designs", {}).items():
        ax.plot(row[b], row[a], "D", ms=5, label=name)
    ax.set_xlabel(f"{b} [{ub}]"), ax.set_ylabel(f"{a} [{ua}]")
    ax.set_title(f"{optimum['case']}: NSGA-II front")
    ax.legend(fontsize=7)
    save(fig, path)


def plot_convergence(history: pd.DataFrame, optimum: Mapping[str, Any], path: str | Path) -> None:
    """Best weighted objective sum and its change per generation, with the beta threshold."""
    from matplotlib.ticker import MaxNLocator
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(6.7, 3.0), layout="constrained")
    ax1.plot(history.generation, history.best_weighted, "o-", color=C)
    ax1.set_xlabel("generation"), ax1.set_ylabel("best weighted sum\n[objective units]")
    for ax in (ax1, ax2):
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))   # generations are whole numbers
    ch = history.change.astype(float)
    ax2.semilogy(history.generation, np.maximum(ch, 1e-16), "s-", color="k", label="|change|")
    beta = optimum["optimiser"].get("beta")
    if beta:
        ax2.axhline(beta, color="r", ls="--", label=f"beta = {beta:g}")
    ax2.set_xlabel("generation"), ax2.set_ylabel("|change| of the best\nweighted sum")
    stop = optimum.get("converged_at")
    ax2.set_title(f"converged at generation {stop}" if stop else f"cap of {optimum['optimiser']['n_gen']} generations")
    ax2.legend(fontsize=7)
    save(fig, path)


def plot_motion(df: pd.DataFrame, motion: Mapping[str, Any], fmu: Mapping[str, Any] | None, path: str | Path) -> None:
    """Planned joint positions over time; FMU verdict in the title."""
    n = sum(1 for c in df.columns if c.startswith("q") and c[1:].isdigit())
    fig, ax = plt.subplots(figsize=(6.7, 3.8), layout="constrained")
    for i in range(n):
        ax.plot(df.t, df[f"q{i + 1}"], lw=1, label=f"q{i + 1}")
    ax.set_xlabel("t [s]"), ax.set_ylabel("joint position [rad or m]")
    verdict = ""
    if motion.get("empty"):  # nothing to plot: the reason alone, without empty axes behind it
        ax.text(0.5, 0.5, f"no motion: {motion['empty']}", ha="center", va="center", wrap=True,
                transform=ax.transAxes, fontsize=8)
        ax.set_axis_off()
    if fmu and fmu["trajectories"]:
        tr = fmu["trajectories"][0]
        verdict = f"; FMU: {'PASS' if tr['passed'] else 'FAIL'} ({tr['reason'][:60]})"
    ax.set_title(f"{motion['case']}: {motion['n_targets']} targets, {motion['duration_s']:.1f} s{verdict}", fontsize=8)
    if n and len(df):  # below the axes: the joint curves fill them
        fig.legend(ncol=min(n, 8), fontsize=7, loc="outside lower center")
    save(fig, path)


def plot_case_clearance(case, st: SampledTask, df: pd.DataFrame, manifest: Mapping[str, Any], path: str | Path) -> None:
    """The scene and the clearance of the case's motion (:func:`pipeline.toolkit.collision_figures.plot_clearance`);
    an empty motion gets the scene alone."""
    from casadi_models import kinematics
    from pipeline.toolkit.collision import arm_robot_model
    from pipeline.toolkit.collision_figures import draw_scene, plot_clearance
    kin = kinematics(case.arm)
    p = kin.arm.design_vector(manifest["design"])
    robot = arm_robot_model(kin, st.task.base_pose, p=p)
    if len(df) == 0:
        fig = plt.figure(figsize=(6, 5))
        ax = fig.add_subplot(projection="3d")
        draw_scene(ax, st.task.scene())
        ax.set_title(f"{case.name}: no motion (nothing reached)")
        save(fig, path)
        return
    Q = df[[f"q{i + 1}" for i in range(kin.n)]].to_numpy()
    plot_clearance(robot, st.task.scene(), df["t"].to_numpy(), Q, p, f"{case.name}: clearance of the chosen design's "
                   "motion", path)
