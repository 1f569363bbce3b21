"""How a pick fails (paper Table I's execution, step by step)."""

from __future__ import annotations

from dataclasses import dataclass

from skills.failures.base import Failure, FailureKind
from skills.primitives import MotionResult, StopReason


class PickFailure(FailureKind):
    OUT_OF_SIGHT = "out_of_sight"  # no camera can be turned towards the object from here
    NOT_SEEN = "not_seen"  # looked where it was believed to be: not there
    TOO_WIDE = "too_wide"  # wider than the gripper opens
    NO_PREGRASP_MOTION = "no_pregrasp_motion"  # no grasp's pregrasp reached (IK or path)
    EMPTY_GRASP = "empty_grasp"  # the gripper closed on nothing
    LIFT_STOPPED = "lift_stopped"  # the lift stopped short

    @property
    def step(self) -> str:
        return _STEPS[self]


_STEPS = {
    PickFailure.OUT_OF_SIGHT: "look at object",
    PickFailure.NOT_SEEN: "redetect object",
    PickFailure.TOO_WIDE: "choose grasp",
    PickFailure.NO_PREGRASP_MOTION: "planned motion to pregrasp",
    PickFailure.EMPTY_GRASP: "close gripper",
    PickFailure.LIFT_STOPPED: "lift",
}
NOTHING_MOVED = (PickFailure.OUT_OF_SIGHT, PickFailure.NOT_SEEN, PickFailure.TOO_WIDE)
"""The kinds that fail before the arm moved."""


@dataclass(frozen=True)
class GraspTry:
    """One grasp whose pregrasp the arm could not reach: the grasp's name, the motion's end."""

    grasp: str
    motion: MotionResult


@dataclass(frozen=True)
class PickFailed(Failure):
    """``object`` on ``surface``; per kind: ``tries`` (NO_PREGRASP_MOTION), ``width_m`` the gap
    the fingers closed to [m] (EMPTY_GRASP), ``lifted_m`` [m] and ``stop`` (LIFT_STOPPED)."""

    kind: PickFailure
    object: str
    surface: str = ""
    tries: tuple[GraspTry, ...] = ()
    width_m: float = 0.0
    lifted_m: float = 0.0
    stop: StopReason | None = None

    @property
    def message(self) -> str:
        k = self.kind
        if k is PickFailure.OUT_OF_SIGHT:
            return f"{self.object} cannot be brought into the camera's view here"
        if k is PickFailure.NOT_SEEN:
            return f"{self.object} not seen on {self.surface}"
        if k is PickFailure.TOO_WIDE:
            return f"{self.object} is wider than the gripper opens"
        if k is PickFailure.NO_PREGRASP_MOTION:
            return "; ".join(
                f"{t.grasp}: {t.motion.status.value} ({t.motion.detail})" for t in self.tries
            )
        if k is PickFailure.EMPTY_GRASP:
            return f"no object between the fingers (width {self.width_m:.3f} m)"
        stop = self.stop.value if self.stop is not None else "?"
        return f"lifted only {self.lifted_m:.3f} m ({stop})"
