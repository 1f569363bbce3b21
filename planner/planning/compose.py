"""One plan from one plan per robot: the robots' own plans merged on a simulated clock.

Given an allocation of the goal's clauses to robots, each robot's clauses are planned with that
robot alone acting; the plans are then merged by a list scheduler that plays them forward in
time, every robot starting its next step as soon as it can, where a station holds one robot: a
drive to a station another robot stands at waits until that robot drives away (and is timed to
arrive after it arrives where it goes), and a robot whose plan is done, or which waits for a
station held by a robot waiting for its own, moves to a free station first (a detour the
single-robot plans could not know about). The merged steps in order of their start times form
the plan, checked against the declared conditions from the initial state before it is used.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from domain.actions import ActionSchema
from domain.goals.goal import Goal
from domain.pddl.export import PlannedAction
from domain.predicates import OFF_STATION
from domain.world.model import World
from planner.planning.costs import duration_s
from skills.library import get_skill, planning_schemas
from skills.results import SkillCall

log = logging.getLogger(__name__)

MAX_ROUNDS = 500  # scheduler iterations (a guard; a merge needs a few per step)


def actions_of(calls: Sequence[SkillCall]) -> list[PlannedAction]:
    """Bound skill calls back to planned actions (entity arguments only)."""
    out = []
    for c in calls:
        schema = get_skill(c.skill).schema(c.schema)
        b = c.binding
        out.append(PlannedAction(schema, {p.name: str(b[p.name]) for p in schema.entity_params}))
    return out


@dataclass
class _Robot:
    id: str
    queue: list[PlannedAction]
    at: str  # station (or OFF_STATION)
    free_at: float = 0.0
    placed: list[tuple[float, PlannedAction]] = field(default_factory=list)


def _drive_schema(holding: bool) -> ActionSchema:
    name = "drive_to_station_holding" if holding else "drive_to_station"
    return next(s for s in planning_schemas() if s.name == name)


def _dur(world: World, a: PlannedAction) -> float:
    return duration_s(world, a.schema.skill, a.binding)


def _dest(a: PlannedAction) -> str | None:
    return a.binding.get("station") if a.schema.chain is not None else None


def merge(
    world: World, plans: Mapping[str, list[PlannedAction]], priority: Sequence[str] = ()
) -> list[PlannedAction] | None:
    """The robots' plans merged (see the module docstring), or None when the merge is stuck.
    ``priority``: robots in the order they take a station several of them need (a robot waits
    for those before it that still have to go there); by default, whoever can go first."""
    rank = {r: k for k, r in enumerate(priority)}
    robots = {
        r: _Robot(r, list(plans.get(r, [])), world.robot(r).station or OFF_STATION)
        for r in sorted(world.robots)
    }
    holder = {rb.at: rb.id for rb in robots.values() if rb.at != OFF_STATION}
    left: dict[str, tuple[float, float]] = {}  # station -> (departure start, its duration)
    holding = {r: world.held_by(r) is not None for r in robots}
    for _ in range(MAX_ROUNDS):
        active = [rb for rb in robots.values() if rb.queue]
        if not active:
            return _ordered(robots)
        best: tuple[float, str] | None = None
        for rb in active:
            if _yields(rb, active, rank):
                continue
            t = _start(world, rb, holder, left)
            if t is not None and (best is None or (t, rb.id) < best):
                best = (t, rb.id)
        if best is None:
            if not _detour(world, robots, holder, left, holding):
                return None
            continue
        rb = robots[best[1]]
        a = rb.queue.pop(0)
        _place(world, rb, a, best[0], holder, left, holding)
    return None


def _yields(rb: _Robot, active: Sequence[_Robot], rank: Mapping[str, int]) -> bool:
    """Whether ``rb``'s next drive waits for a robot ranked before it that still has to go to
    the same station."""
    dst = _dest(rb.queue[0])
    if dst is None or rb.id not in rank:
        return False
    return any(
        rank.get(o.id, len(rank)) < rank[rb.id] and any(_dest(a) == dst for a in o.queue)
        for o in active
        if o is not rb
    )


def _start(
    world: World, rb: _Robot, holder: dict[str, str], left: dict[str, tuple[float, float]]
) -> float | None:
    a = rb.queue[0]
    dst = _dest(a)
    if dst is None or holder.get(dst) in (None, rb.id):
        t = rb.free_at
        if dst is not None and dst in left:  # timed to arrive after the last one left
            dep, d = left[dst]
            t = max(t, dep + max(0.0, d - _dur(world, a)))
        return t
    return None  # held by another robot: wait for it to drive away


def _place(
    world: World,
    rb: _Robot,
    a: PlannedAction,
    t: float,
    holder: dict[str, str],
    left: dict[str, tuple[float, float]],
    holding: dict[str, bool],
) -> None:
    d = _dur(world, a)
    dst = _dest(a)
    if dst is not None:
        if holder.get(rb.at) == rb.id:
            del holder[rb.at]
            left[rb.at] = (t, d)
        holder[dst] = rb.id
        rb.at = dst
    if a.schema.skill == "pick":
        holding[rb.id] = True
    elif a.schema.skill == "place":
        holding[rb.id] = False
    rb.placed.append((t, a))
    rb.free_at = t + d


def _detour(
    world: World,
    robots: dict[str, _Robot],
    holder: dict[str, str],
    left: dict[str, tuple[float, float]],
    holding: dict[str, bool],
) -> bool:
    """Move a robot that holds a station another robot waits for to a free station."""
    wanted = {str(_dest(rb.queue[0])) for rb in robots.values() if rb.queue and _dest(rb.queue[0])}
    free = sorted(s for s in world.stations if s not in holder and s not in wanted)
    if not free:
        return False
    for station in sorted(wanted):
        blocker = robots.get(holder.get(str(station), ""))
        if blocker is None:
            continue
        if holding[blocker.id] and not world.robot(blocker.id).capabilities.may_drive_holding:
            continue
        schema = _drive_schema(holding[blocker.id])
        go = min(
            free,
            key=lambda s: duration_s(
                world, "drive_to_station", {"robot": blocker.id, "origin": blocker.at, "station": s}
            ),
        )
        drive = PlannedAction(schema, {"robot": blocker.id, "station": go, "origin": blocker.at})
        _place(world, blocker, drive, blocker.free_at, holder, left, holding)
        _fix_origins(blocker)
        return True
    return False


def _fix_origins(rb: _Robot) -> None:
    """After a detour, the robot's next drive starts from where the detour ended."""
    for k, a in enumerate(rb.queue):
        if a.schema.chain is not None:
            src, _ = a.schema.chain
            rb.queue[k] = PlannedAction(a.schema, {**a.binding, src: rb.at})
            return


def _ordered(robots: Mapping[str, _Robot]) -> list[PlannedAction]:
    steps = [(t, r, k, a) for r, rb in robots.items() for k, (t, a) in enumerate(rb.placed)]
    return [a for _, _, _, a in sorted(steps, key=lambda s: (s[0], s[1], s[2]))]


def unbound(actions: Sequence[PlannedAction]) -> list[SkillCall]:
    """Calls with the entity arguments only (enough to schedule: durations ignore x, y)."""
    return [SkillCall.make(a.schema.skill, a.schema.name, a.binding) for a in actions]


def subgoal(goal: Goal, clauses: Sequence[int]) -> Goal:
    return Goal(tuple(goal.clauses[i] for i in clauses))
