"""Outcomes of skills as values: which condition or step failed, and why."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import Enum
from typing import Any

from skills.failures.base import Failure


@dataclass(frozen=True)
class SkillCall:
    """A skill with bound arguments. ``schema`` names the symbolic variant (PDDL action)."""

    skill: str
    schema: str
    args: tuple[tuple[str, Any], ...]

    @staticmethod
    def make(skill: str, schema: str, args: Mapping[str, Any]) -> SkillCall:
        return SkillCall(skill, schema, tuple(args.items()))

    @property
    def binding(self) -> dict[str, Any]:
        return dict(self.args)

    def to_json(self) -> dict[str, Any]:
        return {"skill": self.skill, "args": self.binding}

    def __str__(self) -> str:
        inner = ", ".join(f"{k}={_fmt(v)}" for k, v in self.args)
        return f"{self.skill}({inner})"


def _fmt(v: Any) -> str:
    return f"{v:.3f}" if isinstance(v, float) else str(v)


class Outcome(Enum):
    SUCCEEDED = "succeeded"
    PRECONDITION_FAILED = "precondition_failed"
    EXECUTION_FAILED = "execution_failed"
    POSTCONDITION_FAILED = "postcondition_failed"


@dataclass(frozen=True)
class ConditionResult:
    """One condition checked: ``name`` (the paper's wording), ``expr`` (the literal or check),
    ``ok`` whether it held, ``detail`` what was observed when it did not."""

    name: str
    expr: str
    ok: bool
    detail: str = ""

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"name": self.name, "expr": self.expr, "ok": self.ok}
        if self.detail:
            out["detail"] = self.detail
        return out


@dataclass(frozen=True)
class StepOutcome:
    """How an execution ended: ``failure`` says how it failed (None: it did not)."""

    failure: Failure | None = None

    @property
    def ok(self) -> bool:
        return self.failure is None

    @property
    def failed_step(self) -> str | None:
        """The primitive step that failed (made from the failure)."""
        return None if self.failure is None else self.failure.step

    @property
    def reason(self) -> str:
        """Why, for a person (made from the failure)."""
        return "" if self.failure is None else self.failure.message


@dataclass(frozen=True)
class SkillResult:
    call: SkillCall
    outcome: Outcome
    preconditions: tuple[ConditionResult, ...] = ()
    postconditions: tuple[ConditionResult, ...] = ()
    failure: Failure | None = None  # how the execution failed (EXECUTION_FAILED)
    duration_s: float = 0.0
    sim_time_s: float = 0.0
    notes: tuple[str, ...] = field(default=())

    @property
    def ok(self) -> bool:
        return self.outcome is Outcome.SUCCEEDED

    @property
    def failed_step(self) -> str | None:
        """The primitive step that failed (made from the failure)."""
        return None if self.failure is None else self.failure.step

    @property
    def reason(self) -> str:
        """Why the execution failed, for a person (made from the failure)."""
        return "" if self.failure is None else self.failure.message

    @property
    def signature(self) -> tuple[object, ...]:
        """What makes two failures the same failure: the call, the outcome, the failure's kind
        and step, the names of the conditions that failed (no measurement, no message)."""
        kind = None if self.failure is None else (self.failure.kind, self.failure.step)
        return (self.call, self.outcome, kind, tuple(c.name for c in self.failed_conditions))

    @property
    def failed_conditions(self) -> tuple[ConditionResult, ...]:
        return tuple(c for c in (*self.preconditions, *self.postconditions) if not c.ok)

    def describe(self) -> str:
        """One line a person reads: what failed and why."""
        if self.ok:
            return f"{self.call}: succeeded"
        if self.outcome is Outcome.EXECUTION_FAILED:
            return f"{self.call}: step '{self.failed_step}' failed: {self.reason}"
        kind = "precondition" if self.outcome is Outcome.PRECONDITION_FAILED else "postcondition"
        parts = [
            f"'{c.name}' ({c.expr}){': ' + c.detail if c.detail else ''}"
            for c in self.failed_conditions
        ]
        return f"{self.call}: {kind} failed: " + "; ".join(parts)

    def to_json(self) -> dict[str, Any]:
        return {
            "skill": self.call.skill,
            "schema": self.call.schema,
            "args": self.call.binding,
            "outcome": self.outcome.value,
            "preconditions": [c.to_json() for c in self.preconditions],
            "postconditions": [c.to_json() for c in self.postconditions],
            "failed_step": self.failed_step,
            "reason": self.reason,
            "kind": None if self.failure is None else self.failure.kind.value,
            "failure": None if self.failure is None else self.failure.to_json(),
            "duration_s": round(self.duration_s, 6),
            "sim_time_s": round(self.sim_time_s, 4),
        }
