"""A station is reserved in time: when two robots' transports both end at one station, the plan
gives them one after the other, and the dispatcher lets the second robot in only after the
first has left (clear of the dock: its measured leave time into its drive away), as planned."""

from __future__ import annotations

from domain.goals.parse import parse_goal
from domain.world.entities import OnSurface
from domain.world.model import World
from planner.execution.executor import Executor, RunResult
from planner.execution.session import MODELS, SKILL_PROFILES
from scenarios.warehouse import warehouse
from skills.faults import FaultPlan
from skills.symbolic import SymbolicBackend


def _two_onto_one_table() -> tuple[RunResult, str, World]:
    """Two robots, two parts from two tables onto a third table (its station)."""
    world = warehouse(2, 0, MODELS).world
    by_table: dict[str, str] = {}
    for oid in sorted(world.objects):
        loc = world.object(oid).location
        assert isinstance(loc, OnSurface)
        by_table.setdefault(loc.surface, oid)
    (t1, a), (t2, b), target = *sorted(by_table.items())[:2], "table_4"
    assert target not in (t1, t2)
    goal = parse_goal(f"{a} on table 4 and {b} on table 4", world)
    backend = SymbolicBackend(world.copy(), SKILL_PROFILES, FaultPlan(), 0)
    run = Executor(world, backend, SKILL_PROFILES, seed=0, concurrency="parallel").run(goal)
    return run, str(world.surface(target).station), world


def _visits(run: RunResult, station: str) -> list[tuple[str, float, float | None]]:
    """(robot, arrival, start of its drive away or None) at ``station``, by arrival."""
    drives = [s for s in run.steps if s.result.call.skill == "drive_to_station" and s.result.ok]
    out = []
    for d in drives:
        b = d.result.call.binding
        if b["station"] != station:
            continue
        away = [
            x.start_s
            for x in drives
            if x.result.call.binding["robot"] == b["robot"]
            and x.result.call.binding.get("origin") == station
            and (x.start_s or 0.0) >= (d.end_s or 0.0)
        ]
        out.append((str(b["robot"]), float(d.end_s or 0.0), min(away) if away else None))
    return sorted(out, key=lambda v: v[1])


def test_two_robots_approaches_to_one_station_are_ordered_in_time() -> None:
    run, station, world = _two_onto_one_table()
    assert run.ok, run.message
    visits = _visits(run, station)
    assert len({r for r, _, _ in visits}) == 2, visits  # both robots deliver there
    (first, _, left), (second, arrived, _) = visits[0], visits[1]
    assert first != second and left is not None  # the first robot drives away ...
    clear = left + SKILL_PROFILES[world.robot(first).model].durations.leave_s
    assert arrived >= clear - 1e-6  # ... and is clear of the dock before the second is in


def test_the_plan_reserves_the_station_as_the_run_uses_it() -> None:
    run, station, world = _two_onto_one_table()
    sched = run.plans[0].schedule
    assert sched is not None
    drives = [s for s in sched.steps if s.call.skill == "drive_to_station"]
    into = [s for s in drives if s.call.binding["station"] == station]
    assert len({s.robot for s in into}) == 2
    later = max(into, key=lambda s: s.end_s)
    earlier = min(into, key=lambda s: s.end_s)
    leave = next(
        s for s in drives if s.robot == earlier.robot and s.call.binding["origin"] == station
    )
    assert leave.index in later.after  # the second waits for the first's drive away ...
    assert (
        later.end_s
        >= leave.start_s + SKILL_PROFILES[world.robot(leave.robot).model].durations.leave_s
    )
