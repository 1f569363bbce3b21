"""The primitive interface skills are written against: the hardware-abstraction boundary.

Each robot backend (robots/ for MuJoCo) implements :class:`Primitives`. Skills never name a robot
and never import mujoco; everything they need from the hardware goes through these calls.

Frames: poses are in the world frame unless said otherwise. The *tool frame* sits midway between
the fingertips; its +z axis is the approach direction (out of the palm, along the fingers), its +y
axis is the axis along which the fingers close. Every call has a timeout and returns a value that
says how it ended; none raises for a physical failure.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from enum import Enum
from typing import Literal, Protocol

from domain.world.entities import OnSurface
from domain.world.model import World
from domain.world.pose import Pose

Frame = Literal["world", "tool", "base"]
ArmPosture = Literal["home", "transport"]


@dataclass(frozen=True)
class Approach:
    """A straight tool motion that follows an arm motion (a pick's way in to the grasp, a place's
    descent): ``distance`` [m] along ``direction`` (unit, in ``frame``; "tool" is the tool frame
    at the arm motion's target)."""

    direction: tuple[float, float, float]
    distance: float
    frame: Frame = "world"


class MotionStatus(Enum):
    SUCCEEDED = "succeeded"
    NO_IK = "no_ik"  # no joint configuration reaches the target
    NO_PATH = "no_path"  # the motion planner found no collision-free path in time
    TRACKING_ERROR = "tracking_error"  # the arm did not follow the planned path
    TIMEOUT = "timeout"


class Collision(Enum):
    """Which end of a planned arm motion is in collision (a NO_PATH without a search)."""

    START = "start"  # where the arm stands now (the fingers touching what they just released)
    GOAL = "goal"  # the target configuration


@dataclass(frozen=True)
class MotionResult:
    """How an arm motion ended; ``detail`` says why for a person, ``collision`` which end of the
    motion was in collision (None: neither, or not known)."""

    status: MotionStatus
    detail: str = ""
    planning_time_s: float = 0.0
    tracking_error: float = 0.0  # max joint tracking error along the path [rad]
    collision: Collision | None = None

    @property
    def ok(self) -> bool:
        return self.status is MotionStatus.SUCCEEDED


class StopReason(Enum):
    DISTANCE = "distance"  # travelled max_distance
    CONTACT = "contact"  # force along the motion over the threshold
    STALLED = "stalled"  # velocity under the threshold
    TIMEOUT = "timeout"
    NO_IK = "no_ik"  # the Cartesian path left the arm's workspace


@dataclass(frozen=True)
class CartesianResult:
    stop: StopReason
    distance: float  # travelled along the direction [m]
    force: float  # contact force along the direction at stop [N]


@dataclass(frozen=True)
class GripperState:
    width: float  # fingertip gap [m]
    holding: bool  # closed short of its minimum with contact on both fingers
    force: float = 0.0  # grip force [N]


class NavStatus(Enum):
    ARRIVED = "arrived"
    NO_PATH = "no_path"
    BLOCKED = "blocked"
    TIMEOUT = "timeout"
    STOPPED = "stopped"  # the caller's ``until`` came true on the way


@dataclass(frozen=True)
class NavigationResult:
    """How a drive ended; ``detail`` says why for a person. ``in_way``: the robots that stood in
    the way (seen ahead, about to cross, touched, or next to where no route was found), by id;
    ``boxed_in``: NO_PATH because there is no room to leave the start pose."""

    status: NavStatus
    position_error: float = 0.0  # [m]
    heading_error: float = 0.0  # [rad]
    detail: str = ""
    in_way: tuple[str, ...] = ()
    boxed_in: bool = False

    @property
    def ok(self) -> bool:
        return self.status is NavStatus.ARRIVED


class ViewStatus(Enum):
    IN_VIEW = "in_view"  # the point lies in the field of view of one of the robot's cameras
    OUT_OF_VIEW = "out_of_view"  # no camera can be turned to it from where the robot stands
    BLOCKED = "blocked"  # the arm is in its way (the camera stopped short of it, or it hides it)


@dataclass(frozen=True)
class Detection:
    """An object seen by the robot's camera: ``pose`` of its centre in the world frame;
    ``partial``: only part of it was in view (the rest hidden or out of the image), so its pose
    rests on the part seen and is less sure; ``by_self``: a part of it was hidden by the robot's
    own body (an arm it can move out of the way)."""

    object_id: str
    pose: Pose
    surface: str | None  # the surface it rests on, None if not resting on a known one
    partial: bool = False
    by_self: bool = False


DOUBT_M = 0.02  # [m] a view in part this far from where the belief has the object is doubted
DOUBT_DEG = 10.0  # [deg] ... or turned this far from it (its footprint's symmetry aside)
SQUARE_M = 0.01  # [m] a footprint whose sides differ by less looks the same turned a quarter


def doubted(world: World, seen: Detection | None, clearance_m: float = math.inf) -> bool:
    """Whether ``seen`` saw only part of its object, more than :data:`DOUBT_M` from where
    ``world`` (the belief) has it on a surface or turned more than :data:`DOUBT_DEG` from it (a
    box looks the same turned half a turn, a square footprint a quarter): a pose from the part
    seen can be centimetres or tens of degrees off, so the belief stays and a pick looks again
    (a whole view, or one in part that agrees with the belief, is taken as it is). A view that
    the robot's own body cut is doubted already half ``clearance_m`` from the belief (the room
    [m] the open fingers leave beside the object, per side): with the arm out of the way the view
    is whole, which settles the doubt before a finger lands on the object (4 robots seed 19: a
    gripper, over the table after a place, hid part of the next object, 10 mm off where a whole
    view had it and 9.5 mm of room: an empty grasp; a whole view's noise is 1-3 mm)."""
    if seen is None or not seen.partial or seen.object_id not in world.objects:
        return False
    obj = world.object(seen.object_id)
    if not isinstance(obj.location, OnSurface):
        return False
    belief = world.object_pose(seen.object_id)
    far = min(DOUBT_M, clearance_m / 2) if seen.by_self else DOUBT_M
    if belief.distance(seen.pose) > far:
        return True
    turn = math.pi / 2 if abs(obj.size[0] - obj.size[1]) < SQUARE_M else math.pi
    return abs(math.remainder(seen.pose.yaw - belief.yaw, turn)) > math.radians(DOUBT_DEG)


class Primitives(Protocol):
    """What one robot offers the skills. One instance per robot."""

    def detect(self, surface: str | None = None) -> tuple[Detection, ...]:
        """Objects visible now (field of view, occlusion), optionally only those on ``surface``."""
        ...

    def in_view(self, target: Pose) -> bool:
        """Whether the position of ``target`` (world) lies in the field of view of one of the
        robot's cameras now, not hidden behind the robot's own body where its sensing sees that
        (occlusion by anything else not checked)."""
        ...

    def look_at(self, target: Pose, *, timeout_s: float = 2.0) -> ViewStatus:
        """Turn the robot's camera (a pan/tilt head; a fixed camera stays) towards the position
        of ``target`` (world); whether that point is in view now."""
        ...

    def move_arm(
        self, target: Pose, *, timeout_s: float = 5.0, then: Approach | None = None
    ) -> MotionResult:
        """Planned, collision-free arm motion bringing the tool frame to ``target`` (world).
        With ``then``, the arm takes a configuration from which the tool can make that straight
        motion next with the arm's links clear of everything (what the gripper or a held object
        meets, the wrist's force sensor feels; the links it cannot): NO_IK if there is none."""
        ...

    def move_arm_posture(self, posture: ArmPosture, *, timeout_s: float = 5.0) -> MotionResult:
        """Planned, collision-free motion to a named posture of the robot profile."""
        ...

    def cartesian_move(
        self,
        direction: tuple[float, float, float],
        *,
        frame: Frame = "world",
        speed: float = 0.05,
        max_distance: float = 0.1,
        stop_force: float | None = None,
        stop_speed: float | None = None,
        timeout_s: float = 5.0,
    ) -> CartesianResult:
        """TFF-style motion of the tool along ``direction`` (unit, in ``frame``) at ``speed``
        [m/s] until it has travelled ``max_distance`` [m], or the wrist force along the motion
        reaches ``stop_force`` [N], or its speed falls under ``stop_speed`` [m/s], or timeout."""
        ...

    def open_gripper(self, width: float | None = None, *, timeout_s: float = 3.0) -> GripperState:
        """Open to ``width`` [m] (fully when None)."""
        ...

    def close_gripper(self, force: float, *, timeout_s: float = 3.0) -> GripperState:
        """Close with ``force`` [N] until the fingers stop."""
        ...

    def gripper_state(self) -> GripperState: ...

    def tool_pose(self) -> Pose:
        """The tool frame in the world, from the joint encoders."""
        ...

    def base_pose(self) -> Pose:
        """The base frame on the floor (z = 0) in the world, from localisation."""
        ...

    def navigate(
        self, goal: Pose, *, timeout_s: float = 60.0, until: Callable[[], bool] | None = None
    ) -> NavigationResult:
        """Drive the base to ``goal`` (a floor pose) along a collision-free path; with
        ``until``, stop on the way once it is true (STOPPED)."""
        ...

    def idle(self, duration_s: float) -> None:
        """Stand still for ``duration_s`` [s]: the base and the arm hold where they are."""
        ...

    def attach(self, object_id: str, grasp: Pose, size: tuple[float, float, float]) -> None:
        """Add the held object (object-in-tool ``grasp``, box ``size``) to the arm's collision
        model for motion planning."""
        ...

    def detach(self) -> None:
        """Remove the held object from the arm's collision model."""
        ...
