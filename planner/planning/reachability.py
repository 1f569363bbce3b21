"""The relaxed-reachability check: an unsolvable goal refused before any search.

Two checks, each a necessary condition of a plan, so a refusal is always right:

1. capacity counting (domain/goals/capacity.py): the clauses that each put an object on one
   surface fit on it together;
2. delete relaxation over the grounded task (planner/planning/grounding.py): every clause has an
   option reachable when no skill's effect is ever undone, and the options of a ``distinct``
   group are reachable for pairwise different things.

A refusal names the clause, the cause and what would make the goal solvable; the reason of an
unreachable atom is read off the world's static facts (which robot may place where, reach,
which robots act, the objects addressed to a robot). Both checks together take milliseconds:
one fixpoint over the ground operators, no search.
"""

from __future__ import annotations

from collections.abc import Sequence

from domain.goals.capacity import over_capacity
from domain.goals.goal import AnyOf, Clause, Goal, options_of
from domain.goals.refusal import Cause, Refusal
from domain.pddl.export import extra_goals
from domain.predicates import Atom
from domain.world.entities import Missing
from domain.world.model import World
from planner.planning.grounding import GroundTask, ground
from skills.library import planning_schemas


def refusal(world: World, goal: Goal, task: GroundTask) -> Refusal | None:
    """Why ``goal`` cannot be met in ``world`` by ``task``'s robots, or None when the relaxed
    checks pass (the goal may still be unsolvable: only a search can tell)."""
    full = over_capacity(world, goal)
    if full is not None:
        return full
    reached = relaxed_fixpoint(task)
    acting = _acting(task)
    open_: list[tuple[Atom, ...]] = []
    for clause in goal.clauses:
        ok = tuple(o for o in options_of(clause) if (o in reached) == o.positive)
        if not ok:
            return _unreachable(world, goal, clause, acting, task)
        open_.append(ok)
    for atom in extra_goals(world, goal):
        if atom not in reached:
            return _platform_stays(world, atom, acting)
    for group in goal.distinct:
        probe = Goal(tuple(AnyOf(open_[k]) for k in group), distinct=(tuple(range(len(group))),))
        if not probe.satisfied(lambda a: True):
            return _too_few(world, goal, group, open_)
    return None


def relaxed_fixpoint(task: GroundTask) -> frozenset[Atom]:
    """The atoms true in some state when no delete ever happens (from ``task.init``)."""
    reached = set(task.init)
    waiting = [op for op in task.ops if op.option is None]
    while True:
        later = [op for op in waiting if not op.pre <= reached]
        for op in waiting:
            if op.pre <= reached:
                reached |= op.add
        if len(later) == len(waiting):
            return frozenset(reached)
        waiting = later


def _acting(task: GroundTask) -> tuple[str, ...]:
    return tuple(sorted({a.args[0] for a in task.world_facts if a.predicate == "robot_at"}))


def said(clause: Clause) -> str:
    """The clause as the goal says it: its phrase, else 'box1 on table_2' or a choice."""
    if isinstance(clause, AnyOf) and clause.phrase:
        return clause.phrase
    words = {"on": "on", "robot_at": "at", "holding": "holding"}
    return " or ".join(f"{a.args[0]} {words.get(a.predicate, a.predicate)} {a.args[1]}" for a in options_of(clause))  # fmt: skip


def _unreachable(
    world: World, goal: Goal, clause: Clause, acting: Sequence[str], task: GroundTask
) -> Refusal:
    atom = options_of(clause)[0]
    found = {o: _why(world, goal, o, acting, task) for o in options_of(clause)}
    idle = dict.fromkeys(
        b for o, why in found.items() if why is None for b in _idle_in_the_way(world, o, acting)
    )
    if idle:  # nothing static in the way, but a robot that does not act stands where it must
        reason = "; ".join(
            f"{r} stands at {s}, where {why}, and does not act in this plan (one robot a station)"
            for r, s, why in idle
        )
        names = ", ".join(dict.fromkeys(r for r, _, _ in idle))
        way_out = f"Let {names} act (drop --robot) so it can make way, or move it first"
        return Refusal(said(clause), Cause.REACH, reason, way_out)
    reasons = dict.fromkeys(why or _no_way(o) for o, why in found.items())
    way_out = _way_out(atom, task, acting, world)
    return Refusal(said(clause), Cause.REACH, "; ".join(reasons), way_out)


def _item(atom: Atom) -> str:
    """The object an "on" or "holding" atom is about."""
    return atom.args[1] if atom.predicate == "holding" else atom.args[0]


def _no_way(atom: Atom) -> str:
    """The reason of an atom no static fact rules out."""
    if atom.predicate == "robot_at":
        return f"{atom.args[0]} cannot drive to {atom.args[1]}"
    return f"no acting robot that can pick {_item(atom)} can get to where it must go"


