"""The one door to the skills' duration models for the fleet model (cached per binding)."""

from __future__ import annotations

from collections.abc import Mapping

from domain.pddl.export import PlannedAction
from domain.world.model import World
from planner.planning.costs import duration_s


class Durations:
    """Estimated seconds [s] of planned actions from ``world`` (the plan's initial world)."""

    def __init__(self, world: World) -> None:
        self.world = world
        self._cache: dict[tuple[str, tuple[tuple[str, str], ...]], float] = {}

    def of(self, skill: str, binding: Mapping[str, str]) -> float:
        """Seconds [s] of ``skill`` with ``binding`` (world ids)."""
        key = (skill, tuple(sorted(binding.items())))
        if key not in self._cache:
            self._cache[key] = duration_s(self.world, skill, binding)
        return self._cache[key]

    def action(self, action: PlannedAction) -> float:
        """Seconds [s] of one planned action."""
        return self.of(action.schema.skill, action.binding)
