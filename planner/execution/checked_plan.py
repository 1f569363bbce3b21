"""A plan made after the feasibility check: the plan, and what the check ruled out."""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

from domain.world.model import World
from planner.execution.feasibility import Feasibility
from planner.planning import PlanResult


@dataclass(frozen=True)
class RuledOut:
    """A pick or place the check found one robot cannot do, and why."""

    robot: str
    target: str  # an object id (a pick) or a surface id (a place)
    kind: str  # "object" or "surface"
    reason: str  # e.g. "no IK", "0.93 m high, 0.43 m deep", "1.80 kg, over its 1.50 kg payload"

    def to_json(self) -> dict[str, str]:
        return {"robot": self.robot, self.kind: self.target, "reason": self.reason}


@dataclass(frozen=True)
class CheckedPlan(PlanResult):
    """The :class:`PlanResult` of ``Session.plan``: ``geometry`` says whether the check asked
    the robots' geometry (IK and sight on the scene) or only the models' numbers (payload,
    gripper opening, reach shell); ``ruled_out`` what it ruled out for the acting robots."""

    geometry: bool = False
    ruled_out: tuple[RuledOut, ...] = ()

    @classmethod
    def of(
        cls, result: PlanResult, world: World, check: Feasibility, told: list[str]
    ) -> CheckedPlan:
        """``result`` with what ``check`` (applied to ``world``) ruled out; when the goal is not
        solved, the message starts with ``told`` (what no acting robot can do for the goal)."""
        base: dict[str, Any] = {f.name: getattr(result, f.name) for f in fields(PlanResult)}
        if not result.solved and told:
            base["message"] = "; ".join([*sorted(told), result.message])
        out = tuple(
            RuledOut(v.robot, v.target, "object" if v.target in world.objects else "surface", v.why)
            for v in check.ruled_out
        )
        return cls(**base, geometry=check.geometric, ruled_out=out)

    def to_json(self) -> dict[str, object]:
        """``skillplan plan --json``: the plan's fields, ``geometry`` and ``ruled_out``."""
        return {
            **super().to_json(),
            "geometry": self.geometry,
            "ruled_out": [r.to_json() for r in self.ruled_out],
        }
