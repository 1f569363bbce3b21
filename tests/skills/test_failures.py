"""Failures are values: each kind names its step, the message is made from the typed fields
(the text traces and run.json have always shown), and the JSON carries the kind and the fields."""

from __future__ import annotations

import json

import pytest

from skills.failures import (
    DriveFailed,
    DriveFailure,
    Failure,
    GraspTry,
    PickFailed,
    PickFailure,
    PlaceFailed,
    PlaceFailure,
    ScanFailed,
    ScanFailure,
    StepFailed,
    StepFailure,
)
from skills.primitives import MotionResult, MotionStatus, NavigationResult, NavStatus, StopReason
from skills.results import Outcome, SkillCall, SkillResult, StepOutcome

NO_IK = MotionResult(MotionStatus.NO_IK, "no IK solution")


@pytest.mark.parametrize(
    ("failure", "step", "message"),
    [
        (PickFailed(PickFailure.OUT_OF_SIGHT, "box1", "table"), "look at object",
         "box1 cannot be brought into the camera's view here"),
        (PickFailed(PickFailure.NOT_SEEN, "box1", "table"), "redetect object",
         "box1 not seen on table"),
        (PickFailed(PickFailure.TOO_WIDE, "box1", "table"), "choose grasp",
         "box1 is wider than the gripper opens"),
        (PickFailed(PickFailure.NO_PREGRASP_MOTION, "box1", "table",
                    tries=(GraspTry("top", NO_IK), GraspTry("side", NO_IK))),
         "planned motion to pregrasp", "top: no_ik (no IK solution); side: no_ik (no IK solution)"),
        (PickFailed(PickFailure.EMPTY_GRASP, "box1", "table", width_m=0.0012), "close gripper",
         "no object between the fingers (width 0.001 m)"),
        (PickFailed(PickFailure.LIFT_STOPPED, "box1", "table", lifted_m=0.021,
                    stop=StopReason.CONTACT), "lift", "lifted only 0.021 m (contact)"),
        (PlaceFailed(PlaceFailure.NO_PREPLACE_MOTION, "box1", "table", 0.1, 0.2, motion=NO_IK),
         "planned motion to pre-place pose", "no_ik: no IK solution"),
        (PlaceFailed(PlaceFailure.NO_CONTACT, "box1", "table", 0.1, 0.2, moved_m=0.12,
                     stop=StopReason.DISTANCE), "motion down to contact",
         "stopped by distance after 0.120 m"),
        (PlaceFailed(PlaceFailure.RETREAT_STOPPED, "box1", "table", 0.1, 0.2, moved_m=0.01,
                     stop=StopReason.STALLED), "motion away from object",
         "moved only 0.010 m (stalled)"),
        (DriveFailed(DriveFailure.ARM_NOT_STOWED, "pr2", "packing", motion=NO_IK),
         "arm to transport pose", "no_ik: no IK solution"),
        (DriveFailed(DriveFailure.STATION_TAKEN, "pr2", "packing"), "wait for the station",
         "another robot is there"),
        (DriveFailed(DriveFailure.HOLDER_STAYED, "pr2", "packing"), "wait for the station",
         "the robot there did not leave"),
        (DriveFailed(DriveFailure.STILL_HELD, "pr2", "packing", waited_s=61.6),
         "wait for the station", "still held after 62 s"),
        (DriveFailed(DriveFailure.NO_PARKING_SPOT, "pr2", "off_station"),
         "navigate to a parking spot", "no free spot nearby"),
        (ScanFailed(ScanFailure.NOT_BACK, "pr2", NavigationResult(NavStatus.TIMEOUT, detail="t")),
         "return to where it stood", "timeout: t"),
        (StepFailed(StepFailure.REALITY_DISAGREES, "pick", "pr2", ("on(box1, table)",)),
         "pick (symbolic)", "reality disagrees: on(box1, table)"),
        (StepFailed(StepFailure.TOUCHED_ROBOT, "pick", "pr2"), "no contact with another robot",
         "pr2 touched another robot"),
    ],
)  # fmt: skip
def test_each_kind_names_its_step_and_makes_its_message(
    failure: Failure, step: str, message: str
) -> None:
    assert (failure.step, failure.message) == (step, message)
    outcome = StepOutcome(failure)
    assert not outcome.ok and (outcome.failed_step, outcome.reason) == (step, message)


