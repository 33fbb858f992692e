"""Figures of the collision geometry: the scene in 3-D with the arm at its closest approach, and
the clearance along a motion over time. Shared by the studies that plan motions among obstacles."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from pipeline.core.plotting import save  # noqa: E402

from .collision import RobotModel, Scene, closest  # noqa: E402


def _box(ax, c, R, h, **kw) -> None:
    s = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], float)
    P = (s * h) @ R.T + c
    for a in range(8):
        for b in range(a + 1, 8):
            if np.sum(s[a] != s[b]) == 1:
                ax.plot(*(P[[a, b]].T * 1e3), **kw)


def _sphere(ax, c, r, **kw) -> None:
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 16), np.linspace(0, np.pi, 9))
    ax.plot_wireframe(*(1e3 * (c[k] + r * f) for k, f in enumerate((np.cos(u) * np.sin(v), np.sin(u) * np.sin(v),
                                                                      np.cos(v)))), **kw)


def draw_scene(ax, scene: Scene, G: np.ndarray | None = None) -> None:
    """Obstacles [mm]: capsules as thick segments, spheres and boxes as wireframes; half-spaces are
    not drawn (their normals and offsets are in the summary)."""
    for a, b, r in zip(scene.cap_a, scene.cap_b, scene.cap_r):
        ax.plot(*(np.stack([a, b]).T * 1e3), color="#33a02c", lw=max(1.0, r * 100), alpha=0.7)
    for c, r in zip(scene.sph_c, scene.sph_r):
        _sphere(ax, c, r, color="#33a02c", lw=0.4)
    for c, R, h in zip(scene.box_c, scene.box_R, scene.box_h):
        _box(ax, c, R, h, color="grey", lw=0.6)
    if G is not None:
        for g in G[G[:, 8] > 0]:
            ax.plot(*(np.stack([g[0:3], g[3:6]]).T * 1e3), color="#33a02c", lw=max(1.0, g[6] * 100), alpha=0.5)


def plot_clearance(robot: RobotModel, scene: Scene, t: np.ndarray, Q: np.ndarray, p, title: str, path: str | Path,
                   G: np.ndarray | None = None, margins_of: str = "") -> dict:
    """Left: the scene and the arm's capsules at the sample of smallest clearance (3-D, mm);
    right: the clearance [mm] (surface distance less the margin) over time, 0 marked. Returns
    that sample's time, clearance, body and obstacle."""
    d = closest(robot, scene, Q, p, bool(robot.self_pairs))
    c = d["clearance"]
    k = int(np.argmin(c))
    # the scene on top, the clearance below it, at the printed width
    fig = plt.figure(figsize=(6.7, 7.2))
    gs = fig.add_gridspec(2, 1, height_ratios=[1.8, 1.0], hspace=0.3)
    ax = fig.add_subplot(gs[0, 0], projection="3d")
    draw_scene(ax, scene, G)
    a, b = robot.capsules(Q[k:k + 1], p)
    for i in range(a.shape[1]):
        ax.plot(*(np.stack([a[0, i], b[0, i]]).T * 1e3), color="#6a3d9a", lw=max(1.5, robot.radii[i] * 100),
                solid_capstyle="round")
    ax.scatter(*(robot.T_base[:3, 3] * 1e3), marker="^", s=50, color="k")
    A, B = robot.capsules(Q[:: max(1, len(Q) // 50)], p)   # the view: the region the motion sweeps, 0.3 m around
    P = np.concatenate([A.reshape(-1, 3), B.reshape(-1, 3)])
    lo, hi = P.min(axis=0) - 0.3, P.max(axis=0) + 0.3
    span = (hi - lo).max()
    mid = (lo + hi) / 2
    ax.set_xlim((mid[0] - span / 2) * 1e3, (mid[0] + span / 2) * 1e3)
    ax.set_ylim((mid[1] - span / 2) * 1e3, (mid[1] + span / 2) * 1e3)
    ax.set_zlim((mid[2] - span / 2) * 1e3, (mid[2] + span / 2) * 1e3)
    ax.set_xlabel("x [mm]"), ax.set_ylabel("y [mm]"), ax.set_zlabel("z [mm]")
    ax.set_title(f"closest approach, t = {t[k]:.2f} s: {d['body'][k]} - {d['obstacle'][k]}", fontsize=8)
    ax2 = fig.add_subplot(gs[1, 0])
    ax2.plot(t, c * 1e3, color="#6a3d9a")
    ax2.axhline(0.0, color="r", lw=0.8, ls="--", label="obstacle margin reached")
    ax2.plot([t[k]], [c[k] * 1e3], "o", color="k", label=f"minimum {c[k] * 1e3:.1f} mm")
    ax2.set_xlabel("t [s]"), ax2.set_ylabel("clearance [mm]" + (f" ({margins_of})" if margins_of else ""))
    ax2.legend(fontsize=8)
    fig.suptitle(title, fontsize=9)
    save(fig, path)
    return {"t_s": float(t[k]), "clearance_m": float(c[k]), "body": str(d["body"][k]), "obstacle": str(d["obstacle"][k])}
