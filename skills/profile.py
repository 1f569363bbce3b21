"""What skills need to know about a robot, as data (no hardware, no names in the code).

Robot backends build one :class:`RobotProfile` per robot model (robots/profiles.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from domain.world.entities import RobotModel
from domain.world.pose import Pose
from skills.durations import ASSUMED, SkillDurations

DRIVE_MARGIN = 0.06  # [m] navigation's margin (robots.sim.base.navigation.NavConfig) + 1 cm


@dataclass(frozen=True)
class RobotProfile:
    """The skill-facing part of a robot profile.

    model: the hardware-free model (capabilities, docking, platform).
    arm_mount: the arm's first axis in the base frame (base frame on the floor, x forward).
    shoulder_height: height of the shoulder point above the floor [m] (with any torso lowered).
    reach_min / reach_max: usable distance [m] from the shoulder point to a tool target.
    gripper_max_width: fully open fingertip gap [m]; finger_length [m]; grip_force [N].
    turn_radius: radius [m] of the circle the robot sweeps turning in place with its arm in the
    ``transport`` posture (0: its footprint's circumscribed radius).
    durations: the robot's measured skill durations (the figures the skills' duration models
    rest on).
    """

    model: RobotModel
    arm_mount: Pose
    shoulder_height: float
    reach_min: float
    reach_max: float
    gripper_max_width: float
    finger_length: float
    grip_force: float
    turn_radius: float = 0.0
    durations: SkillDurations = ASSUMED

    @property
    def drive_radius(self) -> float:
        """Clearance [m] the robot's centre keeps from everything while it drives and turns:
        what it sweeps turning in place (arm in transport) and navigation's 5 cm margin, plus
        1 cm for the map's grid."""
        reach = self.model.reach
        circle = math.hypot(*reach.footprint) / 2 if reach is not None else 0.71
        return max(self.turn_radius, circle) + DRIVE_MARGIN

    def shoulder(self, base: Pose) -> tuple[float, float, float]:
        """World position of the shoulder point for a base pose."""
        p = (base @ self.arm_mount).t
        return float(p[0]), float(p[1]), self.shoulder_height

    def within_reach(self, base: Pose, point: tuple[float, float, float]) -> bool:
        """Whether a tool target ``point`` [m] (world) is in the reach shell for base pose."""
        d = math.dist(self.shoulder(base), point)
        return self.reach_min <= d <= self.reach_max
