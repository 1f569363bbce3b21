"""Grasp candidates per object kind and the paper's grasp choice.

A grasp is the tool frame relative to the object's centre frame (tool-in-object). The chosen
grasp trades the distance from the current gripper pose against a success weight per grasp
(paper, IV-A.1); the pregrasp is the grasp backed off along the approach direction (tool -z),
far enough that the fingertips clear the object (:func:`approach`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from domain.world.entities import WorldObject
from domain.world.pose import Pose

CLEARANCE = 0.015  # [m] opening beyond the object's width
APPROACH = 0.08  # [m] shortest pregrasp offset along the approach
TIP_CLEAR = 0.06  # [m] pregrasp offset beyond the grasp depth: the finger pads reach up to
# 0.025 m past the tool frame, the arm's collision clearance is 0.015 m, and 0.02 m is left for
# detection noise and the docking tolerance (modelling choice)
ANGLE_WEIGHT = 0.15  # [m/rad]: how much a radian of wrist turn costs against a metre of travel
DISTANCE_WEIGHT = 1.0  # score per metre of distance from the current tool pose


@dataclass(frozen=True)
class Grasp:
    name: str
    tool_in_object: Pose
    width: float  # the object's extent between the fingers [m]
    weight: float  # success weight in [0, 1]
    depth: float = 0.0  # how far the tool frame is inside the object's face it enters by [m]


def approach(grasp: Grasp) -> float:
    """The pregrasp offset [m] of a grasp: ``APPROACH``, or more for a deep grasp, so that the
    fingertips stay ``TIP_CLEAR`` - ``depth`` clear of the face the gripper enters by."""
    return max(APPROACH, grasp.depth + TIP_CLEAR)


def _frame(approach: np.ndarray, closing: np.ndarray, at: np.ndarray) -> Pose:
    z = approach / np.linalg.norm(approach)
    y = closing - z * float(closing @ z)
    y /= np.linalg.norm(y)
    x = np.cross(y, z)
    return Pose.from_rotation(np.column_stack([x, y, z]), at)


def candidates(obj: WorldObject, max_width: float, finger_length: float) -> list[Grasp]:
    """Top grasps (from above, fingers across x or y) and side grasps (horizontal approach along
    ±x or ±y, fingers across the other horizontal axis) that fit the gripper."""
    sx, sy, sz = obj.size
    depth = min(sz / 2, finger_length * 0.7)
    ex, ey, ez = np.eye(3)
    out: list[Grasp] = []
    for closing, width in ((ey, sy), (ex, sx)):
        if width + CLEARANCE > max_width:
            continue
        for sign in (1.0, -1.0):
            at = np.array([0.0, 0.0, sz / 2 - depth])
            name = f"top_{'y' if closing is ey else 'x'}{'+' if sign > 0 else '-'}"
            out.append(Grasp(name, _frame(-ez, sign * closing, at), width, 1.0, depth))
    for axis, half, width in ((ex, sx / 2, sy), (ey, sy / 2, sx)):
        if width + CLEARANCE > max_width:
            continue
        for sign in (1.0, -1.0):
            inside = min(half, finger_length * 0.7)
            at = -sign * axis * (half - inside)
            name = f"side_{'x' if axis is ex else 'y'}{'+' if sign > 0 else '-'}"
            out.append(Grasp(name, _frame(sign * axis, ez, at), width, 0.7, inside))
    return out


def score(grasp_world: Pose, current_tool: Pose, weight: float) -> float:
    """Lower is better: distance [m] and turn [rad] from the current tool pose, less the weight."""
    cost = DISTANCE_WEIGHT * grasp_world.distance(current_tool)
    cost += ANGLE_WEIGHT * grasp_world.angle_to(current_tool)
    return cost - weight


def pregrasp(grasp_world: Pose, offset: float) -> Pose:
    """The grasp backed off by ``offset`` [m] along the approach direction."""
    return grasp_world @ Pose((0.0, 0.0, -offset))


def ranked(obj_pose: Pose, grasps: list[Grasp], current_tool: Pose) -> list[tuple[Grasp, Pose]]:
    """Grasps with their world poses, best first (ties broken by name, deterministic)."""
    placed = [(g, obj_pose @ g.tool_in_object) for g in grasps]
    return sorted(placed, key=lambda gp: (score(gp[1], current_tool, gp[0].weight), gp[0].name))