@pytest.mark.parametrize(
    ("nav", "kind"),
    [
        (NavigationResult(NavStatus.BLOCKED, in_way=("lh",)), DriveFailure.BLOCKED),
        (NavigationResult(NavStatus.NO_PATH), DriveFailure.NO_ROUTE),
        (NavigationResult(NavStatus.NO_PATH, boxed_in=True), DriveFailure.BOXED_IN),
        (NavigationResult(NavStatus.TIMEOUT), DriveFailure.NOT_ARRIVED),
        (NavigationResult(NavStatus.STOPPED), DriveFailure.NOT_ARRIVED),
    ],
)
def test_a_navigation_result_is_the_drive_failure_of_its_status(
    nav: NavigationResult, kind: DriveFailure
) -> None:
    failure = DriveFailed.of_nav("pr2", "packing", nav)
    assert failure.kind is kind and failure.step == "navigate to station"
    assert failure.message == f"{nav.status.value}: {nav.detail}"


def test_the_robots_in_the_way_of_a_park_are_those_of_every_spot_tried() -> None:
    spots = (
        NavigationResult(NavStatus.BLOCKED, detail="a", in_way=("lh",)),
        NavigationResult(NavStatus.NO_PATH, detail="b", in_way=("lh", "pr2b"), boxed_in=True),
    )
    failure = DriveFailed(DriveFailure.NO_PARKING_SPOT, "pr2", "off_station", spots=spots)
    assert failure.in_way == ("lh", "pr2b") and failure.boxed_in
    assert failure.message == "spot 1: blocked: a; spot 2: no_path: b"


def test_the_json_keeps_step_and_reason_and_adds_the_kind_and_the_fields() -> None:
    call = SkillCall.make("drive_to_station", "drive_to_station", {"robot": "lh"})
    nav = NavigationResult(NavStatus.BLOCKED, detail="'pr2' is in the way", in_way=("pr2",))
    result = SkillResult(call, Outcome.EXECUTION_FAILED, failure=DriveFailed.of_nav("lh", "s", nav))
    out = json.loads(json.dumps(result.to_json()))
    assert out["failed_step"] == "navigate to station"
    assert out["reason"] == "blocked: 'pr2' is in the way"
    assert out["kind"] == "blocked"
    assert out["failure"]["nav"]["in_way"] == ["pr2"] and out["failure"]["station"] == "s"
    assert result.describe() == f"{call}: step 'navigate to station' failed: {out['reason']}"


def test_a_success_has_no_failure_in_its_json() -> None:
    call = SkillCall.make("scan", "scan", {"robot": "lh"})
    out = SkillResult(call, Outcome.SUCCEEDED).to_json()
    assert (out["failed_step"], out["reason"], out["kind"], out["failure"]) == (
        None,
        "",
        None,
        None,
    )


def test_the_same_failure_has_one_signature_whatever_its_measurements() -> None:
    call = SkillCall.make("pick", "pick", {"robot": "pr2", "object": "box1"})

    def grasp(width: float) -> SkillResult:
        failure = PickFailed(PickFailure.EMPTY_GRASP, "box1", "table", width_m=width)
        return SkillResult(call, Outcome.EXECUTION_FAILED, failure=failure)

    assert grasp(0.001).signature == grasp(0.002).signature
    slipped = PickFailed(PickFailure.LIFT_STOPPED, "box1", "table")
    other = SkillResult(call, Outcome.EXECUTION_FAILED, failure=slipped)
    assert other.signature != grasp(0.001).signature
