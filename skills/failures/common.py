"""Failures of any skill: the symbolic backend's reality check, the executor's contact watch."""

from __future__ import annotations

from dataclasses import dataclass

from skills.failures.base import Failure, FailureKind


class StepFailure(FailureKind):
    REALITY_DISAGREES = "reality_disagrees"  # symbolic: a precondition false in the truth
    TOUCHED_ROBOT = "touched_robot"  # the robot touched another robot while it ran the skill

    @property
    def step(self) -> str:
        return _STEPS[self]


_STEPS = {  # StepFailed.step names the skill of a REALITY_DISAGREES
    StepFailure.REALITY_DISAGREES: "symbolic execution",
    StepFailure.TOUCHED_ROBOT: "no contact with another robot",
}


@dataclass(frozen=True)
class StepFailed(Failure):
    """A ``skill`` of ``robot`` that failed whatever its steps; ``unmet``: the preconditions
    false in reality (REALITY_DISAGREES), as atoms."""

    kind: StepFailure
    skill: str
    robot: str
    unmet: tuple[str, ...] = ()

    @property
    def step(self) -> str:
        if self.kind is StepFailure.REALITY_DISAGREES:
            return f"{self.skill} (symbolic)"
        return self.kind.step

    @property
    def message(self) -> str:
        if self.kind is StepFailure.REALITY_DISAGREES:
            return "reality disagrees: " + ", ".join(self.unmet)
        return f"{self.robot} touched another robot"
