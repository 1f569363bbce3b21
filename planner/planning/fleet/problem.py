"""The fleet model's input and output as plain data (seconds, station ids): what the CP-SAT
model (:mod:`planner.planning.fleet.model`) solves and a brute force can check."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import Enum


@dataclass(frozen=True)
class Option:
    """``robot`` doing transport ``task`` by one of its chains: after its approach drive to
    ``src``, the chain's body takes ``body_s`` [s]; its drive from ``src`` (``drive_s`` [s])
    arrives at ``dst`` ``arrive_s`` [s] into the body. ``first``: a transport under way (the
    robot holds the object, at ``src``): the robot's first, with no approach."""

    task: int
    robot: str
    src: str
    dst: str
    body_s: float
    arrive_s: float
    first: bool = False
    drive_s: float = 0.0

    @property
    def drives(self) -> bool:
        """Whether the body drives from ``src`` to ``dst`` (not a transport under way that is
        at its destination already)."""
        return self.src != self.dst


@dataclass(frozen=True)
class Fleet:
    """``start``: each acting robot's station (or a spot off every station); ``travel``:
    (robot, from, to) -> the approach drive's seconds [s] (0 when from == to); ``held``:
    stations robots that do not act stand at (for the whole plan); ``park_s``: the seconds [s]
    of a robot's drive off a station to a spot off every station (robots missing: they cannot
    park); a drive from there is timed as from the station it parked off. ``leave_s``: per
    robot, the seconds [s] from the start of a drive until it is clear of the station it
    leaves (missing: 0). A robot holds a station from its approach window (the last
    :func:`planner.planning.schedule.stage_s` of the drive in) until it is clear of it."""

    tasks: int
    robots: tuple[str, ...]
    start: Mapping[str, str]
    options: tuple[Option, ...]
    travel: Mapping[tuple[str, str, str], float]
    held: tuple[str, ...] = ()
    park_s: Mapping[str, float] = field(default_factory=dict)
    leave_s: Mapping[str, float] = field(default_factory=dict)

    def options_of(self, robot: str) -> list[int]:
        return [k for k, o in enumerate(self.options) if o.robot == robot]


class SolveStatus(Enum):
    OPTIMAL = "optimal"  # the makespan is proven least
    FEASIBLE = "feasible"  # a solution within the time limit; bound_s says how far it may be
    INFEASIBLE = "infeasible"  # no solution of the model exists
    UNKNOWN = "unknown"  # no solution found within the time limit


@dataclass(frozen=True)
class Visit:
    """One option taken: its approach drive leaves at ``depart_s``, its body starts at
    ``start_s`` [s]; ``park``: the robot parks off the destination after it. ``at_s``: where
    its drives (the approach, the body's, the park) go in the sequential plan [s], each between
    the drive's start and end, so that a robot leaves a station in the plan before the next
    one drives in (see :mod:`planner.planning.fleet.model`); None: at its end. ``wait_s``: the
    body's drive waits that long [s] near its destination before it drives in (staged)."""

    option: int
    depart_s: float
    start_s: float
    park: bool = False
    at_s: tuple[float, float, float] | None = None
    wait_s: float = 0.0


@dataclass(frozen=True)
class Solution:
    """``order``: per robot, the options it does in order; ``makespan_s``/``sum_s``: the
    model's makespan and sum of durations (drives included) [s]; ``value_s``: the one of them
    minimised first; ``bound_s``: the solver's proven lower bound on ``value_s`` [s]."""

    status: SolveStatus
    order: Mapping[str, tuple[Visit, ...]]
    makespan_s: float
    sum_s: float
    bound_s: float
    value_s: float = 0.0

    @property
    def found(self) -> bool:
        return self.status in (SolveStatus.OPTIMAL, SolveStatus.FEASIBLE)

    @property
    def gap(self) -> float:
        """(value - bound) / value: 0 when proven optimal."""
        return (self.value_s - self.bound_s) / self.value_s if self.value_s else 0.0
