"""Scenario + robot choice -> the world a command works on, and the robot profiles it needs.

``--robot NAME`` either names a robot of the scenario (only it may act) or a robot model that
takes the place and start pose of a single-robot scenario's robot (``rotor_press --robot pr2``).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from domain.entities import Robot
from domain.errors import BadInputError
from domain.world import World
from robots.profiles import PROFILES
from scenarios.loader import Scenario, add_platform, load_scenario
from skills.profile import RobotProfile

SKILL_PROFILES: dict[str, RobotProfile] = {name: p.skill for name, p in PROFILES.items()}
MODELS = {name: p.model for name, p in SKILL_PROFILES.items()}


@dataclass(frozen=True)
class Session:
    scenario: Scenario
    world: World
    robots: tuple[str, ...] | None  # the robots that may act (None: all)

    @property
    def profiles(self) -> dict[str, RobotProfile]:
        return SKILL_PROFILES


def open_session(source: str | Path, robot: str | None = None) -> Session:
    scenario = load_scenario(source, MODELS)
    world = scenario.world.copy()
    if robot is None:
        return Session(scenario, world, None)
    return Session(scenario, world, choose_robot(world, robot))


def load_scenario_world(source: str | Path, robot: str | None = None) -> World:
    """The world of a scenario with the ``--robot`` choice applied."""
    return open_session(source, robot).world


def choose_robot(world: World, name: str) -> tuple[str, ...]:
    """Apply ``--robot NAME`` to ``world`` (in place); returns the acting robots."""
    key = name.strip().lower()
    for r in world.robots.values():
        if key in (r.id.lower(), r.label.lower()):
            return (r.id,)
    if key in PROFILES:
        same = [r for r in world.robots.values() if r.model == key]
        if same:
            return tuple(r.id for r in same)
        if len(world.robots) == 1:
            return (port(world, next(iter(world.robots.values())), key),)
        raise BadInputError(
            f"--robot {name!r}: this scenario has several robots and none is a {key}; "
            f"choose one of {', '.join(sorted(world.robots))}"
        )
    known = sorted({*world.robots, *PROFILES})
    raise BadInputError(
        f"--robot {name!r} is neither a robot of this scenario nor a robot model; choose one of {', '.join(known)}"
    )


def port(world: World, old: Robot, model_name: str) -> str:
    """Replace ``old`` by a robot of another model at the same start pose or station."""
    model = MODELS[model_name]
    platform = world.platform_of(old.id)
    if platform is not None:
        world.remove_surface(platform.id)
    if world.held_by(old.id) is not None:
        raise BadInputError(f"robot {old.id!r} holds an object; it cannot be replaced")
    pose = old.pose
    if old.station is not None:
        pose = model.base_at(world.station(old.station).pose)
    new = Robot(model.name, model.label, model.name, model.capabilities, pose, old.station)
    del world.robots[old.id]
    world.robots[new.id] = new
    if model.platform is not None and platform is not None:
        add_platform(world, new.id, model, platform.id, platform.label)
    return new.id
