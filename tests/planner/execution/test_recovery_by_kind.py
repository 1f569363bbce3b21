"""Recovery decides on failure kinds and their typed fields, never on the message: failures are
built here as values (the kind, the robot in the way, the spot), with messages that would say
otherwise if anything read them."""

from __future__ import annotations

from domain.world.pose import Pose
from planner.execution.executor import Executor
from planner.execution.recovery import Recovery
from planner.execution.session import SKILL_PROFILES, open_session
from skills.failures import DriveFailed, Failure, PickFailed, PickFailure, PlaceFailed, PlaceFailure
from skills.faults import FaultPlan
from skills.primitives import NavigationResult, NavStatus
from skills.results import Outcome, SkillCall, SkillResult
from skills.symbolic import SymbolicBackend


def _recovery(scenario: str) -> Recovery:
    session = open_session(scenario)
    backend = SymbolicBackend(session.world.copy(), SKILL_PROFILES, FaultPlan())
    return Recovery(Executor(session.world, backend, SKILL_PROFILES, session.robots))


def _failed(call: SkillCall, failure: Failure) -> SkillResult:
    return SkillResult(call, Outcome.EXECUTION_FAILED, failure=failure)


def _drive(nav: NavigationResult) -> SkillResult:
    """little_helper's drive to the packing station (far from the PR2) that ended with ``nav``."""
    args = {"robot": "little_helper", "station": "packing", "origin": "off_station"}
    call = SkillCall.make("drive_to_station", "drive_to_station", args)
    return _failed(call, DriveFailed.of_nav("little_helper", "packing", nav))


def _moved(recovery: Recovery) -> list[str]:
    ex = recovery.ex
    assert isinstance(ex, Executor)
    return [
        str(s.result.call.binding["robot"]) for s in ex.steps if s.result.call.skill == "move_aside"
    ]


def test_a_drive_blocked_by_the_pr2_moves_the_pr2_aside() -> None:
    recovery = _recovery("factory_small")
    nav = NavigationResult(NavStatus.BLOCKED, detail="something is in the way", in_way=("pr2",))
    failed = _drive(nav)
    assert failed.failure is not None and failed.failure.kind.value == "blocked"
    assert recovery.learn(failed) is None
    assert _moved(recovery) == ["pr2"]


def test_a_robot_only_the_message_names_is_not_moved() -> None:
    recovery = _recovery("factory_small")
    nav = NavigationResult(NavStatus.BLOCKED, detail="'pr2' is in the way at (5.00, 3.00)")
    recovery.learn(_drive(nav))
    assert _moved(recovery) == []  # nothing in in_way: the text is for people


def test_boxed_in_moves_the_robots_near_the_driver() -> None:
    recovery = _recovery("factory_small")
    world = recovery.ex.world
    here = world.robot("little_helper").pose
    world.move_robot("pr2", here @ Pose((-1.5, 0.0, 0.0)), None)  # behind it, far from packing
    no_route = NavigationResult(NavStatus.NO_PATH, detail="no room near the start pose")
    recovery.learn(_drive(no_route))
    assert _moved(recovery) == []  # no route, but not boxed in: the pr2 is not near the station
    boxed = NavigationResult(NavStatus.NO_PATH, detail="no room", boxed_in=True)
    failed = _drive(boxed)
    assert failed.failure is not None and failed.failure.kind.value == "boxed_in"
    recovery.learn(failed)
    assert _moved(recovery) == ["pr2"]


def _pick(kind: PickFailure) -> SkillResult:
    args = {"robot": "pr2", "object": "red_box", "surface": "table_1", "station": "table_1_station"}
    call = SkillCall.make("pick", "pick", args)
    return _failed(call, PickFailed(kind, "red_box", "table_1"))


def test_a_pick_no_pregrasp_reached_counts_out_of_reach_an_empty_grasp_does_not() -> None:
    recovery = _recovery("pr2_tabletop")
    recovery.learn(_pick(PickFailure.EMPTY_GRASP))
    assert ("pr2", "red_box") not in recovery.ex.world.out_of_reach
    recovery.learn(_pick(PickFailure.NO_PREGRASP_MOTION))
    assert ("pr2", "red_box") in recovery.ex.world.out_of_reach


def _place(kind: PlaceFailure) -> SkillResult:
    args = {"robot": "pr2", "object": "red_box", "surface": "table_2",
            "station": "table_2_station", "x": 0.3, "y": 0.2}  # fmt: skip
    call = SkillCall.make("place", "place", args)
    return _failed(call, PlaceFailed(kind, "red_box", "table_2", 0.3, 0.2))


def test_a_place_out_of_reach_marks_its_spot_a_retreat_that_stopped_does_not() -> None:
    recovery = _recovery("pr2_tabletop")
    spot = ("pr2", "table_2", 0.3, 0.2)
    recovery.learn(_place(PlaceFailure.RETREAT_STOPPED))
    assert spot not in recovery.ex.world.bad_spots
    recovery.learn(_place(PlaceFailure.NO_PREPLACE_MOTION))
    assert spot in recovery.ex.world.bad_spots
