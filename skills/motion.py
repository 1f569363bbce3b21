"""Shared motion helpers of the skills (built on the primitive interface only)."""

from __future__ import annotations

from collections.abc import Callable

from skills.primitives import (
    ArmPosture,
    CartesianResult,
    Collision,
    Frame,
    MotionResult,
    MotionStatus,
    Primitives,
)

TIME_MARGIN = 2.0  # a Cartesian motion may take this many times its nominal duration, plus 2 s


def tff(
    prims: Primitives,
    direction: tuple[float, float, float],
    frame: Frame,
    speed: float,
    distance: float,
    stop_force: float | None = None,
) -> CartesianResult:
    """A TFF-style motion of ``distance`` [m] at ``speed`` [m/s] (or until ``stop_force`` [N]),
    with a timeout proportional to its nominal duration."""
    timeout = TIME_MARGIN * distance / speed + 2.0
    return prims.cartesian_move(
        direction,
        frame=frame,
        speed=speed,
        max_distance=distance,
        stop_force=stop_force,
        timeout_s=timeout,
    )


ESCAPE = 0.05  # [m] lift before retrying a planned motion whose start is in contact


def planned(prims: Primitives, move: Callable[[], MotionResult]) -> MotionResult:
    """A planned arm motion; when its start is in collision (the fingers touching what they just
    released), lift the tool straight up by ``ESCAPE`` and plan once more."""
    result = move()
    if result.status is MotionStatus.NO_PATH and result.collision is Collision.START:
        tff(prims, (0.0, 0.0, 1.0), "world", 0.05, ESCAPE)
        result = move()
    return result


RETREAT_LIFT = 0.05  # [m] straight up before a retreat to a posture


def retreat(prims: Primitives, *, holding: bool, lift: float = RETREAT_LIFT) -> MotionResult:
    """The safe state after a failure: the tool straight up by ``lift`` [m], then a planned
    motion to a collision-free posture (``transport`` when holding an object: it is carried
    inside the footprint; ``home`` otherwise)."""
    if lift > 0:
        tff(prims, (0.0, 0.0, 1.0), "world", 0.05, lift)
    posture: ArmPosture = "transport" if holding else "home"
    return planned(prims, lambda: prims.move_arm_posture(posture, timeout_s=20.0))
