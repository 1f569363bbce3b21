"""World <-> a JSON document that a person can read, diff and edit.

Format (version 1), keys always in this order, entities in the world's own order::

    {"format": "skillplan-world", "version": 1, "name": "rotor_press", "floor": [8.0, 6.0],
     "stations":  [{"id", "label", "pose"}],
     "robots":    [{"id", "label", "model", "capabilities": {"may_drive_holding",
                    "has_platform", "base_kind"}, "pose", "station", "tool"}],
     "surfaces":  [{"id", "label", "kind", "size", "height", "origin", "station", "carried_by"}],
     "obstacles": [{"id", "label", "size", "pose"}],
     "objects":   [{"id", "label", "kind", "size", "mass", "location"}]}

A pose is ``{"xyz": [x, y, z] [m], "quat_wxyz": [w, x, y, z]}`` in its parent frame; a location is
``{"on": surface_id, "at": pose}`` (object centre in the surface's corner frame) or
``{"held_by": robot_id, "grasp": pose}`` (object centre in the robot's tool frame) or
``{"missing_from": surface_id, "at": pose}`` (not seen where it was last known). Optional
references (``station``, ``carried_by``, ``tool``) are ``null`` when absent. Numbers are written
with Python's shortest exact repr, so a round trip gives back an equal world, bit for bit.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from domain.errors import StoreError, WorldError
from domain.store.atomic_file import write_atomic
from domain.store.json_reader import Node, parse_json, shown
from domain.store.json_text import render
from domain.world.entities import (
    BaseKind,
    Capabilities,
    InGripper,
    Location,
    Missing,
    Obstacle,
    OnSurface,
    Robot,
    Station,
    Surface,
    WorldObject,
)
from domain.world.model import World
from domain.world.pose import Pose

FORMAT = "skillplan-world"
VERSION = 1
BASE_KINDS: tuple[BaseKind, ...] = ("holonomic", "differential")

Json = dict[str, Any]


# World -> dict --------------------------------------------------------------------------------
def pose_to_dict(pose: Pose) -> Json:
    return {"xyz": list(pose.position), "quat_wxyz": list(pose.quat)}


def _location_to_dict(loc: Location) -> Json:
    if isinstance(loc, OnSurface):
        return {"on": loc.surface, "at": pose_to_dict(loc.local)}
    if isinstance(loc, Missing):
        return {"missing_from": loc.surface, "at": pose_to_dict(loc.local)}
    return {"held_by": loc.robot, "grasp": pose_to_dict(loc.grasp)}


def _robot_to_dict(r: Robot) -> Json:
    c = r.capabilities
    caps = {"may_drive_holding": c.may_drive_holding, "has_platform": c.has_platform}
    return {
        "id": r.id,
        "label": r.label,
        "model": r.model,
        "capabilities": {**caps, "base_kind": c.base_kind},
        "pose": pose_to_dict(r.pose),
        "station": r.station,
        "tool": None if r.tool is None else pose_to_dict(r.tool),
    }


def _surface_to_dict(s: Surface) -> Json:
    head = {"id": s.id, "label": s.label, "kind": s.kind, "size": list(s.size)}
    refs = {"station": s.station, "carried_by": s.carried_by}
    return {**head, "height": s.height, "origin": pose_to_dict(s.origin), **refs}


def _object_to_dict(o: WorldObject) -> Json:
    head = {"id": o.id, "label": o.label, "kind": o.kind, "size": list(o.size)}
    return {**head, "mass": o.mass, "location": _location_to_dict(o.location)}


def world_to_dict(world: World) -> Json:
    """The world as a JSON-able dict (format ``skillplan-world``, version 1)."""
    return {
        "format": FORMAT,
        "version": VERSION,
        "name": world.name,
        "floor": list(world.floor),
        "stations": [
            {"id": s.id, "label": s.label, "pose": pose_to_dict(s.pose)}
            for s in world.stations.values()
        ],
        "robots": [_robot_to_dict(r) for r in world.robots.values()],
        "surfaces": [_surface_to_dict(s) for s in world.surfaces.values()],
        "obstacles": [
            {"id": o.id, "label": o.label, "size": list(o.size), "pose": pose_to_dict(o.pose)}
            for o in world.obstacles.values()
        ],
        "objects": [_object_to_dict(o) for o in world.objects.values()],
    }


# dict -> World --------------------------------------------------------------------------------
def pose_from_node(node: Node) -> Pose:
    """A pose; a quaternion that is already unit with w >= 0 is kept exactly as written."""
    node.fields(("xyz", "quat_wxyz"))
    xyz = node["xyz"].numbers(3)
    quat = node["quat_wxyz"].numbers(4)
    norm = float(np.linalg.norm(quat))
    if norm < 1e-9:
        raise node["quat_wxyz"].fail("a non-zero quaternion (w, x, y, z)")
    pose = Pose(xyz, quat)
    if abs(norm - 1.0) <= 1e-12 and quat[0] >= 0:
        object.__setattr__(pose, "quat", quat)  # renormalising would move the last bit
    return pose


def _location_from_node(node: Node) -> Location:
    if node.has("held_by"):
        node.fields(("held_by", "grasp"))
        return InGripper(node["held_by"].text(), pose_from_node(node["grasp"]))
    if node.has("missing_from"):
        node.fields(("missing_from", "at"))
        return Missing(node["missing_from"].text(), pose_from_node(node["at"]))
    if not node.has("on"):
        raise node.fail(
            '{"on": surface, "at": pose}, {"held_by": robot, "grasp": pose}'
            ' or {"missing_from": surface, "at": pose}'
        )
    node.fields(("on", "at"))
    return OnSurface(node["on"].text(), pose_from_node(node["at"]))


def _station(n: Node) -> Station:
    n.fields(("id", "label", "pose"))
    return Station(n["id"].text(), n["label"].text(), pose_from_node(n["pose"]))


def _robot(n: Node) -> Robot:
    n.fields(("id", "label", "model", "capabilities", "pose"), ("station", "tool"))
    c = n["capabilities"].fields(("may_drive_holding", "has_platform", "base_kind"))
    caps = Capabilities(
        c["may_drive_holding"].boolean(),
        c["has_platform"].boolean(),
        c["base_kind"].choice(BASE_KINDS),
    )
    tool = pose_from_node(n["tool"]) if n.has("tool") else None
    pose = pose_from_node(n["pose"])
    station = n["station"].optional_text()
    return Robot(n["id"].text(), n["label"].text(), n["model"].text(), caps, pose, station, tool)


def _surface(n: Node) -> Surface:
    n.fields(("id", "label", "kind", "size", "height", "origin"), ("station", "carried_by"))
    return Surface(
        n["id"].text(),
        n["label"].text(),
        n["kind"].text(),
        n["size"].numbers(2, positive=True),
        n["height"].number(nonnegative=True),
        pose_from_node(n["origin"]),
        n["station"].optional_text(),
        n["carried_by"].optional_text(),
    )


def _obstacle(n: Node) -> Obstacle:
    n.fields(("id", "label", "size", "pose"))
    size = n["size"].numbers(3, positive=True)
    return Obstacle(n["id"].text(), n["label"].text(), size, pose_from_node(n["pose"]))


def _object(n: Node) -> WorldObject:
    n.fields(("id", "label", "kind", "size", "mass", "location"))
    return WorldObject(
        n["id"].text(),
        n["label"].text(),
        n["kind"].text(),
        n["size"].numbers(3, positive=True),
        n["mass"].number(positive=True),
        _location_from_node(n["location"]),
    )


_SECTIONS: tuple[tuple[str, Any, str], ...] = (
    ("stations", _station, "add_station"),
    ("robots", _robot, "add_robot"),
    ("surfaces", _surface, "add_surface"),
    ("obstacles", _obstacle, "add_obstacle"),
    ("objects", _object, "add_object"),
)


def check_header(root: Node) -> None:
    """Refuse a document that is not a skillplan world, or is from another format version."""
    if not isinstance(root.value, dict) or root.value.get("format") != FORMAT:
        found = root.value.get("format") if isinstance(root.value, dict) else root.value
        raise StoreError(
            f"{root.source}: not a skillplan world file: expected {{'format': {FORMAT!r}, ...}}, "
            f"found format {shown(found)}. Give a file written by `save_world_json` or `export`."
        )
    version = root["version"].integer()
    if version > VERSION:
        raise StoreError(
            f"{root.source}: world format version {version} is newer than this skillplan reads "
            f"(version {VERSION}); upgrade skillplan to load it"
        )
    if version != VERSION:
        raise root["version"].fail(f"version {VERSION}")


def world_from_dict(data: Any, source: str = "<world>") -> World:
    """Validate a parsed ``skillplan-world`` document and build the World it describes.

    Raises StoreError naming ``source``, the JSON path of the bad value, expected and found.
    """
    root = Node(data, source)
    check_header(root)
    keys = tuple(name for name, _, _ in _SECTIONS)
    root.fields(("format", "version", "name", "floor", *keys))
    world = World(root["name"].text())
    world.floor = root["floor"].numbers(2, positive=True)
    for key, build, add in _SECTIONS:
        for item in root[key].items():
            try:
                getattr(world, add)(build(item))
            except WorldError as e:
                raise item.error(str(e)) from e
    return world


# text -----------------------------------------------------------------------------------------
def dumps_world(world: World, *, compact: bool = False) -> str:
    """The world as JSON text: indented for people, or ``compact`` on one line (for stores)."""
    data = world_to_dict(world)
    text = render(data)  # validates every number even when compact
    return json.dumps(data, separators=(",", ":"), ensure_ascii=False) if compact else text + "\n"


def loads_world(text: str, source: str = "<string>") -> World:
    return world_from_dict(parse_json(text, source), source)


def checked_text(world: World, *, compact: bool = False) -> str:
    """:func:`dumps_world`, checked to load back as an equal world, so that nothing is ever
    saved that cannot be read again."""
    text = dumps_world(world, compact=compact)
    try:
        back = loads_world(text, "<world to save>")
    except StoreError as e:
        raise StoreError(f"cannot save the world, it would not load back: {e}") from e
    if back != world:
        raise StoreError("cannot save the world: it does not survive a save/load round trip")
    return text


# files ----------------------------------------------------------------------------------------
def save_world_json(world: World, path: str | os.PathLike[str]) -> None:
    """Save the world as indented JSON, atomically (an old file survives any failure)."""
    write_atomic(path, checked_text(world).encode("utf-8"))


def load_world_json(path: str | os.PathLike[str]) -> World:
    """Load and validate a world saved by :func:`save_world_json`."""
    source = str(path)
    try:
        raw = Path(path).read_bytes()
    except OSError as e:
        raise StoreError(f"cannot read world file {source}: {e.strerror or e}") from e
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise StoreError(f"{source}: not a text (UTF-8) file: {e}") from e
    return loads_world(text, source)
