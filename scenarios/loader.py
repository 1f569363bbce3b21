"""Scenario files (TOML) -> World.

A scenario is a bundled name (``rotor_press``) or a path to a TOML file. Robot models are given by
the caller (hardware-free :class:`~domain.world.entities.RobotModel` data, keyed by model name), since
scenarios know nothing of robots/.
"""

from __future__ import annotations

import logging
import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from domain.errors import WorldError
from domain.world.entities import (
    Obstacle,
    OnSurface,
    Robot,
    RobotModel,
    Station,
    Surface,
    WorldObject,
)
from domain.world.model import World
from domain.world.pose import Pose
from scenarios.checks import check_world, heavy_objects
from scenarios.errors import ScenarioError
from scenarios.schema import ObjectSpec, RobotSpec, ScenarioFile, parse_scenario_file

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Scenario:
    name: str
    description: str
    source: str
    world: World
    warnings: tuple[str, ...] = ()  # load-time messages (e.g. an object no robot lifts)


def bundled() -> dict[str, str]:
    """Bundled scenario names -> one-line descriptions."""
    out: dict[str, str] = {}
    for entry in sorted(resources.files("scenarios").joinpath("bundled").iterdir(), key=str):
        if entry.name.endswith(".toml"):
            data = tomllib.loads(entry.read_text(encoding="utf-8"))
            out[entry.name[:-5]] = str(data.get("scenario", {}).get("description", ""))
    return out


def is_bundled_name(source: str) -> bool:
    """Whether ``source`` names a bundled scenario (else it is a path to a TOML file)."""
    return not source.endswith(".toml") and "/" not in source


def scenario_ref(source: str) -> str:
    """The scenario as a run records it: a bundled name as is, a file as an absolute path (so
    that a run resumed from another folder finds it)."""
    return source if is_bundled_name(source) else str(Path(source).resolve())


def _read(source: str | Path) -> tuple[str, str]:
    """(display name, TOML text) for a bundled name or a file path."""
    text_source = str(source)
    if is_bundled_name(text_source):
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
    spec = parse_scenario_file(data, name)
    world = World(spec.scenario.name or Path(name).stem)
    if spec.scenario.floor is not None:
        world.floor = spec.scenario.floor
    try:
        _fill(world, name, spec, models)
    except WorldError as e:
        raise ScenarioError(f"{name}: {e}") from e
    check_world(world, name, models)
    warnings = tuple(heavy_objects(world, name, models))
    for w in warnings:
        log.warning("%s", w)
    return Scenario(world.name, spec.scenario.description, name, world, warnings)


def load_world(source: str | Path, models: Mapping[str, RobotModel]) -> World:
    return load_scenario(source, models).world


def _pose2d(xy_yaw: tuple[float, float, float], z: float = 0.0) -> Pose:
    """[x, y, yaw_deg] -> a pose at height ``z``."""
    x, y, yaw = xy_yaw
    return Pose.from_xyz_yaw(x, y, z, math.radians(yaw))


def _fill(world: World, name: str, spec: ScenarioFile, models: Mapping[str, RobotModel]) -> None:
    for s in spec.stations:
        world.add_station(Station(s.id, s.label or s.id, _pose2d(s.pose)))
    for i, r in enumerate(spec.robots):
        _add_robot(world, f"{name}: robots[{i}]", r, models)
    for t in spec.surfaces:
        origin = _pose2d(t.origin, t.height)
        world.add_surface(
            Surface(t.id, t.label or t.id, t.kind, t.size, t.height, origin, t.station)
        )
    for o in spec.obstacles:
        world.add_obstacle(Obstacle(o.id, o.label or o.id, o.size, _pose2d(o.pose)))
    for i, obj in enumerate(spec.objects):
        _add_object(world, f"{name}: objects[{i}]", obj)


def _add_robot(world: World, where: str, r: RobotSpec, models: Mapping[str, RobotModel]) -> None:
    if r.model not in models:
        raise ScenarioError(
            f"{where}.model: expected one of {', '.join(sorted(models))}, found {r.model!r}"
        )
    model = models[r.model]
    if r.station is not None:
        pose = model.base_at(world.station(r.station).pose)
    elif r.start is not None:
        pose = _pose2d(r.start)
    else:
        raise ScenarioError(f"{where}: expected 'start' or 'station', found neither")
    robot = Robot(r.id, r.label or r.id, model.name, model.capabilities, pose, r.station)
    world.add_robot(robot)
    if r.platform is not None:
        add_platform(world, r.id, model, r.platform.id, r.platform.label)


def add_platform(world: World, robot_id: str, model: RobotModel, sid: str, label: str) -> None:
    """Give a robot the platform surface its model carries."""
    if model.platform is None:
        raise ScenarioError(f"robot {robot_id!r} (model {model.name!r}) carries no platform")
    p = model.platform
    world.add_surface(Surface(sid, label, "platform", p.size, 0.0, p.origin, carried_by=robot_id))


def _add_object(world: World, where: str, o: ObjectSpec) -> None:
    surface = world.surface(o.on)
    x, y, yaw = o.at
    if not surface.contains(x, y):
        raise ScenarioError(
            f"{where}.at: expected a point on {surface.id!r} "
            f"(0..{surface.size[0]} x 0..{surface.size[1]} m), found ({x}, {y})"
        )
    local = Pose.from_xyz_yaw(x, y, o.size[2] / 2, math.radians(yaw))
    obj = WorldObject(o.id, o.label or o.id, o.kind, o.size, o.mass, OnSurface(surface.id, local))
    world.add_object(obj)
