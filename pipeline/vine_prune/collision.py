"""Collision model of Prubot in the vine row (Molaei & Ghatrehsamani 2022, Sections 4, 6, 10).

The geometry is the toolkit's (:mod:`pipeline.toolkit.collision`); this module only states
the vine row and Prubot's capsules. The robot links are capsules around the segments between
successive distinct frame origins of the CasADi FK: base -> shoulder (l1), upper arm (l2),
forearm (l3) with the paper's link radius of 0.1 m (Section 6), and the pruning end-effector
(l4) with its own radius. The vine row (world frame of :mod:`pipeline.vine_prune.evaluation`:
x along the row, y from the trunk towards the robot, z up, trunk foot at the origin) is made
of capsules (trunk, wire 1, posts, kept canes), one sphere (the vine head) and two
half-spaces (the ground and the platform wall the base is fixed to; the first link is not
checked against the wall). No margins: a posture is free when every clearance is >= 0
(touching is allowed, which is how l1 = 0.45 m gives exactly the link radius of wall
clearance at the joint-2 limits).
"""
from __future__ import annotations

from typing import Any, Mapping

import numpy as np

from casadi_models.kinematics import Kinematics
from pipeline.toolkit.collision import RobotModel, Scene, link_segments, robot_model


def vine_scene(c: Mapping[str, Any], A: float, B: float, wall_y: float, canes: np.ndarray) -> Scene:
    """The vine row as primitives from the ``planning.scene`` settings ``c``.

    Trunk: vertical capsule from the ground to the head (radius ``trunk_radius_m``); head:
    sphere at height A (``head_radius_m``); wire 1: horizontal capsule at height A between
    the posts at x = +-``post_spacing_m``/2 (``wire_radius_m``); posts: vertical capsules to
    ``post_height_m``; kept canes: capsules from the head to each cane end in ``canes`` (M, 3)
    (``cane_radius_m``); ground z >= 0; platform wall y <= ``wall_y``.
    """
    h = c["post_spacing_m"] / 2
    head = np.array([0.0, 0.0, A])
    a = [np.zeros(3), np.array([-h, 0.0, A]), np.array([-h, 0.0, 0.0]), np.array([h, 0.0, 0.0])]
    b = [head, np.array([h, 0.0, A]), np.array([-h, 0.0, c["post_height_m"]]), np.array([h, 0.0, c["post_height_m"]])]
    r = [c["trunk_radius_m"], c["wire_radius_m"], c["post_radius_m"], c["post_radius_m"]]
    names = ["trunk", "wire 1", "post", "post"]
    for x in np.atleast_2d(canes):
        a.append(head); b.append(np.asarray(x, float)); r.append(c["cane_radius_m"]); names.append("cane")
    return Scene(np.array(a), np.array(b), np.array(r), tuple(names),
                 head[None], np.array([c["head_radius_m"]]), ("head",),
                 np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0]]), np.array([0.0, -wall_y]), ("ground", "wall"))


def prubot_model(kin: Kinematics, T_base: np.ndarray, link_radius: float, tool_radius: float) -> RobotModel:
    """Capsules of radius ``link_radius`` [m], the last (end-effector) ``tool_radius`` [m]; the
    first link is fixed to the platform wall (exempt from it)."""
    seg = link_segments(kin)
    r = np.full(len(seg), float(link_radius))
    r[-1] = tool_radius
    return robot_model(kin, T_base, r, exempt=((0, "wall"),), segments=seg)
