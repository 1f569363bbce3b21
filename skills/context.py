"""What a running skill sees: the world model, its robot, the robot's profile and the backend."""

from __future__ import annotations

import random
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Literal, Protocol

from domain.actions import ActionSchema
from domain.world.model import World
from skills.faults import Disturbance, FaultJournal
from skills.primitives import Primitives
from skills.profile import RobotProfile
from skills.results import SkillCall, StepOutcome

Phase = Literal["pre", "post"]


class Executable(Protocol):
    """What a backend needs of a skill (:class:`skills.skill.Skill`): a declared schema by name
    (its effects) and its execution."""

    def schema(self, name: str) -> ActionSchema: ...

    def execute(self, ctx: SkillContext, call: SkillCall) -> StepOutcome: ...


class Backend(Protocol):
    """An execution backend: ``sim`` (MuJoCo physics, real primitives) or ``symbolic`` (applies
    declared effects, no physics). Both inject faults by seed and by name."""

    name: str
    profiles: Mapping[str, RobotProfile]  # by robot model name
    step: int  # the run's steps started so far (as ``KIND@STEP`` counts them)
    journal: FaultJournal  # a fault is written here before it changes the truth

    def primitives(self, robot_id: str) -> Primitives:
        """The robot's primitives (raises for backends without hardware)."""
        ...

    def perceive(self, ctx: SkillContext, call: SkillCall, phase: Phase) -> None:
        """Update ``ctx.world`` from the robot's sensing before checking conditions."""
        ...

    def execute(self, skill: Executable, ctx: SkillContext, call: SkillCall) -> StepOutcome:
        """Carry the call out (sim: ``skill.execute``; symbolic: the declared effects)."""
        ...

    def sim_time(self) -> float:
        """Simulated time so far [s] (0 for symbolic)."""
        ...

    def drain_events(self) -> list[str]:
        """What happened outside the robot's control since the last call (injected faults)
        while no run's :attr:`journal` was set."""
        ...

    def reapply(self, d: Disturbance) -> None:
        """Make a lasting disturbance's change to the truth again (a resume)."""
        ...

    def close(self) -> None:
        """Finish recordings and release resources."""
        ...


class Guard(Protocol):
    """A precondition the executor lets a skill wait for (``Skill.guards``): another robot is
    about to make it true (a drive into a station the robot there is about to leave)."""

    timeout_s: float  # how long the skill waits at most [s]

    @property
    def ways_out(self) -> tuple[tuple[tuple[float, float], tuple[float, float]], ...]:
        """The ways the robots it waits for leave by, to keep off: segments of floor points [m]."""
        ...

    def released(self) -> bool | None:
        """True: it holds now, go on; False: not yet; None: it will not (stop waiting)."""
        ...


@dataclass
class SkillContext:
    world: World  # the robot's world model (belief), updated from sensing
    robot: str
    profile: RobotProfile
    backend: Backend
    rng: random.Random = field(default_factory=lambda: random.Random(0))
    attempt: int = 0  # > 0: an earlier attempt failed the same way; take the next alternative
    guard: Guard | None = None  # the executor releases the skill's guards (see Guard)

    @property
    def primitives(self) -> Primitives:
        return self.backend.primitives(self.robot)
