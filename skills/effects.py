"""Applying a call's declared effects to a world (symbolic execution and plan progression).

Only the positive effects need code; the negative ones follow from the world's invariants (an
object on a surface is in no gripper, a robot is at one station). Geometric detail comes from the
call's numbers (x, y of a place) and the robot's profile (docking pose at a station).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from domain.actions import ActionSchema
from domain.predicates import OFF_STATION
from domain.world.model import World
from domain.world.pose import Pose
from skills.parking import parking_poses
from skills.profile import RobotProfile
from skills.results import SkillCall

TOOL_CLEARANCE = 0.05  # [m] the tool's height above an object after a place, beyond the fingers

Profiles = Mapping[str, RobotProfile]  # by robot model name


def _robot_at(w: World, args: tuple[str, ...], b: Mapping[str, Any], profiles: Profiles) -> None:
    robot = w.robot(args[0])
    if args[1] == OFF_STATION:  # parked: the nearest free spot, or where it stands
        spots = parking_poses(w, robot.id, profiles, tries=1)
        w.move_robot(robot.id, spots[0] if spots else robot.pose, None)
        return
    station = w.station(args[1])
    w.move_robot(robot.id, profiles[robot.model].model.base_at(station.pose), station.id)
    w.set_tool(robot.id, None)


def _holding(w: World, args: tuple[str, ...], b: Mapping[str, Any], profiles: Profiles) -> None:
    robot, obj_id = args
    w.set_tool(robot, w.object_pose(obj_id))
    w.grasp(obj_id, robot, Pose())


def _on(w: World, args: tuple[str, ...], b: Mapping[str, Any], profiles: Profiles) -> None:
    obj_id, surface = args
    w.put_on_at(obj_id, surface, float(b["x"]), float(b["y"]), 0.0)
    robot = w.robot(b["robot"])
    lift = w.object(obj_id).size[2] / 2 + profiles[robot.model].finger_length + TOOL_CLEARANCE
    w.set_tool(robot.id, w.object_pose(obj_id) @ Pose((0.0, 0.0, lift)))


_Effect = Callable[[World, tuple[str, ...], Mapping[str, Any], Profiles], None]
EFFECTS: dict[str, _Effect] = {"robot_at": _robot_at, "holding": _holding, "on": _on}


def apply_effects(world: World, schema: ActionSchema, call: SkillCall, profiles: Profiles) -> None:
    """Make the schema's positive effects, grounded with the call's arguments, true in ``world``."""
    binding = call.binding
    for atom in schema.postconditions(binding):
        if atom.positive and atom.predicate in EFFECTS:
            EFFECTS[atom.predicate](world, atom.args, binding, profiles)
