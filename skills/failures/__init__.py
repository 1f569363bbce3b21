"""Failures as values: per skill an enum of failure kinds and a frozen dataclass with typed
fields (the robot in the way, the object, the spot, the motion's end); the failed step and the
message are made from them. Recovery decides on kinds and fields, never on messages."""

from skills.failures.base import Failure, FailureKind
from skills.failures.common import StepFailed, StepFailure
from skills.failures.drive import DriveFailed, DriveFailure
from skills.failures.pick import NOTHING_MOVED, GraspTry, PickFailed, PickFailure
from skills.failures.place import OUT_OF_REACH, PlaceFailed, PlaceFailure
from skills.failures.scan import ScanFailed, ScanFailure

__all__ = [
    "NOTHING_MOVED",
    "OUT_OF_REACH",
    "DriveFailed",
    "DriveFailure",
    "Failure",
    "FailureKind",
    "GraspTry",
    "PickFailed",
    "PickFailure",
    "PlaceFailed",
    "PlaceFailure",
    "ScanFailed",
    "ScanFailure",
    "StepFailed",
    "StepFailure",
]
