"""Specification of contradiction checks (domain/goal_check.py); the goal-level cases are in
test_goal_parse.py."""

from __future__ import annotations

import pytest

from domain.errors import GoalError
from domain.goals.check import check_consistent, conflict, joint_choice
from domain.goals.goal import AnyOf
from domain.predicates import Atom
from domain.world.model import World


@pytest.mark.parametrize(
    ("a", "b"),
    [
        (Atom("on", ("box.1", "table.1")), Atom("on", ("box.2", "table.2"))),
        (Atom("on", ("box.1", "table.1")), Atom("on", ("box.2", "table.1"))),
        (Atom("robot_at", ("lh", "dock")), Atom("robot_at", ("pr2", "warehouse"))),
        (Atom("holding", ("lh", "box.1")), Atom("holding", ("pr2", "box.2"))),
        (Atom("holding", ("lh", "box.1")), Atom("on", ("box.2", "table.1"))),
        (Atom("holding", ("lh", "box.1")), Atom("robot_at", ("lh", "dock"))),
        (Atom("on", ("box.1", "table.1")), Atom("on", ("box.1", "table.1"))),
        (Atom("on", ("box.1", "table.1")), Atom("on", ("box.1", "table.2"), positive=False)),
    ],
)
def test_atoms_that_can_hold_together_do_not_conflict(yard_world: World, a: Atom, b: Atom) -> None:
    assert conflict(a, b, yard_world) is None
    assert conflict(b, a, yard_world) is None


def test_conflict_is_symmetric_and_names_both_places(yard_world: World) -> None:
    a, b = Atom("on", ("box.1", "table.1")), Atom("on", ("box.1", "table.2"))
    assert conflict(a, b, yard_world) == (
        "box.1 (red box) cannot be on table.1 (table 1) and table.2 (table 2) at once"
    )
    assert conflict(b, a, yard_world) is not None


def test_an_any_of_conflicts_only_when_every_option_does(yard_world: World) -> None:
    held = Atom("holding", ("lh", "box.1"))
    either = AnyOf((Atom("holding", ("lh", "box.2")), Atom("holding", ("pr2", "box.2"))), "x")
    check_consistent([held, either], yard_world)
    neither = AnyOf((Atom("holding", ("lh", "box.2")), Atom("on", ("box.1", "table.1"))), "y")
    with pytest.raises(GoalError, match="no way to make 'y' true with the rest of the goal"):
        check_consistent([held, neither], yard_world)


def test_a_station_holds_one_robot(yard_world: World) -> None:
    a, b = Atom("robot_at", ("lh", "dock")), Atom("robot_at", ("pr2", "dock"))
    assert (
        conflict(a, b, yard_world)
        == "dock (charging dock) holds one robot, not lh (little helper) and pr2"
    )
    with pytest.raises(GoalError, match="holds one robot"):
        check_consistent([a, b], yard_world)


def test_joint_choice_needs_one_option_per_clause_free_of_conflicts(yard_world: World) -> None:
    on1 = AnyOf((Atom("on", ("box.1", "table.1")), Atom("on", ("box.2", "table.1"))), "a")
    on2 = AnyOf((Atom("on", ("box.1", "table.2")), Atom("on", ("box.2", "table.2"))), "b")
    assert joint_choice([on1, on2], yard_world) is not None
    assert joint_choice([Atom("on", ("box.1", "table.3")), on1, on2], yard_world) is None
