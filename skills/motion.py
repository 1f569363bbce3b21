"""Shared motion helpers of the skills (built on the primitive interface only)."""

from __future__ import annotations

from collections.abc import Callable

from skills.primitives import CartesianResult, Frame, MotionResult, MotionStatus, Primitives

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
    if result.status is MotionStatus.NO_PATH and "start" in result.detail.lower():
        tff(prims, (0.0, 0.0, 1.0), "world", 0.05, ESCAPE)
        result = move()
    return result
