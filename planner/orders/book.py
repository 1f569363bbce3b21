"""A fleet's book of orders: every order, the goals of those in hand, and the order events.

Each change of an order is recorded in the world store's order log (on disk when it is made)
and the trace, and told to the subscribers. Not thread-safe on its own: the fleet calls it
under its lock.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Iterable, Sequence

from domain.goals.goal import Goal
from domain.world.model import World
from planner.orders.errors import OrderError
from planner.orders.model import Order, OrderEvent, OrderState
from planner.orders.runtime import Runtime

log = logging.getLogger(__name__)
Subscriber = Callable[[OrderEvent], None]


class OrderBook:
    def __init__(self, rt: Runtime, orders: Iterable[Order], events: Iterable[OrderEvent]):
        self.rt = rt
        self.orders: dict[str, Order] = {o.id: o for o in orders}
        self.goals: dict[str, Goal] = {}  # the orders in hand (not finished): their goals
        self.events: list[OrderEvent] = list(events)
        self.subscribers: list[Subscriber] = []

    def all(self) -> list[Order]:
        """Every order, in submission order."""
        return sorted(self.orders.values(), key=lambda o: o.number)

    def get(self, order_id: str) -> Order:
        """The order ``order_id``; OrderError naming the known ids when there is none."""
        if order_id not in self.orders:
            known = ", ".join(sorted(self.orders, key=lambda i: int(i[1:]))) or "none yet"
            raise OrderError(f"no order {order_id!r}; the orders are: {known}")
        return self.orders[order_id]

    def next_id(self) -> str:
        return f"o{1 + max((o.number for o in self.orders.values()), default=0)}"

    def in_hand(self) -> dict[str, tuple[Goal, str]]:
        """The orders in hand: id -> goal and text."""
        return {oid: (g, self.orders[oid].goal) for oid, g in self.goals.items()}

    def emit(self, order: Order, detail: str) -> None:
        """Record ``order``'s new state (store, trace) and tell the subscribers; an update that
        changes neither the state nor says anything is recorded only."""
        old = self.orders.get(order.id)
        self.orders[order.id] = order
        t = self.rt.now()
        self.rt.store.record_order(order.to_json(), t)
        if old is not None and old.state is order.state and detail == "":
            return
        event = OrderEvent(len(self.events), order.id, order.state, t, detail)
        self.events.append(event)
        self.rt.trace.write("order", **event.to_json())
        for callback in list(self.subscribers):
            try:
                callback(event)
            except Exception:  # a subscriber's bug must not stop the fleet
                log.exception("order event subscriber failed")

    def finish_if_done(self, oid: str, world: World, now: float) -> bool:
        """Mark the order in hand ``oid`` done when its goal holds in ``world``."""
        goal = self.goals.get(oid)
        if goal is None or not goal.holds(world):
            return False
        o = self.orders[oid]
        del self.goals[oid]
        started = o.started_s if o.started_s is not None else now
        self.emit(
            o.changed(state=OrderState.DONE, finished_s=now, started_s=started, eta_s=now), ""
        )
        return True

    def fail(self, oid: str, reason: str, now: float) -> None:
        self.goals.pop(oid, None)
        o = self.orders[oid]
        self.emit(
            o.changed(state=OrderState.FAILED, finished_s=now, reason=reason, eta_s=None), reason
        )

    def next_set(self, merge: bool, limit: int) -> list[str]:
        """The orders in hand planned next: the first by priority, deadline and submission, at
        most ``limit`` (not ``merge``: the first submitted alone)."""
        hand = [self.orders[i] for i in self.goals]
        if not merge:
            return [min(hand, key=lambda o: o.number).id] if hand else []
        hand.sort(
            key=lambda o: (-o.priority, o.due_s if o.due_s is not None else float("inf"), o.number)
        )
        return [o.id for o in hand[:limit]]

    def planned(self, oids: Sequence[str], ends: dict[str, float | None]) -> None:
        """The orders ``oids`` are in a new plan, finishing at ``ends`` [s] (their ETA)."""
        for oid in oids:
            o, eta = self.orders[oid], ends.get(oid)
            if o.state is OrderState.QUEUED:
                self.emit(
                    o.changed(state=OrderState.PLANNED, eta_s=eta),
                    "" if eta is None else f"eta {eta:.1f} s",
                )
            else:
                self.orders[oid] = o.changed(eta_s=eta)
