"""Scenario files (TOML) -> World.

A scenario is a bundled name (``rotor_press``) or a path to a TOML file. Robot models are given by
the caller (hardware-free :class:`~domain.entities.RobotModel` data, keyed by model name), since
scenarios know nothing of robots/.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from domain.entities import Obstacle, OnSurface, Robot, RobotModel, Station, Surface, WorldObject
from domain.errors import WorldError
from domain.pose import Pose
from domain.world import World
from scenarios.checks import check_world
from scenarios.errors import ScenarioError
from scenarios.schema import Table, tables

_TOP_KEYS = {"scenario", "stations", "surfaces", "obstacles", "robots", "objects"}


@dataclass(frozen=True)
class Scenario:
    name: str
    description: str
    source: str
    world: World


def bundled() -> dict[str, str]:
    """Bundled scenario names -> one-line descriptions."""
    out: dict[str, str] = {}
    for entry in sorted(resources.files("scenarios").joinpath("bundled").iterdir(), key=str):
        if entry.name.endswith(".toml"):
            data = tomllib.loads(entry.read_text(encoding="utf-8"))
            out[entry.name[:-5]] = str(data.get("scenario", {}).get("description", ""))
    return out


def _read(source: str | Path) -> tuple[str, str]:
    """(display name, TOML text) for a bundled name or a file path."""
    text_source = str(source)
    if not text_source.endswith(".toml") and "/" not in text_source:
        names = bundled()
        if text_source not in names:
            raise ScenarioError(
                f"unknown scenario {text_source!r}. Bundled scenarios: {', '.join(names)}; "
                "or give a path to a .toml file"
            )
        res = resources.files("scenarios").joinpath("bundled", f"{text_source}.toml")
        return text_source, res.read_text(encoding="utf-8")
    path = Path(text_source)
    if not path.is_file():
        raise ScenarioError(f"scenario file {path} does not exist")
    try:
        return str(path), path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise ScenarioError(f"scenario file {path} cannot be read: {e}") from e


def load_scenario(source: str | Path, models: Mapping[str, RobotModel]) -> Scenario:
    name, text = _read(source)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ScenarioError(f"{name}: not valid TOML: {e}") from e
    extra = sorted(set(data) - _TOP_KEYS)
    if extra:
        raise ScenarioError(
            f"{name}: unknown top-level key {extra[0]!r}; allowed: {', '.join(sorted(_TOP_KEYS))}"
        )
    head = Table(name, "scenario", data.get("scenario", {}))
    head.check_keys({"name", "description", "floor"})
    world = World(head.text("name", Path(name).stem))
    if "floor" in head.data:
        world.floor = head.numbers("floor", 2, positive=True)  # type: ignore[assignment]
    try:
        _fill(world, name, data, models)
    except WorldError as e:
        raise ScenarioError(f"{name}: {e}") from e
    check_world(world, name, models)
    return Scenario(world.name, str(head.data.get("description", "")), name, world)


def load_world(source: str | Path, models: Mapping[str, RobotModel]) -> World:
    return load_scenario(source, models).world


def _fill(world: World, name: str, data: dict, models: Mapping[str, RobotModel]) -> None:
    for t in tables(name, data, "stations", required=True):
        t.check_keys({"id", "label", "pose"})
        world.add_station(Station(t.text("id"), t.text("label", t.text("id")), t.pose2d("pose")))
    for t in tables(name, data, "robots", required=True):
        _add_robot(world, t, models)
    for t in tables(name, data, "surfaces", required=True):
        _add_surface(world, t)
    for t in tables(name, data, "obstacles", required=False):
        t.check_keys({"id", "label", "size", "pose"})
        size = t.numbers("size", 3, positive=True)
        world.add_obstacle(
            Obstacle(t.text("id"), t.text("label", t.text("id")), size, t.pose2d("pose"))  # type: ignore[arg-type]
        )
    for t in tables(name, data, "objects", required=False):
        _add_object(world, t)


def _add_robot(world: World, t: Table, models: Mapping[str, RobotModel]) -> None:
    t.check_keys({"id", "label", "model", "start", "station", "platform"})
    model_name = t.text("model")
    if model_name not in models:
        raise ScenarioError(
            f"{t.source}: {t.where}.model: expected one of {', '.join(sorted(models))}, "
            f"found {model_name!r}"
        )
    model = models[model_name]
    station = t.optional_text("station")
    if station is not None:
        pose = model.base_at(world.station(station).pose)
    elif "start" in t.data:
        pose = t.pose2d("start")
    else:
        raise ScenarioError(f"{t.source}: {t.where}: expected 'start' or 'station', found neither")
    rid = t.text("id")
    world.add_robot(Robot(rid, t.text("label", rid), model.name, model.capabilities, pose, station))
    platform = t.sub("platform")
    if platform is not None:
        add_platform(world, rid, model, platform.text("id"), platform.text("label", "platform"))


def add_platform(world: World, robot_id: str, model: RobotModel, sid: str, label: str) -> None:
    """Give a robot the platform surface its model carries."""
    if model.platform is None:
        raise ScenarioError(f"robot {robot_id!r} (model {model.name!r}) carries no platform")
    p = model.platform
    world.add_surface(Surface(sid, label, "platform", p.size, 0.0, p.origin, carried_by=robot_id))


def _add_surface(world: World, t: Table) -> None:
    t.check_keys({"id", "label", "kind", "size", "height", "origin", "station"})
    size = t.numbers("size", 2, positive=True)
    height = t.number("height", positive=True)
    o = t.pose2d("origin")
    origin = Pose((o.position[0], o.position[1], height), o.quat)
    sid = t.text("id")
    surface = Surface(
        sid,
        t.text("label", sid),
        t.text("kind", "table"),
        (size[0], size[1]),
        height,
        origin,
        t.text("station"),
    )
    world.add_surface(surface)


def _add_object(world: World, t: Table) -> None:
    t.check_keys({"id", "label", "kind", "size", "mass", "on", "at"})
    size = t.numbers("size", 3, positive=True)
    surface = world.surface(t.text("on"))
    x, y, yaw = t.numbers("at", 3)
    if not surface.contains(x, y):
        raise ScenarioError(
            f"{t.source}: {t.where}.at: expected a point on {surface.id!r} "
            f"(0..{surface.size[0]} x 0..{surface.size[1]} m), found ({x}, {y})"
        )
    local = Pose.from_xyz_yaw(x, y, size[2] / 2, math.radians(yaw))
    oid = t.text("id")
    obj = WorldObject(
        oid,
        t.text("label", oid),
        t.text("kind", "box"),
        size,  # type: ignore[arg-type]
        t.number("mass", positive=True),
        OnSurface(surface.id, local),
    )
    world.add_object(obj)
