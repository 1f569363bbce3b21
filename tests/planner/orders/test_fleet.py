"""The fleet as a specification: orders taken while the robots work (symbolic backend)."""

from __future__ import annotations

from pathlib import Path

import pytest

from domain.world.entities import OnSurface
from planner import open_fleet
from planner.execution.options import RunOptions
from planner.orders import Arrival, Fleet, OrderError, OrderRefused, OrderState

SCENARIO = "factory_trio"


def fleet_in(tmp: Path, name: str = "fleet", **kw: object) -> Fleet:
    return open_fleet(SCENARIO, backend="symbolic", folder=tmp / name, **kw)  # type: ignore[arg-type]


def states(fleet: Fleet, order_id: str) -> list[str]:
    return [e.state.value for e in fleet.events_since(0) if e.order == order_id]


def test_an_order_goes_queued_planned_running_done_with_an_eta(tmp_path: Path) -> None:
    with fleet_in(tmp_path) as fleet:
        order = fleet.submit("full rotor box on packing table")
        assert order.id == "o1" and order.state is OrderState.QUEUED
        fleet.run_until_idle()
        done = fleet.order("o1")
        assert states(fleet, "o1") == ["queued", "planned", "running", "done"]
        assert done.state is OrderState.DONE
        assert done.eta_s is not None and done.finished_s is not None
        world = fleet.world
        assert world.objects["box1"].location == OnSurface(
            "packing_table", world.objects["box1"].location.local
        )  # type: ignore[union-attr]
        assert all(r["state"] == "done" and r["orders"] == ["o1"] for r in fleet.schedule())
        glance = fleet.to_json()
        assert glance["orders"] == [done.to_json()] and glance["next_event"] == 4


def test_an_order_arriving_mid_run_is_taken_at_once_by_an_idle_robot(tmp_path: Path) -> None:
    with fleet_in(tmp_path) as fleet:
        arrivals = [
            Arrival(0.0, "full rotor box on packing table"),
            Arrival(5.0, "motor housing on assembly table"),
        ]
        fleet.run_until_idle(arrivals)
        o1, o2 = fleet.order("o1"), fleet.order("o2")
        assert o1.state is o2.state is OrderState.DONE
        assert o2.submitted_s == 5.0
        rows = fleet.schedule()
        first_o2 = min(float(r["start_s"]) for r in rows if "o2" in r["orders"])  # type: ignore[arg-type]
        assert first_o2 == 5.0  # no wait for the step running then (o1's first drive)
        o1_robots = {r["robot"] for r in rows if "o1" in r["orders"]}
        o2_robots = {r["robot"] for r in rows if "o2" in r["orders"]}
        assert o1_robots.isdisjoint(o2_robots)
        running_then = [r for r in rows if r["robot"] in o1_robots and float(r["start_s"]) < 5.0]  # type: ignore[arg-type]
        assert running_then and all(float(r["end_s"]) > 5.0 for r in running_then)  # type: ignore[arg-type]


def test_an_order_that_contradicts_one_in_hand_is_refused_with_the_way_out(tmp_path: Path) -> None:
    with fleet_in(tmp_path) as fleet:
        fleet.submit("full rotor box on packing table")
        with pytest.raises(OrderRefused, match=r"contradicts order o1.*Cancel o1"):
            fleet.submit("full rotor box on press table")
        assert [o.id for o in fleet.orders()] == ["o1"]


@pytest.mark.parametrize(
    ("goal", "said"),
    [
        ("box on", "order refused"),
        ("teapot on packing table", "teapot"),
        ("the box on press table", "ambiguous.*Name one of them"),
    ],
)
def test_a_bad_goal_is_refused_naming_the_problem(tmp_path: Path, goal: str, said: str) -> None:
    with fleet_in(tmp_path) as fleet:
        with pytest.raises(OrderRefused, match=said):
            fleet.submit(goal)
        assert fleet.orders() == []


def test_an_unknown_robot_is_refused_naming_the_robots(tmp_path: Path) -> None:
    with fleet_in(tmp_path) as fleet, pytest.raises(OrderRefused, match="helper_a"):
        fleet.submit("full rotor box on packing table", robot="r2d2")


def _pick_end(tmp: Path) -> float:
    with fleet_in(tmp, "probe") as probe:
        probe.run_until_idle([Arrival(0.0, "full rotor box on packing table")])
        return next(float(r["end_s"]) for r in probe.schedule() if r["skill"] == "pick")  # type: ignore[arg-type]


def test_cancel_while_held_puts_the_object_down_and_says_where(tmp_path: Path) -> None:
    held_at = _pick_end(tmp_path) + 0.5  # the same plan again: the object is in a gripper
    with fleet_in(tmp_path) as fleet:
        fleet.run_until_idle(
            [Arrival(0.0, "full rotor box on packing table")], cancels=[(held_at, "o1")]
        )
        order = fleet.order("o1")
        assert order.state is OrderState.CANCELLED and order.reason
        assert order.put_down is not None and "table" in order.put_down
        where = fleet.world.objects["box1"].location
        assert isinstance(where, OnSurface) and where.surface != "packing_table"
        assert fleet.world.surfaces[where.surface].carried_by is None
        assert fleet.world.surfaces[where.surface].label in order.put_down


def test_a_queued_order_cancelled_never_runs(tmp_path: Path) -> None:
    with fleet_in(tmp_path) as fleet:
        fleet.submit("full rotor box on packing table")
        cancelled = fleet.cancel("o1")
        assert cancelled.state is OrderState.CANCELLED and cancelled.put_down is None
        fleet.run_until_idle()
        assert fleet.schedule() == []
        with pytest.raises(OrderError, match="already cancelled"):
            fleet.cancel("o1")
        with pytest.raises(OrderError, match=r"no order 'o9'.*o1"):
            fleet.cancel("o9")


def test_higher_priority_is_planned_first_when_not_all_fit_in_one_plan(tmp_path: Path) -> None:
    with fleet_in(tmp_path, robot="pr2") as fleet:  # one robot: two orders a plan
        fleet.submit("full rotor box on packing table")
        fleet.submit("screw box on press table")
        fleet.submit("motor housing on assembly table", priority=5)
        fleet.run_until_idle()
        o2, o3 = fleet.order("o2"), fleet.order("o3")
        assert o2.state is o3.state is OrderState.DONE
        assert o3.finished_s is not None and o2.finished_s is not None
        assert o3.finished_s < o2.finished_s
        assert "planned" in states(fleet, "o3")[:2]


def test_a_failed_merged_run_fails_no_order_that_can_still_be_reached(tmp_path: Path) -> None:
    options = RunOptions(faults="grasp_slip@2", max_replans=0)
    with fleet_in(tmp_path, options=options) as fleet:
        fleet.submit("full rotor box on packing table")
        fleet.submit("motor housing on assembly table")
        fleet.run_until_idle()
        assert [o.state for o in fleet.orders()] == [OrderState.DONE, OrderState.DONE]


def test_a_worker_thread_takes_orders_from_other_threads(tmp_path: Path) -> None:
    fleet = fleet_in(tmp_path)
    seen: list[str] = []
    fleet.subscribe(lambda e: seen.append(f"{e.order}:{e.state.value}"))
    fleet.start(pace=None)
    try:
        fleet.submit("full rotor box on packing table")
        for _ in range(600):  # at most a minute; each wait returns on the next event
            if fleet.order("o1").state.final:
                break
            import time

            time.sleep(0.1)
    finally:
        fleet.close()
    assert fleet.order("o1").state is OrderState.DONE
    assert seen[0] == "o1:queued" and seen[-1] == "o1:done"
