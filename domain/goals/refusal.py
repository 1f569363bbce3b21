"""Why a goal cannot be met, as a value: the clause, the cause, the reason and the way out.

Made before any search: capacity by counting (domain/goals/capacity.py), reach by the relaxed
reachability check of planner/planning/reachability.py. A contradiction within the goal is a
:class:`~domain.errors.GoalError` at parse time (domain/goals/check.py); :data:`Cause` names it
too, for the relaxed check's own contradictions (a count no reachable choice meets).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum


class Cause(Enum):
    CAPACITY = "capacity"
    REACH = "reach"
    CONTRADICTION = "contradiction"


@dataclass(frozen=True)
class Refusal:
    """``clause`` (as the goal says it) cannot hold: ``reason``; ``way_out``: what would make
    the goal solvable."""

    clause: str
    cause: Cause
    reason: str
    way_out: str

    def __str__(self) -> str:
        return f"{self.clause!r} cannot be met ({self.cause.value}): {self.reason}. {self.way_out}"

    def to_json(self) -> dict[str, str]:
        return {
            "clause": self.clause,
            "cause": self.cause.value,
            "reason": self.reason,
            "way_out": self.way_out,
        }
