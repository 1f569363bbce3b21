"""The world model: entities by id, queries over them, updates that keep relations consistent.

Invariant: every object is either on exactly one known surface, in exactly one robot's gripper, or
missing (not seen where it was last known), and a robot holds at most one object.
"""

from __future__ import annotations

import copy
from collections.abc import Iterable
from dataclasses import replace

from domain.errors import WorldError, closest
from domain.world.entities import (
    InGripper,
    Missing,
    Obstacle,
    OnSurface,
    Robot,
    Station,
    Surface,
    WorldObject,
)
from domain.world.pose import Pose


def _unknown(kind: str, name: str, known: Iterable[str]) -> WorldError:
    names = sorted(known)
    hint = closest(name, names)
    did = f" Did you mean {', '.join(repr(h) for h in hint)}?" if hint else ""
    return WorldError(f"unknown {kind} {name!r}.{did} Known {kind}s: {', '.join(names) or 'none'}")


class World:
    """A mutable world model. Entities are frozen; updates replace them."""

    def __init__(self, name: str = "world") -> None:
        self.name = name
        self.stations: dict[str, Station] = {}
        self.surfaces: dict[str, Surface] = {}
        self.objects: dict[str, WorldObject] = {}
        self.robots: dict[str, Robot] = {}
        self.obstacles: dict[str, Obstacle] = {}
        self.floor: tuple[float, float] = (10.0, 10.0)  # floor size [m], origin at a corner
        # (robot, object) pairs found out of reach at run time; the planner avoids them
        self.out_of_reach: set[tuple[str, str]] = set()
        # (robot, surface) pairs with no spot within the robot's reach (checked before planning)
        self.cannot_place: set[tuple[str, str]] = set()
        # (robot, surface, x, y) place spots [m] the robot's arm failed to reach at run time
        self.bad_spots: set[tuple[str, str, float, float]] = set()

    def copy(self) -> World:
        """A world of its own: its maps and sets copied, the entities in them shared (they are
        frozen: an update replaces one): 5 us on a floor of ten robots, where a deep copy took
        1.3 ms (the fleet copies its world at every step's start and commit)."""
        out = copy.copy(self)
        for name, value in vars(self).items():
            if isinstance(value, (dict, set, list)):
                setattr(out, name, value.copy())
        return out

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, World):
            return NotImplemented
        mine = (self.stations, self.surfaces, self.objects, self.robots, self.obstacles)
        theirs = (other.stations, other.surfaces, other.objects, other.robots, other.obstacles)
        return mine == theirs and self.floor == other.floor

    # lookup ------------------------------------------------------------------------------------
    def station(self, station_id: str) -> Station:
        if station_id not in self.stations:
            raise _unknown("station", station_id, self.stations)
        return self.stations[station_id]

    def surface(self, surface_id: str) -> Surface:
        if surface_id not in self.surfaces:
            raise _unknown("surface", surface_id, self.surfaces)
        return self.surfaces[surface_id]

    def object(self, object_id: str) -> WorldObject:
        if object_id not in self.objects:
            raise _unknown("object", object_id, self.objects)
        return self.objects[object_id]

    def robot(self, robot_id: str) -> Robot:
        if robot_id not in self.robots:
            raise _unknown("robot", robot_id, self.robots)
        return self.robots[robot_id]

    def all_ids(self) -> set[str]:
        kinds = (self.stations, self.surfaces, self.objects, self.robots, self.obstacles)
        return set().union(*kinds)

    # adding ------------------------------------------------------------------------------------
    def _check_new(self, entity_id: str) -> None:
        if not entity_id:
            raise WorldError("an entity id must not be empty")
        if entity_id in self.all_ids():
            raise WorldError(f"duplicate id {entity_id!r}: ids must be unique across the world")

    def add_station(self, station: Station) -> None:
        if station.id == "off_station":
            raise WorldError("'off_station' is reserved (a robot at no station); choose another id")
        self._check_new(station.id)
        self.stations[station.id] = station

    def add_obstacle(self, obstacle: Obstacle) -> None:
        self._check_new(obstacle.id)
        self.obstacles[obstacle.id] = obstacle

    def add_robot(self, robot: Robot) -> None:
        self._check_new(robot.id)
        if robot.station is not None:
            self.station(robot.station)
        self.robots[robot.id] = robot

    def add_surface(self, surface: Surface) -> None:
        self._check_new(surface.id)
        if surface.station is not None:
            self.station(surface.station)
        if surface.carried_by is not None:
            self.robot(surface.carried_by)
        if (surface.station is None) == (surface.carried_by is None):
            raise WorldError(
                f"surface {surface.id!r} needs exactly one of 'station' (where it is worked from)"
                " or 'carried_by' (the robot whose platform it is)"
            )
        self.surfaces[surface.id] = surface

    def add_object(self, obj: WorldObject) -> None:
        self._check_new(obj.id)
        self._check_location(obj)
        self.objects[obj.id] = obj

    def remove_object(self, object_id: str) -> WorldObject:
        """Take an object out of the world (it left the factory)."""
        return self.objects.pop(self.object(object_id).id)

    def _check_location(self, obj: WorldObject) -> None:
        loc = obj.location
        if isinstance(loc, OnSurface | Missing):
            self.surface(loc.surface)
        else:
            self.robot(loc.robot)
            held = self.held_by(loc.robot)
            if held is not None and held.id != obj.id:
                raise WorldError(
                    f"robot {loc.robot!r} already holds {held.id!r}; it cannot also hold {obj.id!r}"
                )

    # updates -----------------------------------------------------------------------------------
    def put_on(self, object_id: str, surface_id: str, local: Pose) -> None:
        """The object now rests on ``surface_id`` with centre frame ``local`` (surface frame)."""
        obj = self.object(object_id)
        self.surface(surface_id)
        self.objects[object_id] = replace(obj, location=OnSurface(surface_id, local))

    def put_on_at(self, object_id: str, surface_id: str, x: float, y: float, yaw: float) -> None:
        """Rest the object on the surface with its centre over (x, y) [m], turned by yaw [rad]."""
        obj = self.object(object_id)
        self.put_on(object_id, surface_id, Pose.from_xyz_yaw(x, y, obj.size[2] / 2, yaw))

    def mark_missing(self, object_id: str) -> None:
        """The object was not seen where the model had it; keep where that was."""
        obj = self.object(object_id)
        if isinstance(obj.location, OnSurface):
            loc = obj.location
            self.objects[object_id] = replace(obj, location=Missing(loc.surface, loc.local))

    def missing(self) -> list[WorldObject]:
        return [o for o in self.objects.values() if isinstance(o.location, Missing)]

    def grasp(self, object_id: str, robot_id: str, grasp: Pose) -> None:
        """The object is now in ``robot_id``'s gripper; ``grasp`` is object-in-tool."""
        obj = self.object(object_id)
        held = self.held_by(robot_id)
        if held is not None and held.id != object_id:
            raise WorldError(f"robot {robot_id!r} already holds {held.id!r}")
        self.objects[object_id] = replace(obj, location=InGripper(robot_id, grasp))

    def move_robot(self, robot_id: str, pose: Pose, station: str | None) -> None:
        robot = self.robot(robot_id)
        if station is not None:
            self.station(station)
        self.robots[robot_id] = replace(robot, pose=pose, station=station)

    def set_tool(self, robot_id: str, tool: Pose | None) -> None:
        self.robots[robot_id] = replace(self.robot(robot_id), tool=tool)

    def remove_surface(self, surface_id: str) -> None:
        on = self.objects_on(surface_id)
        if on:
            raise WorldError(
                f"surface {surface_id!r} cannot be removed: it holds {', '.join(o.id for o in on)}"
            )
        del self.surfaces[self.surface(surface_id).id]

    # queries -----------------------------------------------------------------------------------
    def local_xy(self, object_id: str) -> tuple[float, float]:
        """(x, y) [m] of a resting object's centre in its surface frame."""
        loc = self.object(object_id).location
        if not isinstance(loc, OnSurface):
            raise WorldError(f"object {object_id!r} is not on a surface")
        return loc.local.position[0], loc.local.position[1]

    def objects_on(self, surface_id: str) -> list[WorldObject]:
        self.surface(surface_id)
        return [
            o
            for o in self.objects.values()
            if isinstance(o.location, OnSurface) and o.location.surface == surface_id
        ]

    def surfaces_at(self, station_id: str) -> list[Surface]:
        """Surfaces worked from a station, including platforms of robots standing there."""
        self.station(station_id)
        out = [s for s in self.surfaces.values() if s.station == station_id]
        for s in self.surfaces.values():
            if s.carried_by is not None and self.robots[s.carried_by].station == station_id:
                out.append(s)
        return out

    def objects_near(self, station_id: str) -> list[WorldObject]:
        """Objects on the surfaces worked from a station (not those on robots' platforms)."""
        surfaces = {s.id for s in self.surfaces_at(station_id) if s.carried_by is None}
        return [
            o
            for o in self.objects.values()
            if isinstance(o.location, OnSurface) and o.location.surface in surfaces
        ]

    def find_objects(self, name: str, near: str | None = None) -> list[WorldObject]:
        """Objects whose id, label or kind equals ``name`` (case-insensitive), optionally near a
        station (``near`` is a station id or label)."""
        key = name.strip().lower()
        pool = self.objects_near(self.station_id(near)) if near else list(self.objects.values())
        return sorted((o for o in pool if key in (n.lower() for n in o.names)), key=lambda o: o.id)

    def get_object_id(self, name: str, near: str | None = None) -> str:
        """The id of an object named ``name`` (id, label or kind), near a station if given."""
        found = self.find_objects(name, near)
        if not found:
            where = f" near {near!r}" if near else ""
            labels = sorted({o.label for o in self.objects.values()})
            raise WorldError(f"no object {name!r}{where}. Known labels: {', '.join(labels)}")
        return found[0].id

    def station_id(self, name: str) -> str:
        """A station id from its id or label."""
        for s in self.stations.values():
            if name in (s.id, s.label):
                return s.id
        raise _unknown("station", name, [s.label for s in self.stations.values()])

    def surface_id(self, name: str) -> str:
        """A surface id from its id or label."""
        for s in self.surfaces.values():
            if name in (s.id, s.label):
                return s.id
        raise _unknown("surface", name, [s.label for s in self.surfaces.values()])

    def held_by(self, robot_id: str) -> WorldObject | None:
        for o in self.objects.values():
            if isinstance(o.location, InGripper) and o.location.robot == robot_id:
                return o
        return None

    def platform_of(self, robot_id: str) -> Surface | None:
        for s in self.surfaces.values():
            if s.carried_by == robot_id:
                return s
        return None

    # geometry ----------------------------------------------------------------------------------
    def surface_pose(self, surface_id: str) -> Pose:
        """World pose of the surface's corner frame (top face)."""
        s = self.surface(surface_id)
        if s.carried_by is not None:
            return self.robots[s.carried_by].pose @ s.origin
        return s.origin

    def object_pose(self, object_id: str) -> Pose:
        """World pose of the object's centre frame (best knowledge)."""
        obj = self.object(object_id)
        loc = obj.location
        if isinstance(loc, OnSurface | Missing):
            return self.surface_pose(loc.surface) @ loc.local
        robot = self.robots[loc.robot]
        tool = robot.tool if robot.tool is not None else robot.pose
        return tool @ loc.grasp
