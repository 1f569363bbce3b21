"""Recovery from every fault kind on the symbolic backend: the replans are in the trace, the goal
is reached; and a plain failure where recovery is impossible."""

from __future__ import annotations

import pytest

from domain.goals.parse import parse_goal
from planner.execution.executor import Executor, RunStatus
from planner.execution.recovery import PICK_TRIES, Recovery
from planner.execution.session import ROUTES, SKILL_PROFILES, open_session
from planner.execution.trace import Trace
from planner.planning import plan
from skills.failures import PickFailed, PickFailure
from skills.faults import FaultPlan, parse_faults
from skills.results import Outcome, SkillCall, SkillResult
from skills.symbolic import SymbolicBackend


def _run(scenario: str, goal: str, faults: str, robot: str | None = None):
    session = open_session(scenario, robot)
    backend = SymbolicBackend(session.world.copy(), SKILL_PROFILES, parse_faults(faults, 3), seed=3)
    trace = Trace(None)
    ex = Executor(session.world, backend, SKILL_PROFILES, session.robots, trace=trace, seed=3)
    return ex.run(parse_goal(goal, session.world)), trace, backend


@pytest.mark.parametrize(
    "fault",
    [
        "grasp_slip@2",
        "object_moved@pick",
        "place_occupied@place",
        "detection_miss@pick",
        "drive_blocked@drive_to_station",
    ],
)
def test_recovers_to_the_goal_with_the_replan_in_the_trace(fault: str) -> None:
    result, trace, backend = _run("factory_small", "box1 on packing table", fault, "little_helper")
    assert result.ok, result.message
    events = [e["event"] for e in trace.events]
    assert "fault" in events and "replan" in events, events
    assert result.replans >= 1
    truth = backend.truth.object("box1").location
    assert truth.surface == "packing_table"


def test_object_moved_to_another_station_is_found_by_a_search() -> None:
    result, trace, _ = _run(
        "factory_small", "box1 on packing table", "object_moved@pick", "little_helper"
    )
    scans = [e for e in trace.events if e["event"] == "step" and e["skill"] == "scan"]
    assert result.ok and len(scans) >= 2


def test_an_object_taken_out_of_the_factory_is_a_plain_failure() -> None:
    result, _, _ = _run("rotor_press", "box1 on press table", "object_removed@pick")
    assert result.status is RunStatus.UNREACHABLE
    assert "box1 not found anywhere" in result.message
    assert "warehouse" in result.message and "rotor_press_station" in result.message


def test_no_object_is_lost_or_duplicated_by_recovery() -> None:
    result, _, backend = _run(
        "factory_small",
        "box1 on packing table and box5 on warehouse table",
        "grasp_slip@2,place_occupied@place",
    )
    assert result.ok
    assert set(backend.truth.objects) == {f"box{i}" for i in range(1, 7)}


def test_replanning_latency_is_measured() -> None:
    result, _, _ = _run("rotor_press", "box1 on press table", "grasp_slip@2")
    assert len(result.replan_latency_s) == result.replans == 1
    assert result.replan_latency_s[0] > 0


def test_the_same_failure_twice_takes_an_alternative() -> None:
    result, trace, _ = _run("rotor_press", "box1 on press table", "grasp_slip@2,grasp_slip@4")
    replans = [e for e in trace.events if e["event"] == "replan"]
    assert [r["alternative"] for r in replans] == [0, 1]
    assert result.ok


def test_a_robot_that_cannot_reach_is_replaced_by_one_that_can() -> None:
    session = open_session("factory_small")
    world = session.world
    world.out_of_reach.add(("pr2", "box5"))
    result = plan(
        world, parse_goal("finished pump on packing table", world), SKILL_PROFILES, routes=ROUTES
    )
    picks = [c for c in result.calls if c.skill == "pick"]
    assert picks and all(c.binding["robot"] == "little_helper" for c in picks)


def _recovery(scenario: str) -> Recovery:
    session = open_session(scenario)
    backend = SymbolicBackend(session.world.copy(), SKILL_PROFILES, FaultPlan())
    return Recovery(Executor(session.world, backend, SKILL_PROFILES, session.robots))


def _failed_pick(kind: PickFailure) -> SkillResult:
    args = {"robot": "pr2", "object": "red_box", "surface": "table_1", "station": "table_1_station"}
    call = SkillCall.make("pick", "pick", args)
    failure = PickFailed(kind, "red_box", "table_1")
    return SkillResult(call, Outcome.EXECUTION_FAILED, failure=failure)


def test_a_pick_whose_object_no_camera_can_be_turned_to_is_not_planned_again() -> None:
    recovery = _recovery("pr2_tabletop")
    assert recovery.learn(_failed_pick(PickFailure.OUT_OF_SIGHT)) is None
    world = recovery.ex.world
    assert ("pr2", "red_box") in world.out_of_reach
    result = plan(world, parse_goal("red box on table 2", world), SKILL_PROFILES, routes=ROUTES)
    assert not result.solved  # the only robot: said plainly instead of trying again


def test_the_same_pick_failing_the_same_way_counts_out_of_reach_at_the_third_time() -> None:
    recovery = _recovery("pr2_tabletop")
    for k in range(1, PICK_TRIES + 1):
        recovery.learn(_failed_pick(PickFailure.EMPTY_GRASP))
        assert (("pr2", "red_box") in recovery.ex.world.out_of_reach) is (k == PICK_TRIES)
