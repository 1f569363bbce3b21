"""Whether the tool can make a straight motion from an arm configuration with the arm's links
clear of everything: the check behind ``move_arm(..., then=Approach)``.

The straight motion itself (:mod:`robots.sim.arm.cartesian`) follows its reference by
differential IK from where the arm is, so the configurations it passes through are decided by
the configuration it starts from: with a redundant arm, a pregrasp solution with the elbow low
drives the elbow into the table on the way down while the tool, and the wrist's force sensor,
feel nothing. The check replays that IK along the line in ``STEP`` increments (the joints it
passes through; the servo lag aside) and checks each configuration's links
(:meth:`~robots.sim.arm.collision.CollisionChecker.link_collisions`).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import mink
import numpy as np
from numpy.typing import NDArray

from domain.world.pose import Pose
from robots.sim.arm.collision import CollisionChecker
from robots.sim.arm.ik import IKSolver

STEP = 0.01  # [m] along the line between checked configurations
ITERS = 3  # IK steps per increment
TOLERANCE = 0.01  # [m] the Cartesian motion's own IK tolerance (CartesianLimits.ik_tol)


def blocked(
    ik: IKSolver,
    checker: CollisionChecker,
    qpos: NDArray[np.float64],
    start: Pose,
    direction: NDArray[np.float64],
    distance: float,
    ignorable: Callable[[tuple[str, str]], bool] | None = None,
) -> str | None:
    """Why the tool cannot move ``distance`` [m] along ``direction`` (world, unit) from ``start``
    (its pose at full configuration ``qpos`` (nq,)) with the links clear, or None when it can;
    ``ignorable``: contacts (pairs of names) that do not count."""
    q = np.array(qpos, dtype=float)
    n = max(1, math.ceil(distance / STEP))
    for k in range(1, n + 1):
        s = distance * k / n
        target = Pose(tuple(start.t + direction * s), start.quat)
        ik.config.update(q)
        ik.set_target(target)
        try:
            for _ in range(ITERS):
                ik.step(1.0)
        except mink.NoSolutionFound:
            return f"no IK {s:.3f} m along the approach"
        q = ik.config.q.copy()
        if ik.errors(target)[0] > TOLERANCE:
            return f"the arm cannot follow the approach {s:.3f} m along it"
        pairs = checker.link_collisions(q[checker.qadr])
        if ignorable is not None:
            pairs = [p for p in pairs if not ignorable(p)]
        if pairs:
            a, b = pairs[0]
            return f"{a} hits {b} {s:.3f} m along the approach"
    return None
