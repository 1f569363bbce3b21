"""Duration models: what a skill call takes [s], from measured figures and a route model.

A skill declares its duration model as it declares its conditions (``Skill.duration_s`` and the
``Skill.figures`` it rests on): the figures are a robot's measured :class:`SkillDurations` (set
per robot in robots/profiles.py, with the command that measured them), and the seconds a base
needs from one floor pose to another come from a :class:`RouteModel` handed in by the caller (the
planner never builds one: robots.sim.base.routes.MapRoutes drives the navigation's map).
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from typing import Protocol

from domain.errors import BadInputError
from domain.world.model import World
from domain.world.pose import Pose

Point = tuple[float, float]


class RouteModel(Protocol):
    """The seconds a robot's base needs from one floor pose to another on a world's layout."""

    def drive_s(self, world: World, robot: str, start: Pose, goal: Pose) -> float:
        """Seconds [s] the base of ``robot`` (a world id) moves from ``start`` to ``goal``."""
        ...

    def points(self, world: World, robot: str, start: Pose, goal: Pose) -> list[Point]:
        """The floor points [m] the base passes from ``start`` to ``goal`` (its route's
        corners)."""
        ...


@dataclass(frozen=True)
class SkillDurations:
    """Measured simulated seconds of a robot's skills, the data behind plan durations (action
    costs): the mean ``pick_s`` / ``place_s`` [s] per call from or onto a table, and
    ``pick_platform_s`` / ``place_platform_s`` from or onto the robot's own platform (None: as
    from or onto a table); ``drive_extra_s`` [s] that a drive from a station takes beyond its route estimate
    (mostly the arm's move from where it worked into the transport posture before the base
    moves), ``start_extra_s`` [s] the same for a drive from off any station (the arm from its
    home or transport posture); ``leave_s`` [s] from the start of a drive until the robot is 1 m
    from the dock it leaves (the arm to transport, backing out, turning). ``measured_by``: the
    command (`skillplan bench fleet --backend sim` measures each figure as its steps took it:
    planner/bench/sim/figures.py). Means, not medians: a plan adds the durations along each
    robot's chain of steps, and a skewed figure's median under-estimates the sum."""

    pick_s: float
    place_s: float
    drive_extra_s: float
    measured_by: str
    leave_s: float = 5.0
    start_extra_s: float | None = None  # None: as ``drive_extra_s``
    pick_platform_s: float | None = None  # None: as ``pick_s``
    place_platform_s: float | None = None  # None: as ``place_s``

    def extra_s(self, from_station: bool) -> float:
        """The drive extra [s] of a drive from a station or from off any station."""
        if from_station or self.start_extra_s is None:
            return self.drive_extra_s
        return self.start_extra_s

    def figure(self, name: str) -> float:
        """The measured figure ``name`` [s]; raises BadInputError naming the known ones."""
        if name not in FIGURES:
            raise BadInputError(
                f"no measured duration figure {name!r}; known figures: {', '.join(FIGURES)}"
            )
        value = getattr(self, name)
        return float(getattr(self, _AS[name]) if value is None else value)

    def with_figure(self, name: str, seconds: float) -> SkillDurations:
        """These figures with ``name`` set to ``seconds`` [s] (a measurement's what-if)."""
        self.figure(name)  # a known figure, or BadInputError
        return replace(self, **{name: seconds})  # type: ignore[arg-type]


_AS = {"start_extra_s": "drive_extra_s", "pick_platform_s": "pick_s", "place_platform_s": "place_s"}
"""The figure a figure left unmeasured (None) is taken as."""

FIGURES: tuple[str, ...] = tuple(f.name for f in fields(SkillDurations) if f.name != "measured_by")
"""The names of the measured figures a duration model may rest on."""

ASSUMED = SkillDurations(8.0, 8.0, 1.0, "assumed", 5.0)
"""The figures of a robot nobody measured (tests' and new robots' default)."""
