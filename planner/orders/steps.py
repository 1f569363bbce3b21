"""What a fleet is given and shows: arrivals of orders on its clock, and its steps for a Gantt."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from skills.results import SkillCall


@dataclass(frozen=True)
class Arrival:
    """An order that arrives at ``at_s`` on the fleet's clock (:meth:`Fleet.run_until_idle`)."""

    at_s: float
    goal: str
    priority: int = 0
    robot: str | None = None
    deadline_s: float | None = None
    cancel: str | None = None  # not an order: the cancel of this order id


@dataclass(frozen=True)
class StepRow:
    """One step on the Gantt: robot, skill, the orders it serves, start and end [s on the
    fleet's clock], state (done, failed, running, planned)."""

    robot: str
    skill: str
    orders: tuple[str, ...]
    start_s: float
    end_s: float
    state: str

    @classmethod
    def of(
        cls, call: SkillCall, serves: Sequence[str], start: float, end: float, state: str
    ) -> StepRow:
        return cls(str(call.binding.get("robot")), call.skill, tuple(serves), start, end, state)

    def to_json(self) -> dict[str, object]:
        return {
            "robot": self.robot,
            "skill": self.skill,
            "orders": list(self.orders),
            "start_s": round(self.start_s, 3),
            "end_s": round(self.end_s, 3),
            "state": self.state,
        }


@dataclass
class RunningPlan:
    """The plan being run: when it started on the fleet's clock, what each step serves."""

    calls: tuple[SkillCall, ...]
    serves: list[tuple[str, ...]]
    base_s: float
    times: list[tuple[float, float, str]]  # per step: planned start, end [s from base], robot
    started: set[int] = field(default_factory=set)

    def rest(self) -> tuple[SkillCall, ...]:
        """The steps not started yet (the next plan's warm start)."""
        return tuple(c for i, c in enumerate(self.calls) if i not in self.started)

    def rows(self) -> list[dict[str, object]]:
        """The Gantt rows of the steps not started (``planned``)."""
        return [
            StepRow.of(call, self.serves[i], self.base_s + s, self.base_s + e, "planned").to_json()
            for i, (call, (s, e, _)) in enumerate(zip(self.calls, self.times, strict=True))
            if i not in self.started
        ]
