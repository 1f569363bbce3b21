"""Whether a fleet takes an order: its robot and goal text read against the world, and the
goal refused when no acting robot can reach it or it contradicts an order in hand."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from domain.errors import BadInputError
from domain.goals.check import check_consistent
from domain.goals.goal import Goal
from domain.goals.parse import parse_goal
from domain.world.model import World
from planner.execution.feasibility import Feasibility
from planner.orders.errors import OrderRefused
from planner.orders.goals import conjunction, things
from planner.planning.reachability import check_goal


def robot_id(name: str, world: World, acting: Sequence[str]) -> str:
    """The id of the acting robot called ``name`` (id or label, any case)."""
    key = name.strip().lower()
    for r in world.robots.values():
        if key in (r.id.lower(), r.label.lower()):
            if r.id not in acting:
                break
            return r.id
    raise OrderRefused(
        f"robot {name!r} is not one of the fleet's robots; choose one of {', '.join(acting)} "
        "or leave it out"
    )


def parse_order(text: str, robot: str | None, world: World, acting: Sequence[str]) -> Goal:
    """The goal of an order's text; with ``robot``, only it handles the goal's objects."""
    implied = robot or (acting[0] if len(acting) == 1 else None)
    try:
        goal = parse_goal(text, world, implied)
    except BadInputError as e:
        raise OrderRefused(f"order refused: {e}") from e
    if robot is None:
        return goal
    mine = [(t, robot) for t in sorted(things(goal)) if t in world.objects]
    handlers = tuple(dict.fromkeys([*goal.handlers, *mine]))
    return Goal(goal.clauses, goal.text, goal.distinct, goal.cleared, handlers)


def check_order(
    goal: Goal,
    world: World,
    acting: Sequence[str],
    geometry: Feasibility | None,
    in_hand: Mapping[str, tuple[Goal, str]],
) -> None:
    """Refuse a goal no acting robot can reach, or one that contradicts an order in hand
    (``in_hand``: order id -> its goal and text). Reach from the objects' places now: the
    checks before planning on a copy of the world (its marks are the last plan's, and objects
    have moved since)."""
    if geometry is not None:
        world = world.copy()
        geometry.apply(world, acting, goal)
    refusal = check_goal(world, goal, acting)
    if refusal is not None:
        raise OrderRefused(f"order refused: {refusal}")
    for oid, (other, text) in in_hand.items():
        try:
            check_consistent(conjunction([other, goal]), world)
        except BadInputError as e:
            raise OrderRefused(
                f"order refused: it contradicts order {oid} ({text!r}) in hand: {e}."
                f" Cancel {oid} first, or submit this once {oid} is done"
            ) from e
