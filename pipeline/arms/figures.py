"""Figures of the arm files: each arm drawn at its zero posture and a seeded random one."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from casadi_models import build_kinematics, load_arm
from pipeline.core.plotting import STUDY_COLOURS, draw_arm, plt, save, set_equal_3d
from pipeline.toolkit.sampling import rng_from, sample_joints


def plot_arm_postures(arm_file: str | Path, out: str | Path, seed: int) -> None:
    """3-D figure of the arm at its zero posture and one seeded random posture."""
    arm = load_arm(arm_file)
    kin = build_kinematics(arm)
    q_rand = sample_joints(arm, 1, rng_from(seed, "arm_figure", arm.name))[0]
    F0, F1 = kin.frames(np.zeros(arm.n)), kin.frames(q_rand)
    pts = np.vstack([F0[:, :3, 3], F1[:, :3, 3]])
    reach = float(np.ptp(pts, axis=0).max())
    fig = plt.figure(figsize=(3.6, 3.4))  # printed in the report's appendix grid (80 mm)
    ax = fig.add_subplot(projection="3d")
    draw_arm(ax, F0, STUDY_COLOURS["arms"], "zero posture", 0.1 * reach)
    draw_arm(ax, F1, "#2171b5", "random posture", 0.1 * reach)
    set_equal_3d(ax, pts)
    ax.set_xlabel("x [m]"); ax.set_ylabel("y [m]"); ax.set_zlabel("z [m]")
    ax.set_title(f"{arm.name} ({arm.convention} DH, joints {arm.joint_types})")
    ax.legend(loc="upper left")
    save(fig, out)