def _idle_in_the_way(world: World, atom: Atom, acting: Sequence[str]) -> list[tuple[str, str, str]]:
    """(robot, station, what is worked there) for each robot that does not act and stands at a
    station ``atom`` needs: the item's station and its destination's, or the robot's goal."""
    needs: list[tuple[str, str]] = []  # (station, what is worked there)
    if atom.predicate == "robot_at":
        needs.append((atom.args[1], f"{atom.args[0]} must go"))
    elif atom.predicate in ("on", "holding"):
        item = _item(atom)
        here = world.surfaces.get(getattr(world.objects[item].location, "surface", ""))
        if here is not None and here.station is not None:
            needs.append((here.station, f"{item} must be picked from {here.id}"))
        there = world.surfaces.get(atom.args[1]) if atom.predicate == "on" else None
        if there is not None and there.station is not None:
            needs.append((there.station, f"{item} must be placed on {there.id}"))
    standing = {r.station: r.id for r in world.robots.values() if r.id not in acting and r.station}
    return [(standing[s], s, why) for s, why in needs if s in standing]


def _why(
    world: World, goal: Goal, atom: Atom, acting: Sequence[str], task: GroundTask
) -> str | None:
    """What static fact keeps ``atom`` out of reach; None when none does (see ``_no_way``)."""
    facts = task.world_facts
    if atom.predicate in ("robot_at", "holding") and atom.args[0] not in acting:
        return f"{atom.args[0]} does not act in this plan (acting: {', '.join(acting) or 'none'})"
    if atom.predicate == "robot_at":
        return None
    item = _item(atom)
    if isinstance(world.objects[item].location, Missing):
        return f"{item} is missing: no robot has seen it where the world model had it"
    handler = dict(goal.handlers).get(item)
    if handler is not None and handler not in acting:
        return f"{item} is addressed to {handler}, which does not act in this plan"
    carrier = _carrier_of(world, item)
    if carrier is not None and carrier not in acting:
        return f"{item} rests on {carrier}'s platform, and {carrier} does not act in this plan"
    if atom.predicate == "holding":
        return _cannot_pick(world, item, [atom.args[0]], facts)
    surface = world.surface(atom.args[1])
    if surface.carried_by is not None:
        if surface.carried_by not in acting:
            return (
                f"{surface.id} is carried by {surface.carried_by}, which does not act in this plan"
            )
        return _cannot_pick(world, item, acting, facts)
    placers = [r for r in acting if Atom("may_place", (r, surface.id)) in facts]
    if not placers:
        return _cannot_place(world, surface.id, acting, handler)
    return _cannot_pick(world, item, placers, facts)


def _carrier_of(world: World, item: str) -> str | None:
    """The robot whose platform ``item`` rests on (only that robot picks it from there)."""
    location = world.objects[item].location
    surface = world.surfaces.get(getattr(location, "surface", ""))
    return surface.carried_by if surface is not None else None


def _cannot_place(world: World, surface: str, acting: Sequence[str], handler: str | None) -> str:
    if handler is not None and (handler, surface) in world.cannot_place:
        return f"{surface} is out of reach of {handler}, the robot the clause is addressed to"
    if not acting:
        return "no robot acts in this plan"
    return f"{surface} is out of reach of every acting robot ({', '.join(acting)})"


def _cannot_pick(
    world: World, item: str, robots: Sequence[str], facts: frozenset[Atom]
) -> str | None:
    reach = [r for r in robots if Atom("may_reach", (r, item)) in facts]
    if not reach:
        return f"{item} is out of reach of {', '.join(robots) or 'every acting robot'}"
    return None


def _placeable(task: GroundTask) -> list[str]:
    return sorted({a.args[1] for a in task.world_facts if a.predicate == "may_place"})


def _way_out(atom: Atom, task: GroundTask, acting: Sequence[str], world: World) -> str:
    if atom.predicate in ("on", "holding"):
        item = _item(atom)
        if isinstance(world.objects[item].location, Missing):
            return f"Put {item} back where a robot can see it (or say where it is), then plan again"
        if not any(Atom("may_reach", (r, item)) in task.world_facts for r in acting):
            return f"Move {item} where an acting robot reaches it, or let another robot act"
    places = _placeable(task)
    if atom.predicate == "on" and places:
        return f"Choose a place some acting robot reaches ({', '.join(places)}), or let another robot act"
    if len(acting) < len(world.robots):
        return "Let the robot that can do it act (drop --robot), or change the clause"
    return "Change or drop the clause"


def _platform_stays(world: World, atom: Atom, acting: Sequence[str]) -> Refusal:
    platform = world.surface(atom.args[0])
    return Refusal(
        f"nothing on {platform.label}",
        Cause.REACH,
        f"only {platform.carried_by} can unload {platform.id}, and it does not act in this plan",
        f"Let {platform.carried_by} act",
    )


def _too_few(
    world: World, goal: Goal, group: Sequence[int], open_: Sequence[tuple[Atom, ...]]
) -> Refusal:
    things = sorted({o.args[0] for k in group for o in open_[k]})
    phrases = dict.fromkeys(said(goal.clauses[k]) for k in group)
    return Refusal(
        " / ".join(phrases),
        Cause.CONTRADICTION,
        f"it needs {len(group)} different objects, and only {len(things)} can get there"
        f" ({', '.join(things) or 'none'})",
        "Ask for fewer, or let a robot act that reaches more of them",
    )


def check_goal(world: World, goal: Goal, robots: Sequence[str] | None = None) -> Refusal | None:
    """:func:`refusal` of ``goal`` for the acting ``robots`` (all when None), grounded with the
    skill library's planning schemas: what `plan` says before it searches (the console's live
    resolution asks it as the goal is typed)."""
    return refusal(world, goal, ground(world, goal, planning_schemas(), robots))
