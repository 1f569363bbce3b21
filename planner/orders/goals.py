"""The goal a fleet plans: the conjunction of the orders in hand, and what each step serves.

- :func:`conjunction`: the clauses of several goals as one :class:`~domain.goals.goal.Goal`
  (their ``distinct`` groups shifted to the joined clause indices, cleared surfaces and
  addressed robots joined);
- :func:`things`: the world entities a goal is about (the first argument of every clause's
  options: the objects moved, the robots sent);
- :func:`serving`: per step of a plan, the orders it serves: a step whose binding names one of
  an order's things serves it; a step naming none (a drive) serves what its robot's next step
  serves (its last one's when none follows);
- :func:`put_down_place`: where a robot leaves an object it holds for a cancelled order: the
  surface of the station nearest to it that has room for the object (not one the order named).
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence

from domain.goals.capacity import has_room
from domain.goals.goal import Goal, options_of
from domain.world.entities import InGripper, OnSurface
from domain.world.model import World
from skills.results import SkillCall


def conjunction(goals: Sequence[Goal], text: str = "") -> Goal:
    """All ``goals`` at once (clause order: theirs, one after the other)."""
    clauses: list = []
    distinct: list[tuple[int, ...]] = []
    cleared: list[str] = []
    handlers: list[tuple[str, str]] = []
    for g in goals:
        base = len(clauses)
        clauses += g.clauses
        distinct += [tuple(base + k for k in group) for group in g.distinct]
        cleared += [s for s in g.cleared if s not in cleared]
        handlers += [h for h in g.handlers if h not in handlers]
    return Goal(tuple(clauses), text, tuple(distinct), tuple(cleared), tuple(handlers))


def places(goal: Goal) -> frozenset[str]:
    """The places ``goal``'s clauses name (each option's last argument)."""
    return frozenset(a.args[-1] for c in goal.clauses for a in options_of(c) if len(a.args) > 1)


def things(goal: Goal) -> frozenset[str]:
    """The entities ``goal``'s clauses are about (each option's first argument)."""
    return frozenset(a.args[0] for c in goal.clauses for a in options_of(c) if a.args)


def step_things(call: SkillCall) -> frozenset[str]:
    """The entities a step's binding names, its robot left out."""
    robot = call.binding.get("robot")
    return frozenset(str(v) for k, v in call.binding.items() if k != "robot" and v != robot)


def serving(
    calls: Sequence[SkillCall], about: Mapping[str, frozenset[str]]
) -> list[tuple[str, ...]]:
    """Per call, the ids of the orders it serves (``about``: each order's :func:`things`)."""
    own = [
        tuple(o for o, t in about.items() if t & (step_things(c) | _robot_goal(c, t)))
        for c in calls
    ]
    out = list(own)
    for i, c in enumerate(calls):
        if own[i]:
            continue
        robot = c.binding.get("robot")
        later = [own[j] for j in range(i + 1, len(calls)) if calls[j].binding.get("robot") == robot]
        earlier = [own[j] for j in range(i) if calls[j].binding.get("robot") == robot]
        out[i] = next((s for s in later if s), next((s for s in reversed(earlier) if s), ()))
    return out


def _robot_goal(call: SkillCall, about: frozenset[str]) -> frozenset[str]:
    """The step's robot when the order is about that robot (a robot sent to a station)."""
    robot = str(call.binding.get("robot"))
    return frozenset({robot}) if robot in about else frozenset()


def holder_of(world: World, obj: str) -> str | None:
    """The robot holding ``obj`` in its gripper or on its platform (None: it rests elsewhere)."""
    where = world.objects[obj].location
    if isinstance(where, InGripper):
        return where.robot
    if isinstance(where, OnSurface):
        return world.surfaces[where.surface].carried_by
    return None


def put_down_place(world: World, obj: str, robot: str, avoid: Collection[str] = ()) -> str | None:
    """The station surface nearest to ``robot`` with room for ``obj``, other than ``avoid``
    (the places the cancelled order named: a cancel does not deliver); None: none has."""
    here = world.robot(robot).pose
    best: tuple[float, str] | None = None
    for s in world.surfaces.values():
        if s.station is None or s.carried_by is not None or s.id in avoid:
            continue
        items = [o.id for o in world.objects_on(s.id)] + [obj]
        if not has_room(world, s.id, items):
            continue
        d = here.distance(world.stations[s.station].pose)
        if best is None or d < best[0]:
            best = (d, s.id)
    return None if best is None else best[1]
