"""Navigation's state machine as data: its phases, the events a control period finds, and the
transitions between them (:func:`transition`, a pure function of the three and the budget),
and what one step reports (:class:`NavStep`).

The navigation (:class:`robots.sim.base.navigation.Navigation`) runs the phase it is in for one
control period, which finds an event; :func:`transition` names the next phase. The budget
(:class:`Used` against :class:`Limits`) bounds the waits that let the route go on, the new routes
round robots that stay in the way, and the shorter ways taken on the way. No MuJoCo here.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from enum import Enum

from domain.errors import SkillplanError
from skills.primitives import NavigationResult


class Phase(Enum):
    """What the navigation does now."""

    WAIT_FOR_WAY = "wait_for_way"  # no route yet; others move: stand, plan again every second
    DRIVE = "drive"  # follow the legs of the route
    WAIT = "wait"  # stand while another robot is in the way ahead
    REROUTE = "reroute"  # plan a new route round the robot that stays in the way
    SHORTCUT = "shortcut"  # take the way found on the way (shorter, or round another's way)
    SETTLE = "settle"  # fine alignment on the goal
    DONE = "done"  # settled on the goal (the result says whether within tolerance)
    FAILED = "failed"  # no way, blocked, out of time or stopped by the caller

    @property
    def at_rest(self) -> bool:
        """Whether the base brakes to standstill before the phase begins."""
        return self in _AT_REST

    @property
    def final(self) -> bool:
        return self in (Phase.DONE, Phase.FAILED)


_AT_REST = frozenset({Phase.WAIT, Phase.REROUTE, Phase.DONE, Phase.FAILED})


class Event(Enum):
    """What one step of a phase found."""

    GOING_ON = "going_on"  # nothing new (a control period went by, or no way yet): go on
    ROUTE_FOUND = "route_found"  # a plan gave legs
    NO_ROUTE = "no_route"  # a plan gave none (and waiting for one is over)
    NO_ROUTE_YET = "no_route_yet"  # a new route round a robot: none, while others move
    LEGS_DONE = "legs_done"  # the end of the last leg is reached
    ROBOT_IN_WAY = "robot_in_way"  # another robot is in the way ahead, or about to cross it
    SHORTER_WAY = "shorter_way"  # the others moved: a much shorter way is free now
    SIDESTEP = "sidestep"  # a robot it gives way to comes its way: a way round that robot's way
    HALTED = "halted"  # touched something, an object in the way, no progress, time up, stopped
    WAY_CLEAR = "way_clear"  # the robot waited for left the way ahead
    STANDS_STILL = "stands_still"  # the robot waited for stands still in the way
    WAIT_OVER = "wait_over"  # waited the longest wait
    TAKEN = "taken"  # the shorter way replaced the route
    SETTLED = "settled"  # on the goal, or as near as the retries get it
    OFF_THE_LINE = "off_the_line"  # a differential base settled beside the goal: approach again
    FINISHED = "finished"  # the result is made (DONE, FAILED)


@dataclass(frozen=True)
class Limits:
    """At most ``waits`` waits after which the route went on, ``reroutes`` new routes round
    robots that stay in the way, ``shortcuts`` shorter ways taken, ``retries`` new approaches
    after settling beside the goal and ``sidesteps`` ways round the way of a robot it gives way
    to, per navigation."""

    waits: int
    reroutes: int
    shortcuts: int
    retries: int
    sidesteps: int = 0


@dataclass(frozen=True)
class Used:
    """How much of the :class:`Limits` one navigation used so far."""

    waits: int = 0
    reroutes: int = 0
    shortcuts: int = 0
    retries: int = 0
    sidesteps: int = 0


@dataclass(frozen=True)
class NavStep:
    """One step of a navigation: the ``phases`` it went through (the last is the one it is in
    now); ``braking``: its control period braked the base to rest before that phase begins;
    once the phase is DONE or FAILED, the ``result``."""

    phases: tuple[Phase, ...]
    result: NavigationResult | None = None
    braking: bool = False

    @property
    def phase(self) -> Phase:
        return self.phases[-1]


def transition(phase: Phase, event: Event, used: Used, limits: Limits) -> tuple[Phase, Used]:
    """The phase after ``event`` in ``phase``, and the budget used then. Raises SkillplanError
    for an event the phase cannot find (a bug)."""
    if event is Event.GOING_ON:
        return phase, used
    if event is Event.HALTED:
        return Phase.FAILED, used
    match phase, event:
        case ((Phase.WAIT_FOR_WAY | Phase.REROUTE), Event.ROUTE_FOUND):
            return Phase.DRIVE, used
        case ((Phase.WAIT_FOR_WAY | Phase.REROUTE), Event.NO_ROUTE):
            return Phase.FAILED, used
        case Phase.REROUTE, Event.NO_ROUTE_YET:
            return Phase.WAIT_FOR_WAY, used
        case Phase.DRIVE, Event.LEGS_DONE:
            return Phase.SETTLE, used
        case Phase.DRIVE, Event.SHORTER_WAY if used.shortcuts < limits.shortcuts:
            return Phase.SHORTCUT, replace(used, shortcuts=used.shortcuts + 1)
        case Phase.DRIVE, Event.SIDESTEP if used.sidesteps < limits.sidesteps:
            return Phase.SHORTCUT, replace(used, sidesteps=used.sidesteps + 1)
        case Phase.DRIVE, Event.SIDESTEP:
            return transition(phase, Event.ROBOT_IN_WAY, used, limits)
        case Phase.DRIVE, Event.ROBOT_IN_WAY if used.waits < limits.waits:
            return Phase.WAIT, used
        case (Phase.DRIVE, Event.ROBOT_IN_WAY) | (
            Phase.WAIT,
            Event.STANDS_STILL | Event.WAIT_OVER,
        ):
            return _reroute(used, limits)
        case Phase.WAIT, Event.WAY_CLEAR:
            return Phase.DRIVE, replace(used, waits=used.waits + 1)
        case Phase.SHORTCUT, Event.TAKEN:
            return Phase.DRIVE, used
        case Phase.SETTLE, Event.SETTLED:
            return Phase.DONE, used
        case Phase.SETTLE, Event.OFF_THE_LINE if used.retries < limits.retries:
            return Phase.DRIVE, replace(used, retries=used.retries + 1)
        case Phase.SETTLE, Event.OFF_THE_LINE:
            return Phase.DONE, used
        case ((Phase.DONE | Phase.FAILED), Event.FINISHED):
            return phase, used
    raise SkillplanError(f"navigation: no transition from {phase.value} on {event.value}")


def _reroute(used: Used, limits: Limits) -> tuple[Phase, Used]:
    """A new route round the robot in the way, while the budget lasts; else give up."""
    if used.reroutes < limits.reroutes:
        return Phase.REROUTE, replace(used, reroutes=used.reroutes + 1)
    return Phase.FAILED, used
