"""Traffic predicted in the schedule: drives that would meet on the floor give way, a robot
standing in a route is driven round, and the symbolic clock starts a drive that gives way no
earlier than the schedule says."""

from __future__ import annotations

from pathlib import Path

import pytest

from domain.goals.parse import parse_goal
from domain.world.model import World
from planner.execution.executor import Executor
from planner.execution.session import ROUTES, SKILL_PROFILES, open_session
from planner.planning import costs, plan, traffic
from planner.planning.schedule import Schedule, schedule, stage_s
from robots.profiles import get_profile
from skills.faults import FaultPlan
from skills.symbolic import SymbolicBackend


@pytest.fixture(autouse=True, scope="module")
def _routes():
    """The modules under test time drives with the route model planning's entries set."""
    with costs.using(ROUTES):
        yield


# Two Little Helpers on an open floor: one drives south to north, the other west to east; at the
# same pace they reach the middle at the same moment.
CROSSING = """
[scenario]
name = "crossing"
description = "Two Little Helpers whose ways cross in the middle of an open floor"
floor = [10.0, 10.0]

[[stations]]
id = "north"
label = "north station"
pose = [5.0, 9.2, 90.0]

[[stations]]
id = "east"
label = "east station"
pose = [9.2, 5.0, 0.0]

[[surfaces]]
id = "north_table"
label = "north table"
kind = "table"
size = [0.8, 0.6]
height = 0.75
origin = [4.6, 9.3, 0.0]
station = "north"

[[surfaces]]
id = "east_table"
label = "east table"
kind = "table"
size = [0.6, 0.8]
height = 0.75
origin = [9.3, 4.6, 0.0]
station = "east"

[[robots]]
id = "helper_a"
label = "helper a"
model = "little_helper"
start = [5.0, 1.0, 90.0]
platform = { id = "platform_a", label = "platform a" }

[[robots]]
id = "helper_b"
label = "helper b"
model = "little_helper"
start = [1.0, 5.0, 0.0]
platform = { id = "platform_b", label = "platform b" }
"""
BOTH = "helper a at north station and helper b at east station"
IDLE_PR2 = """
[[robots]]
id = "pr2"
label = "pr2"
model = "pr2"
start = [5.0, 5.5, 0.0]
"""


def _world(tmp_path: Path, extra: str = "") -> World:
    path = tmp_path / "crossing.toml"
    path.write_text(CROSSING + extra)
    return open_session(path).world


def _motions(world: World, sched: Schedule) -> list[traffic.Motion]:
    calls = [s.call for s in sched.steps]
    routes = traffic.routes_of(world, calls)
    out = []
    for k, route in sorted(routes.items()):
        s = sched.steps[k]
        leg = stage_s(s.estimate_s)
        out.append(
            traffic.motion(k, s.robot, route, s.start_s, s.end_s, s.estimate_s, s.entry_s, leg)
        )
    return out


def test_drives_that_would_cross_at_once_give_way(tmp_path: Path) -> None:
    world = _world(tmp_path)
    result = plan(world, parse_goal(BOTH, world), SKILL_PROFILES, routes=ROUTES)
    assert result.solved and result.schedule is not None
    with costs.using(ROUTES):
        blind = schedule(world, result.calls, give_way=False)
    a, b = _motions(world, blind)
    assert traffic.meets(a, b) is not None  # both set off at once and meet in the middle
    sched = result.schedule
    a, b = _motions(world, sched)
    assert traffic.meets(a, b) is None
    waits = [s for s in sched.steps if s.yields]
    assert len(waits) == 1  # one gives way, the other drives on at once
    ((i, lag),) = waits[0].yields
    assert 0.0 < lag < sched.steps[i].duration_s  # it waits only until the other has passed
    assert waits[0].start_s >= sched.steps[i].start_s + lag - 1e-9
    assert waits[0].to_json()["gives_way"] == [{"step": i, "lag_s": round(lag, 3)}]  # plan --json
    assert sched.makespan_s > blind.makespan_s


def test_a_robot_standing_in_a_route_is_driven_round(tmp_path: Path) -> None:
    world = _world(tmp_path, IDLE_PR2)  # the PR2 stands in the middle and has nothing to do
    goal = parse_goal("helper a at north station", world)
    result = plan(world, goal, SKILL_PROFILES, routes=ROUTES)
    assert result.solved and result.schedule is not None
    (drive,) = result.schedule.steps
    with costs.using(ROUTES):
        blind = schedule(world, result.calls, give_way=False).steps[0]
    assert drive.estimate_s > blind.estimate_s + 0.5  # the way round is longer
    pr2 = world.robot("pr2")
    rect = traffic.Rect.of_base("pr2", pr2.pose, get_profile("pr2").footprint)
    (static,) = traffic.routes_of(world, result.calls).values()
    (round_it,) = traffic.routes_of(world, result.calls, {0: (rect,)}).values()
    assert drive.estimate_s == pytest.approx(
        blind.estimate_s - static.move_s + round_it.move_s
    )  # timed on the way round the PR2, as navigation will drive
    far = traffic.Stand("pr2", rect, 0.0, float("inf"), None)
    m = traffic.motion(0, "helper_a", round_it, 0.0, drive.end_s, drive.estimate_s, None, 10.0)
    assert traffic.blocks(m, far) is None


def test_the_symbolic_clock_starts_a_drive_that_gives_way_when_the_schedule_says(
    tmp_path: Path,
) -> None:
    world = _world(tmp_path)
    backend = SymbolicBackend(world.copy(), SKILL_PROFILES, FaultPlan(), 0)
    ex = Executor(world, backend, SKILL_PROFILES, concurrency="parallel")
    run = ex.run(parse_goal(BOTH, world))
    assert run.ok, run.message
    sched = run.plans[0].schedule
    assert sched is not None
    start = {str(s.result.call): s.start_s for s in run.steps}
    (waits,) = [s for s in sched.steps if s.yields]
    ((i, lag),) = waits.yields
    assert start[str(waits.call)] >= start[str(sched.steps[i].call)] + lag - 1e-9
    assert run.makespan_s == sched.makespan_s
