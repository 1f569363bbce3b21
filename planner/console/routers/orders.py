"""/api/orders and /api/fleet: orders for the server's one fleet while it works, their live
events, the fleet's schedule (a Gantt) and world.

An order's life: queued -> planned (with its ETA) -> running -> done | failed (reason) |
cancelled. A refused order is a 422 with the reason (a bad goal, a contradiction with an order
in hand, out of every robot's reach); an order while a run of the fleet's scenario goes on is a
409 (the run has the floor to itself).
"""

from __future__ import annotations

import asyncio
import json
from collections.abc import AsyncIterator
from typing import Annotated

from fastapi import APIRouter, Depends
from fastapi.responses import StreamingResponse

from planner.console.errors import ConsoleError
from planner.console.fleet import FleetHost
from planner.console.models import FleetState, OrderList, OrderOut, OrderRequest, WorldView
from planner.console.runs import base_poses
from planner.console.state import Console, console
from planner.console.world_view import world_view
from planner.orders import Fleet, OrderError, OrderRefused

router = APIRouter(tags=["orders"])
Dep = Annotated[Console, Depends(console)]
POLL_S = 0.25  # how often the orders stream looks for news [s]
FLEET_S = 1.0  # how often it sends the fleet's clock and schedule [s]


@router.post("/api/orders", status_code=201)
def submit_order(body: OrderRequest, c: Dep) -> OrderOut:
    """Give the fleet an order; it is planned into the running schedule (refused with 422 and
    the reason when it cannot be taken)."""
    run = c.runs.going_on(c.fleet.spec.scenario)
    if run is not None:
        raise ConsoleError(
            409,
            f"run {run.id} has the floor of {run.scenario} to itself; wait for it to end or "
            f"stop it (POST /api/runs/{run.id}/stop), then give the order",
        )
    fleet = c.fleet.fleet()
    try:
        order = fleet.submit(body.goal, body.priority, body.robot, body.deadline_s)
    except OrderRefused as e:
        raise ConsoleError(422, str(e)) from e
    return OrderOut(**order.to_json())


@router.get("/api/orders")
def list_orders(c: Dep) -> OrderList:
    """Every order of the fleet, in submission order, with the fleet's clock."""
    fleet = c.fleet.opened
    orders = [OrderOut(**o.to_json()) for o in fleet.orders()] if fleet is not None else []
    now = fleet.now_s() if fleet is not None else 0.0
    spec = c.fleet.spec
    return OrderList(scenario=spec.scenario, backend=spec.backend, now_s=now, orders=orders)


@router.get("/api/orders/events", response_class=StreamingResponse)
async def order_events(c: Dep, after: int = 0, follow: bool = True) -> StreamingResponse:
    """Server-sent events, live: ``order`` (an order changed state: {index, order, state, t_s,
    detail}, from event ``after`` on), ``fleet`` (the clock and the schedule, every FLEET_S),
    ``world`` (the fleet's world model after a step) and, in the sim, ``poses`` (the robots'
    base poses as they drive, every POLL_S when they moved). The stream goes on until the client
    leaves (``follow=false``: what there is now, then the stream ends)."""
    headers = {"Cache-Control": "no-cache", "X-Accel-Buffering": "no"}
    return StreamingResponse(
        _stream(c.fleet, after, follow), media_type="text/event-stream", headers=headers
    )


@router.get("/api/orders/{order_id}")
def get_order(order_id: str, c: Dep) -> OrderOut:
    """One order: its state, ETA, reason."""
    return OrderOut(**_known(c, order_id).order(order_id).to_json())


@router.delete("/api/orders/{order_id}")
def cancel_order(order_id: str, c: Dep) -> OrderOut:
    """Cancel an order: its clauses leave the goal; a robot holding its object finishes its
    step and puts it down (``put_down`` says where). 409 when it is finished already."""
    fleet = _known(c, order_id)
    try:
        return OrderOut(**fleet.cancel(order_id).to_json())
    except OrderError as e:
        raise ConsoleError(409, str(e)) from e


@router.get("/api/fleet")
def fleet_state(c: Dep) -> FleetState:
    """The fleet's clock, its steps (done, running, planned: a Gantt) and its world model."""
    spec, fleet = c.fleet.spec, c.fleet.opened
    if fleet is None:
        return FleetState(
            scenario=spec.scenario, backend=spec.backend, open=False, now_s=0.0,
            pace=spec.pace, steps=[],
        )  # fmt: skip
    return FleetState(
        scenario=spec.scenario,
        backend=spec.backend,
        open=True,
        now_s=fleet.now_s(),
        pace=spec.pace,
        steps=fleet.schedule(),
        world=WorldView(**world_view(fleet.world)),
    )


def _known(c: Console, order_id: str) -> Fleet:
    fleet = c.fleet.opened
    known = [o.id for o in fleet.orders()] if fleet is not None else []
    if fleet is None or order_id not in known:
        listed = ", ".join(known[-20:]) or "none yet"
        raise ConsoleError(404, f"no order {order_id!r}; the orders are: {listed}")
    return fleet


def _sse(kind: str, data: object, index: int | None = None) -> str:
    head = f"id: {index}\n" if index is not None else ""
    return f"{head}event: {kind}\ndata: {json.dumps(data, default=str)}\n\n"


async def _stream(host: FleetHost, after: int, follow: bool) -> AsyncIterator[str]:
    index, since_fleet, steps = after, FLEET_S, -1
    poses: dict[str, list[float]] = {}
    yield ": the fleet's orders\n\n"  # a first line before the fleet has any news
    while True:
        fleet = host.opened
        if fleet is not None:
            for event in fleet.events_since(index):
                yield _sse("order", event.to_json(), event.index)
                index = event.index + 1
            if since_fleet >= FLEET_S:
                since_fleet = 0.0
                rows = fleet.schedule()
                yield _sse("fleet", {"now_s": round(fleet.now_s(), 3), "steps": rows})
                done = sum(r["state"] in ("done", "failed") for r in rows)
                if done != steps:
                    steps = done
                    yield _sse("world", world_view(fleet.world))
            now = base_poses(fleet.rt.backend, fleet.world.robots)
            if now and now != poses:  # the sim: the robots as they drive
                poses = now
                yield _sse("poses", {"t": round(fleet.now_s(), 3), "robots": now})
        if not follow:
            return
        await asyncio.sleep(POLL_S)
        since_fleet += POLL_S
