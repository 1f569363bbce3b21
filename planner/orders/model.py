"""Orders as values: an order's state, the order itself and the events of its life.

An order is one goal given to a long-lived fleet (:mod:`planner.orders.fleet`) while its robots
work. Its life: ``queued`` (accepted, not yet in a plan) -> ``planned`` (in the plan the fleet
runs, with an estimated finish ``eta_s``) -> ``running`` (a step serving it has started) ->
``done`` | ``failed`` (``reason``) | ``cancelled`` (``reason``; ``put_down``: where the object a
robot held for it was left). Every change is an :class:`OrderEvent`. Times are on the fleet's
simulated clock [s].
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from enum import StrEnum
from typing import Any


class OrderState(StrEnum):
    QUEUED = "queued"
    PLANNED = "planned"
    RUNNING = "running"
    DONE = "done"
    FAILED = "failed"
    CANCELLED = "cancelled"

    @property
    def final(self) -> bool:
        """Whether the order's life is over (done, failed or cancelled)."""
        return self in FINAL


FINAL = frozenset({OrderState.DONE, OrderState.FAILED, OrderState.CANCELLED})


@dataclass(frozen=True)
class Order:
    """One order. id: ``o1``, ``o2``, ... in submission order; goal: the text as given;
    priority: higher first (default 0); robot: the robot it is addressed to (None: any);
    deadline_s: finish within this long after submission [s] (None: no deadline); submitted_s,
    started_s, finished_s, eta_s: on the fleet's clock [s]; reason: why it failed or was
    cancelled; put_down: the surface a cancelled order's held object was left on."""

    id: str
    goal: str
    priority: int = 0
    robot: str | None = None
    deadline_s: float | None = None
    state: OrderState = OrderState.QUEUED
    submitted_s: float = 0.0
    eta_s: float | None = None
    started_s: float | None = None
    finished_s: float | None = None
    reason: str | None = None
    put_down: str | None = None

    @property
    def number(self) -> int:
        """The order's number (``o12`` -> 12): submission order."""
        return int(self.id[1:])

    @property
    def due_s(self) -> float | None:
        """The deadline on the fleet's clock [s] (None: no deadline)."""
        return None if self.deadline_s is None else self.submitted_s + self.deadline_s

    @property
    def latency_s(self) -> float | None:
        """Submission to finish [s] (None while not finished)."""
        return None if self.finished_s is None else self.finished_s - self.submitted_s

    def changed(self, **changes: Any) -> Order:
        return replace(self, **changes)

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, OrderState):
                value = value.value
            elif isinstance(value, float):
                value = round(value, 3)
            out[f.name] = value
        return out

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> Order:
        """The order :meth:`to_json` wrote (the world store's order log)."""
        known = {f.name for f in fields(cls)}
        values = {k: v for k, v in data.items() if k in known}
        values["state"] = OrderState(values.get("state", "queued"))
        return cls(**values)


@dataclass(frozen=True)
class OrderEvent:
    """The ``index``-th change of the fleet's orders (0, 1, ...): order ``order`` entered
    ``state`` at ``t_s`` on the fleet's clock; detail: what happened (the ETA, the reason)."""

    index: int
    order: str
    state: OrderState
    t_s: float
    detail: str = ""

    def to_json(self) -> dict[str, Any]:
        return {
            "index": self.index,
            "order": self.order,
            "state": self.state.value,
            "t_s": round(self.t_s, 3),
            "detail": self.detail,
        }
