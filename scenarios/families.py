"""Benchmark families: an explicit registry of generated robot-logistics problem families.

Each family fixes the robot models that act (and so the capability set, which shapes the
exported domain); a size is (stations, objects, goals). Every instance is solvable by
construction (see :func:`scenarios.generators.logistics`) unless ``unsolvable`` is set: then an
extra Little Helper that may not act stands idle and the last goal asks for an object on its
platform, which no acting robot can place on (a robot only places on its own platform).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from domain.world.entities import Robot, RobotModel
from domain.world.model import World
from domain.world.pose import Pose
from scenarios.errors import ScenarioError
from scenarios.generators import Generated, logistics
from scenarios.loader import add_platform

IDLE = "idle_helper"
"""The id of the robot that may not act in an unsolvable instance."""


@dataclass(frozen=True)
class Size:
    """A problem size: stations (a table each), objects (boxes) and goals ("box on table")."""

    stations: int
    objects: int
    goals: int

    @property
    def tag(self) -> str:
        return f"{self.stations}x{self.objects}x{self.goals}"


@dataclass(frozen=True)
class Family:
    """A problem family: the robot models that act, in order (one robot each)."""

    name: str
    robots: tuple[str, ...]
    doc: str


@dataclass(frozen=True)
class Instance:
    """A generated problem: the world, the goal text, the robots that may act (None: all),
    whether it is solvable by construction, and the parameters that rebuild it."""

    world: World
    goal: str
    acting: tuple[str, ...] | None
    solvable: bool
    params: dict[str, object]


FAMILIES: dict[str, Family] = {
    f.name: f
    for f in (
        Family("logistics", ("little_helper",), "one Little Helper (drives empty, platform)"),
        Family("multi-robot", ("little_helper", "pr2"), "a Little Helper and a PR2 (mixed)"),
        Family("pr2", ("pr2",), "one PR2 (drives holding, no platform)"),
    )
}

DEFAULT_SPEC = "3x5x2,4x8x3,6x12x4,8x20x5,10x30x6,12x40x8,16x70x12"
"""The default sizes of a suite (stations x objects x goals, comma-separated)."""


def family(name: str) -> Family:
    if name not in FAMILIES:
        raise ScenarioError(f"unknown family {name!r}; choose one of {', '.join(FAMILIES)}")
    return FAMILIES[name]


def parse_spec(spec: str) -> tuple[Size, ...]:
    """Sizes from a SPEC like ``"3x5x2,8x20x5"`` (stations x objects x goals per size)."""
    sizes = []
    for part in spec.split(","):
        fields = part.strip().lower().split("x")
        if len(fields) != 3 or not all(f.isdigit() for f in fields):
            raise ScenarioError(
                f"bad size {part.strip()!r} in {spec!r}: expected STATIONSxOBJECTSxGOALS "
                "(e.g. 3x5x2), comma-separated"
            )
        size = Size(*(int(f) for f in fields))
        if size.stations < 2 or size.goals < 1 or size.goals > size.objects:
            raise ScenarioError(
                f"bad size {size.tag!r}: need at least 2 stations and 1 <= goals <= objects"
            )
        sizes.append(size)
    return tuple(sizes)


def generate(
    name: str,
    size: Size,
    models: Mapping[str, RobotModel],
    seed: int = 0,
    unsolvable: bool = False,
) -> Instance:
    """An instance of family ``name`` at ``size``; reproducible from (name, size, seed, unsolvable)."""
    fam = family(name)
    try:
        gen = logistics(size.stations, size.objects, size.goals, models, fam.robots, seed)
    except ValueError as e:
        raise ScenarioError(f"family {name!r} size {size.tag!r}: {e}") from e
    params: dict[str, object] = {
        **gen.params,
        "family": name,
        "size": size.tag,
        "unsolvable": unsolvable,
    }
    if not unsolvable:
        return Instance(gen.world, gen.goal, None, True, params)
    return _unsolvable(gen, models, params)


def _unsolvable(gen: Generated, models: Mapping[str, RobotModel], params: dict) -> Instance:
    """Add an idle Little Helper and retarget the last goal to its platform."""
    world = gen.world
    acting = tuple(sorted(world.robots))
    model = models["little_helper"]
    pose = Pose.from_xyz_yaw(0.8, 0.8 + 1.5 * len(acting), 0.0)
    world.add_robot(Robot(IDLE, "idle helper", model.name, model.capabilities, pose))
    add_platform(world, IDLE, model, f"{IDLE}_platform", "idle helper platform")
    clauses = gen.goal.split(" and ")
    obj = clauses[-1].split(" on ")[0]
    clauses[-1] = f"{obj} on {IDLE}_platform"
    return Instance(world, " and ".join(clauses), acting, False, params)
