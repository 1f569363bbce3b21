"""The port the dispatcher (:mod:`planner.execution.dispatch`) runs plans through; the executor
implements it, as it implements recovery's ``StepRunner``."""

from __future__ import annotations

from typing import Protocol

from domain.world.model import World
from skills.context import Backend, Guard, SkillContext
from skills.durations import RouteModel
from skills.results import SkillCall, SkillResult


class StepHost(Protocol):
    """What the dispatcher needs of the executor (as recovery's ``StepRunner``): the belief to
    read, the backend's clock, skill contexts, the progress callback, the trace, the commit of
    a finished step and the localisation of a robot."""

    world: World  # the robots' belief: read here, never written
    backend: Backend
    routes: RouteModel  # what planning times drives with

    def context(self, robot: str, attempt: int = 0, guard: Guard | None = None) -> SkillContext:
        """The context a skill of ``robot`` runs in (``attempt``: which alternative)."""
        ...

    def announce(self, k: int, n: int, call: SkillCall, elapsed_s: float) -> None:
        """Step ``k`` of ``n`` is about to start; an exception (a stop) keeps it from it."""
        ...

    def record(self, event: str, **fields: object) -> None:
        """Write a trace event."""
        ...

    def commit_step(
        self,
        outcome: SkillResult,
        attempt: int,
        began: float,
        start_s: float | None = None,
        end_s: float | None = None,
    ) -> None:
        """Record a finished step and commit it (world + journal + trace)."""
        ...

    def localise(self, robot: str, station: str) -> None:
        """Commit to the belief what ``robot``'s sensing says of where it is, once it has
        driven away from ``station`` (sim)."""
        ...
