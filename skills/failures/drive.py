"""How a drive fails: drive_to_station (and park), move_aside."""

from __future__ import annotations

from dataclasses import dataclass

from skills.failures.base import Failure, FailureKind
from skills.primitives import MotionResult, NavigationResult, NavStatus


class DriveFailure(FailureKind):
    ARM_NOT_STOWED = "arm_not_stowed"  # the arm could not take the transport posture
    STATION_TAKEN = "station_taken"  # released, but another robot is at the station
    HOLDER_STAYED = "holder_stayed"  # the robot at the station will not leave it
    STILL_HELD = "still_held"  # the station still held when the wait ran out
    BLOCKED = "blocked"  # something in the way (``in_way``: the robots)
    NO_ROUTE = "no_route"  # no free route on the floor
    BOXED_IN = "boxed_in"  # no room to leave the start pose
    NOT_ARRIVED = "not_arrived"  # the time budget ran out, or stopped short
    NO_PARKING_SPOT = "no_parking_spot"  # no free spot nearby, or none reached

    @property
    def step(self) -> str:
        return _STEPS[self]


_NAVIGATE = "navigate to station"
_WAIT = "wait for the station"
_STEPS = {
    DriveFailure.ARM_NOT_STOWED: "arm to transport pose",
    DriveFailure.STATION_TAKEN: _WAIT,
    DriveFailure.HOLDER_STAYED: _WAIT,
    DriveFailure.STILL_HELD: _WAIT,
    DriveFailure.BLOCKED: _NAVIGATE,
    DriveFailure.NO_ROUTE: _NAVIGATE,
    DriveFailure.BOXED_IN: _NAVIGATE,
    DriveFailure.NOT_ARRIVED: _NAVIGATE,
    DriveFailure.NO_PARKING_SPOT: "navigate to a parking spot",
}


@dataclass(frozen=True)
class DriveFailed(Failure):
    """A drive of ``robot`` to ``station`` that failed; per kind: ``motion`` (ARM_NOT_STOWED),
    ``nav`` (BLOCKED, NO_ROUTE, BOXED_IN, NOT_ARRIVED), ``spots`` (the parking spots tried,
    NO_PARKING_SPOT), ``waited_s`` [s] (STILL_HELD)."""

    kind: DriveFailure
    robot: str
    station: str
    motion: MotionResult | None = None
    nav: NavigationResult | None = None
    spots: tuple[NavigationResult, ...] = ()
    waited_s: float = 0.0

    @staticmethod
    def of_nav(robot: str, station: str, nav: NavigationResult) -> DriveFailed:
        """The failure a navigation result that did not arrive means."""
        kind = DriveFailure.NOT_ARRIVED
        if nav.status is NavStatus.BLOCKED:
            kind = DriveFailure.BLOCKED
        elif nav.status is NavStatus.NO_PATH:
            kind = DriveFailure.BOXED_IN if nav.boxed_in else DriveFailure.NO_ROUTE
        return DriveFailed(kind, robot, station, nav=nav)

    @property
    def in_way(self) -> tuple[str, ...]:
        """The robots that stood in the way, by id (each once, as met)."""
        navs = (*(() if self.nav is None else (self.nav,)), *self.spots)
        return tuple(dict.fromkeys(r for n in navs for r in n.in_way))

    @property
    def boxed_in(self) -> bool:
        """Whether the robot found no room to leave where it stands."""
        return any(n.boxed_in for n in (*(() if self.nav is None else (self.nav,)), *self.spots))

    @property
    def message(self) -> str:
        k = self.kind
        if k is DriveFailure.ARM_NOT_STOWED and self.motion is not None:
            return f"{self.motion.status.value}: {self.motion.detail}"
        if k is DriveFailure.STATION_TAKEN:
            return "another robot is there"
        if k is DriveFailure.HOLDER_STAYED:
            return "the robot there did not leave"
        if k is DriveFailure.STILL_HELD:
            return f"still held after {self.waited_s:.0f} s"
        if k is DriveFailure.NO_PARKING_SPOT:
            tried = [f"spot {i + 1}: {_nav(n)}" for i, n in enumerate(self.spots)]
            return "; ".join(tried) or "no free spot nearby"
        return _nav(self.nav)


def _nav(nav: NavigationResult | None) -> str:
    return "?" if nav is None else f"{nav.status.value}: {nav.detail}"
