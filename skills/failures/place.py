"""How a place fails (paper Table II's execution, step by step)."""

from __future__ import annotations

from dataclasses import dataclass

from skills.failures.base import Failure, FailureKind
from skills.primitives import MotionResult, StopReason


class PlaceFailure(FailureKind):
    NO_PREPLACE_MOTION = "no_preplace_motion"  # the arm cannot reach the pre-place pose
    NO_CONTACT = "no_contact"  # the descent stopped before the object touched down
    RETREAT_STOPPED = "retreat_stopped"  # after letting go, the gripper did not get away

    @property
    def step(self) -> str:
        return _STEPS[self]


_STEPS = {
    PlaceFailure.NO_PREPLACE_MOTION: "planned motion to pre-place pose",
    PlaceFailure.NO_CONTACT: "motion down to contact",
    PlaceFailure.RETREAT_STOPPED: "motion away from object",
}
OUT_OF_REACH = (PlaceFailure.NO_PREPLACE_MOTION, PlaceFailure.NO_CONTACT)
"""The kinds that say the spot was out of the arm's reach (another spot may do)."""


@dataclass(frozen=True)
class PlaceFailed(Failure):
    """Placing ``object`` at (``x``, ``y``) [m] on ``surface``; per kind: ``motion`` (the arm
    motion's end, NO_PREPLACE_MOTION), ``moved_m`` [m] and ``stop`` (the Cartesian motion's
    travel and end: NO_CONTACT, RETREAT_STOPPED)."""

    kind: PlaceFailure
    object: str
    surface: str
    x: float
    y: float
    motion: MotionResult | None = None
    moved_m: float = 0.0
    stop: StopReason | None = None

    @property
    def message(self) -> str:
        stop = self.stop.value if self.stop is not None else "?"
        if self.kind is PlaceFailure.NO_PREPLACE_MOTION and self.motion is not None:
            return f"{self.motion.status.value}: {self.motion.detail}"
        if self.kind is PlaceFailure.NO_CONTACT:
            return f"stopped by {stop} after {self.moved_m:.3f} m"
        return f"moved only {self.moved_m:.3f} m ({stop})"
