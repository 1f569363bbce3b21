"""The guard of a staged drive (:class:`skills.context.Guard`): the drive starts before the
robot holding its station has left, and its skill waits near the station until the dispatcher
releases it (see :mod:`planner.execution.dispatch`)."""

from __future__ import annotations

import functools
import itertools
from typing import Protocol

from domain.world.model import World
from planner.planning.schedule import Schedule, Scheduled
from robots.profiles import get_profile
from robots.sim.base.routes import route_points

RELEASE_SLACK_S = 60.0  # [s] a staged drive waits this much longer than twice the planned wait
Segment = tuple[tuple[float, float], tuple[float, float]]  # two floor points [m]


class Departures(Protocol):
    """What a guard asks of the dispatcher: its clock, whether it stops, who has left."""

    @property
    def stopping(self) -> bool:
        """No new step starts (one failed, or a stop was asked)."""
        ...

    def now(self) -> float:
        """The run's clock [s]."""
        ...

    def has_left(self, step: Scheduled) -> bool:
        """Whether the robot of drive ``step`` is away from the station it leaves."""
        ...

    def record(self, event: str, **fields: object) -> None:
        """Write a trace event."""
        ...


class Release:
    """Released once every drive it waits for has started, the release lag has passed and that
    robot has left the station; never once the run stops (a step failed or a stop was asked)
    before one of them started, or when one of them ended with its robot still there."""

    def __init__(
        self,
        d: Departures,
        world: World,
        s: Scheduled,
        sched: Schedule,
        started: dict[int, float],
        done: set[int],
    ) -> None:
        self.d, self.world, self.s, self.sched = d, world, s, sched
        self.started, self.done = started, done
        self.timeout_s = 2 * ((s.entry_s or s.start_s) - s.start_s) + RELEASE_SLACK_S
        self.at: float | None = None  # when it was released [s]

    @functools.cached_property
    def ways_out(self) -> tuple[Segment, ...]:
        """The routes (layout alone) the drives it waits for take, as segments; asked by a
        skill that goes to wait somewhere."""
        return tuple(w for i in self.s.released_by for w in self._ways(self.sched.steps[i]))

    def _ways(self, other: Scheduled) -> list[Segment]:
        b, robot = other.call.binding, self.world.robot(other.robot)
        profile = get_profile(robot.model)
        ends = []
        for key in ("origin", "station"):
            st = self.world.stations.get(str(b.get(key)))
            ends.append(profile.skill.model.base_at(st.pose) if st is not None else robot.pose)
        points = route_points(self.world, profile, ends[0], ends[1])
        return list(itertools.pairwise(points)) or [((ends[0].t[0], ends[0].t[1]),) * 2]

    def awaited(self) -> list[int]:
        """The drives whose robots it waits to see leave now: started, its lag after them
        passed (the dispatcher localises their robots)."""
        if self.at is not None:
            return []
        now = self.d.now()
        return [
            i
            for i in self.s.released_by
            if i in self.started and now >= self.started[i] + self.s.lag_s(i) - 1e-9
        ]

    def released(self) -> bool | None:
        if self.at is not None:
            return True
        for i in self.s.released_by:
            if i not in self.started:
                return None if self.d.stopping else False
            if self.d.now() < self.started[i] + self.s.lag_s(i) - 1e-9:
                return False
            if not self.d.has_left(self.sched.steps[i]):
                return None if i in self.done else False
        self.at = self.d.now()
        self.d.record(
            "released", robot=self.s.robot, plan_step=self.s.index + 1, t=round(self.at, 4)
        )
        return True

    def times(self) -> list[float]:
        """When it may be released next, as far as the clock goes [s]."""
        return [self.started[i] + self.s.lag_s(i) for i in self.s.released_by if i in self.started]
