"""Collision-free joint-space arm motion: OMPL planning, simplification, timing.

Planning runs on a :class:`~robots.sim.arm.collision.CollisionChecker` (its own model and data
copy), so it never disturbs the simulation. The planned path is piecewise linear in joint
space; :func:`time_parameterize` times each segment with a smoothstep profile that rests at
every vertex, so the executed motion stays on the segments OMPL checked, with every joint's
peak velocity at or under its limit. Tracking by the position actuators is in
:mod:`robots.sim.arm.tracking`.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from domain.errors import BadInputError
from robots.sim.arm.collision import CollisionChecker
from skills.primitives import Collision

log = logging.getLogger(__name__)
ou.setLogLevel(ou.LOG_WARN)

PlannerName = Literal["rrtconnect", "sbl", "lbkpiece", "bkpiece", "rrt"]
# SBL (single-query, bi-directional, lazy; the paper's planner) is not exposed by the OMPL 2.x
# Python bindings; LBKPIECE1 is OMPL's planner of the same family (bi-directional, lazy).
PLANNERS: dict[PlannerName, Callable[[ob.SpaceInformation], ob.Planner]] = {
    "rrtconnect": og.RRTConnect,
    "sbl": og.LBKPIECE1,
    "lbkpiece": og.LBKPIECE1,
    "bkpiece": og.BKPIECE1,
    "rrt": og.RRT,
}

SMOOTHSTEP_PEAK = 1.5  # peak / mean velocity of s(u) = 3u^2 - 2u^3
_seeded: list[int] = []


CHECKS_PER_S = 40_000
"""Validity checks per second of a planning budget: motion planning ends after a number of
checks, not of wall-clock seconds, so a seeded run plans the same on a loaded machine (14 000
checks/s measured on 2 busy shared cores; the PR2's pregrasp for the pump on factory_trio's
assembly table needs about 27 000)."""
WALL_CAP = 5.0  # the wall-clock safety net, in multiples of the budget [s/s]


def seed_ompl(seed: int) -> None:
    """Seed OMPL's process-wide random generator, once: OMPL derives every sampler's seed from
    it, so planning is repeatable for a seed and a call order within one process (a later seed
    cannot take effect and is only logged)."""
    if not _seeded:
        ou.RNG.setSeed(seed + 1)  # OMPL wants a positive seed
        _seeded.append(seed)
    elif _seeded[0] != seed:
        log.debug("OMPL already seeded with %d; seed %d ignored", _seeded[0], seed)


class PlannerSetupError(BadInputError):
    """A planning request names an unknown planner or has malformed states."""


@dataclass(frozen=True)
class PlanResult:
    """path: joint-space waypoints (m, k), start first; empty (0, k) when no path.
    ok: exact solution found and valid; planning_time_s: wall time [s]; detail: why it failed;
    collision: which end is in collision (no search then)."""

    ok: bool
    path: NDArray[np.float64]
    planning_time_s: float
    detail: str = ""
    collision: Collision | None = None


class ArmPlanner:
    """OMPL planner in the joint space of the checker's arm joints.

    resolution: longest joint-space step [rad] between collision checks along a motion.
    """

    def __init__(
        self,
        checker: CollisionChecker,
        *,
        planner: PlannerName = "rrtconnect",
        resolution: float = 0.03,
        seed: int = 0,
    ) -> None:
        if planner not in PLANNERS:
            raise PlannerSetupError(f"unknown planner {planner!r}; choose one of {list(PLANNERS)}")
        self.checker, self.planner, self.resolution = checker, planner, resolution
        self.k = len(checker.qadr)
        self.continuous = checker.bounds[:, 1] - checker.bounds[:, 0] >= 2 * np.pi - 1e-6
        seed_ompl(seed)
        self.checks = 0

    def unwrap_goal(self, start: NDArray, goal: NDArray) -> NDArray[np.float64]:
        """The goal with each unlimited joint moved by 2*pi multiples to within pi of start."""
        g = np.array(goal, dtype=float)
        c = self.continuous
        g[c] = start[c] + (g[c] - start[c] + np.pi) % (2 * np.pi) - np.pi
        return g

    def _space(self, start: NDArray, goal: NDArray) -> ob.RealVectorStateSpace:
        lo, hi = self.checker.bounds[:, 0].copy(), self.checker.bounds[:, 1].copy()
        c = self.continuous
        lo[c] = np.minimum(start[c], goal[c]) - np.pi
        hi[c] = np.maximum(start[c], goal[c]) + np.pi
        # a joint the physics pushed a hair past its limit still starts inside the space
        lo, hi = np.minimum(lo, np.minimum(start, goal)), np.maximum(hi, np.maximum(start, goal))
        space = ob.RealVectorStateSpace(self.k)
        bounds = ob.RealVectorBounds(self.k)
        for i in range(self.k):
            bounds.setLow(i, float(lo[i]))
            bounds.setHigh(i, float(hi[i]))
        space.setBounds(bounds)
        return space

    def plan(self, start: NDArray, goal: NDArray, *, timeout_s: float = 1.0) -> PlanResult:
        """A collision-free path from ``start`` to ``goal`` (k,) [rad], within ``timeout_s``."""
        t0 = time.perf_counter()
        start = np.asarray(start, dtype=float)
        goal = self.unwrap_goal(start, goal)
        slack = self._slack(start, goal)
        if isinstance(slack, tuple):
            end, why = slack
            return PlanResult(False, np.zeros((0, self.k)), time.perf_counter() - t0, why, end)
        if self._segment_valid(start, goal, slack):
            path = np.vstack([start, goal])
            return PlanResult(True, path, time.perf_counter() - t0, "direct")
        return self._ompl(start, goal, slack, timeout_s, t0)

    def _slack(self, start: NDArray, goal: NDArray) -> float | tuple[Collision, str]:
        """0 when start and goal keep the clearance; a relaxed penetration tolerance [m] when
        one of them only passes the relaxed check; the end in collision and a message when one
        is."""
        cc = self.checker
        if cc.is_valid(start) and cc.is_valid(goal):
            return 0.0
        relaxed = 2e-3
        for end, q in ((Collision.START, start), (Collision.GOAL, goal)):
            pairs = cc.colliding_pairs(q, relaxed)
            if pairs:
                return end, f"{end.value} configuration in collision: " + ", ".join(
                    f"{a} vs {b}" for a, b in pairs[:3]
                )
        log.info("start or goal within the clearance: planning with the relaxed check")
        return relaxed

    def _segment_valid(self, a: NDArray, b: NDArray, slack: float) -> bool:
        n = max(2, int(np.ceil(np.max(np.abs(b - a)) / self.resolution)) + 1)
        return all(self.checker.is_valid(a + (b - a) * s, slack) for s in np.linspace(0, 1, n))

    def _budget(self, checks: float, wall_s: float) -> ob.PlannerTerminationCondition:
        """Stop after ``checks`` more validity checks (the same for a seed on any machine:
        runs stay deterministic under load) or, as a safety net, ``wall_s`` [s]."""
        last = self.checks + max(1, int(checks))
        by_checks = ob.PlannerTerminationCondition(lambda: self.checks >= last)
        return ob.plannerOrTerminationCondition(
            by_checks, ob.timedPlannerTerminationCondition(wall_s)
        )

    def _ompl(
        self, start: NDArray, goal: NDArray, slack: float, timeout_s: float, t0: float
    ) -> PlanResult:
        space = self._space(start, goal)
        ss = og.SimpleSetup(space)
        k = self.k

        def valid(state: ob.State) -> bool:
            self.checks += 1
            return self.checker.is_valid(np.fromiter((state[i] for i in range(k)), float, k), slack)

        ss.setStateValidityChecker(valid)
        si = ss.getSpaceInformation()
        si.setStateValidityCheckingResolution(self.resolution / space.getMaximumExtent())
        ss.setPlanner(PLANNERS[self.planner](si))
        s, g = space.allocState(), space.allocState()
        for i in range(k):
            s[i], g[i] = float(start[i]), float(goal[i])
        ss.setStartAndGoalStates(s, g)
        status = ss.solve(self._budget(timeout_s * CHECKS_PER_S, timeout_s * WALL_CAP))
        if not ss.haveExactSolutionPath():
            return PlanResult(False, np.zeros((0, k)), time.perf_counter() - t0, str(status))
        ss.simplifySolution(self._budget(0.2 * CHECKS_PER_S, 0.2 * WALL_CAP))
        path = ss.getSolutionPath()
        out = np.array(
            [[path.getState(j)[i] for i in range(k)] for j in range(path.getStateCount())]
        )
        out = shortcut(out, lambda a, b: self._segment_valid(a, b, slack))
        return PlanResult(True, out, time.perf_counter() - t0, "planned")


def shortcut(path: NDArray, segment_ok: Callable[[NDArray, NDArray], bool]) -> NDArray:
    """Drop interior waypoints whose neighbours connect directly (greedy, from the start)."""
    out = [path[0]]
    i = 0
    while i < len(path) - 1:
        j = len(path) - 1
        while j > i + 1 and not segment_ok(path[i], path[j]):
            j -= 1
        out.append(path[j])
        i = j
    return np.array(out)


@dataclass(frozen=True)
class Trajectory:
    """A timed joint path: waypoints (m, k) [rad], arrival times (m,) [s] from 0."""

    waypoints: NDArray[np.float64]
    times: NDArray[np.float64]

    @property
    def duration(self) -> float:
        return float(self.times[-1])

    def sample(self, t: float) -> NDArray[np.float64]:
        """Joint reference (k,) at time ``t`` [s]: smoothstep between consecutive waypoints."""
        if t >= self.times[-1]:
            return self.waypoints[-1].copy()
        i = int(np.searchsorted(self.times, t, side="right")) - 1
        i = max(i, 0)
        u = (t - self.times[i]) / (self.times[i + 1] - self.times[i])
        s = u * u * (3.0 - 2.0 * u)
        return self.waypoints[i] + s * (self.waypoints[i + 1] - self.waypoints[i])


def time_parameterize(
    path: NDArray, vmax: NDArray, *, speed: float = 0.5, min_segment_s: float = 0.1
) -> Trajectory:
    """Time a piecewise-linear path (m, k) so that every joint's peak velocity is at most
    ``speed * vmax`` (k,) [rad/s]; each segment takes at least ``min_segment_s`` [s]."""
    d = np.abs(np.diff(path, axis=0))  # (m-1, k)
    seg = np.max(SMOOTHSTEP_PEAK * d / (speed * np.asarray(vmax)), axis=1, initial=0.0)
    seg = np.maximum(seg, min_segment_s)
    return Trajectory(np.asarray(path, float), np.concatenate([[0.0], np.cumsum(seg)]))
