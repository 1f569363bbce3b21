"""Specification of the goal forms beyond one clause (domain/goals/forms.py, slots.py): emptiness,
collective subjects, a choice of places, counts, "the other" and a robot addressed, on the yard
world of tests/domain/conftest.py (robots lh and pr2; red box box.1 and blue box box.2 on table 1,
green box box.3 on table 2, screw bag bag.1 on the assembly bench, helper kit on table 3)."""

from __future__ import annotations

from pathlib import Path

import pytest

from domain.errors import GoalError
from domain.goals.capacity import holds_at_most, over_capacity
from domain.goals.explain import explain_goal
from domain.goals.goal import AnyOf
from domain.goals.grammar import FORMS, grammar_markdown
from domain.goals.parse import parse_goal
from domain.goals.refusal import Cause
from domain.predicates import Atom
from domain.world.entities import OnSurface, WorldObject
from domain.world.model import World
from domain.world.pose import Pose


def on(item: str, surface: str) -> Atom:
    return Atom("on", (item, surface))


def error(text: str, world: World) -> str:
    with pytest.raises(GoalError) as caught:
        parse_goal(text, world)
    return str(caught.value)


# emptiness ---------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "text", ["clear table 1", "empty table 1", "nothing on table 1", "table 1 is clear"]
)
def test_clearing_sends_each_object_on_it_to_a_surface_with_room(
    yard_world: World, text: str
) -> None:
    goal = parse_goal(text, yard_world)
    assert goal.cleared == ("table.1",)
    red, blue = goal.clauses
    for clause, item in ((red, "box.1"), (blue, "box.2")):
        assert isinstance(clause, AnyOf)
        places = {o.args[1] for o in clause.options}
        assert {o.args[0] for o in clause.options} == {item}
        assert places == {"table.2", "bench", "table.3"}  # never the cleared one, no platform


def test_clearing_onto_a_place_sends_everything_there(yard_world: World) -> None:
    goal = parse_goal("clear table 1 onto the inspection table", yard_world)
    assert goal.clauses == (on("box.1", "table.3"), on("box.2", "table.3"))


def test_a_cleared_surface_holds_only_when_nothing_rests_on_it(yard_world: World) -> None:
    goal = parse_goal("nothing on table 1", yard_world)
    assert not goal.holds(yard_world)
    for item in ("box.1", "box.2"):
        yard_world.objects[item] = _moved(yard_world.objects[item], "table.2")
    assert goal.holds(yard_world)
    assert goal.holds_in({on("box.1", "table.2"), on("box.2", "table.2")})
    assert not goal.holds_in({on("box.1", "table.2"), on("box.2", "table.2"), on("kit", "table.1")})


def test_clearing_an_empty_surface_is_a_goal_that_holds(yard_world: World) -> None:
    goal = parse_goal("nothing on the platform", yard_world)
    assert goal.clauses == () and goal.cleared == ("lh.platform",) and goal.holds(yard_world)


def test_putting_something_on_a_cleared_surface_is_a_contradiction(yard_world: World) -> None:
    message = error("clear table 1 and the screw bag on table 1", yard_world)
    assert message.startswith("contradictory goal:") and "which the goal clears" in message


# collective subject, choice of places ------------------------------------------------------------
def test_a_collective_subject_puts_each_there(yard_world: World) -> None:
    goal = parse_goal("the red box and the screw bag on table 2", yard_world)
    assert goal.clauses == (on("box.1", "table.2"), on("bag.1", "table.2"))


def test_a_choice_of_places_is_any_of_them(yard_world: World) -> None:
    goal = parse_goal("the screw bag on table 2 or the inspection table", yard_world)
    assert goal.clauses == (AnyOf((on("bag.1", "table.2"), on("bag.1", "table.3")), goal.text),)


# counts and the other ----------------------------------------------------------------------------
def test_a_count_is_that_many_clauses_about_different_things(yard_world: World) -> None:
    goal = parse_goal("two boxes on the inspection table", yard_world)
    assert len(goal.clauses) == 2 and goal.distinct == ((0, 1),)
    one = {on("box.1", "table.3")}
    assert not goal.holds_in(one)  # one box cannot count twice
    assert goal.holds_in(one | {on("box.3", "table.3")})


def test_a_count_over_what_the_world_has_is_a_contradiction(yard_world: World) -> None:
    message = error("4 boxes on table 2", yard_world)
    assert "asks for 4, but the world has 3 (box.1, box.2, box.3)" in message


def test_a_count_of_all_there_are_names_each(yard_world: World) -> None:
    goal = parse_goal("three boxes on the bench", yard_world)
    assert goal.clauses == tuple(on(b, "bench") for b in ("box.1", "box.2", "box.3"))


def test_the_other_is_not_the_one_chosen_before(yard_world: World) -> None:
    goal = parse_goal("a box on table 3 and the other box on table 3", yard_world)
    assert goal.distinct == ((0, 1),)
    assert not goal.holds_in({on("box.1", "table.3")})
    assert goal.holds_in({on("box.1", "table.3"), on("box.2", "table.3")})


def test_the_other_after_a_named_thing_excludes_it(yard_world: World) -> None:
    goal = parse_goal("the red box on table 3 and another box on table 3", yard_world)
    assert not goal.holds_in({on("box.1", "table.3")})
    assert goal.holds_in({on("box.1", "table.3"), on("box.3", "table.3")})


# a robot addressed -------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "text",
    [
        "pr2: put the red box on table 3",
        "pr2 puts the red box on table 3",
        "the pr2 brings the red box to table 3",
        "pr2 should bring the red box to table 3",
    ],
)
def test_a_clause_addressed_to_a_robot_is_done_by_it(yard_world: World, text: str) -> None:
    goal = parse_goal(text, yard_world)
    assert goal.clauses == (on("box.1", "table.3"),) and goal.handlers == (("box.1", "pr2"),)


def test_only_the_addressed_clause_is_restricted(yard_world: World) -> None:
    goal = parse_goal(
        "the little helper brings the red box to table 3 and bag on table 2", yard_world
    )
    assert goal.handlers == (("box.1", "lh"),)


def test_an_object_addressed_to_two_robots_is_a_contradiction(yard_world: World) -> None:
    message = error(
        "pr2: put the red box on table 3 and lh: put the red box on table 3", yard_world
    )
    assert "addressed to both pr2 and lh" in message


def test_an_addressed_robot_stands_in_for_the_implied_one(yard_world: World) -> None:
    goal = parse_goal("pr2: go to the assembly station", yard_world)
    assert goal.clauses == (Atom("robot_at", ("pr2", "assembly")),)


# capacity ----------------------------------------------------------------------------------------
def test_capacity_is_the_grid_of_the_footprint(yard_world: World) -> None:
    table = yard_world.surfaces["table.1"]  # 1.2 x 0.8 m
    big = _object("crate", (0.5, 0.5))
    assert holds_at_most(table, big) == 2  # 2 x 1 either way round
    assert holds_at_most(yard_world.surfaces["lh.platform"], big) == 1


def test_two_objects_where_one_fits_are_refused_as_a_capacity_clash(yard_world: World) -> None:
    for cid in ("crate.1", "crate.2"):
        yard_world.add_object(_object(cid, (0.65, 0.65), "bench"))
    goal = parse_goal("crate.1 and crate.2 on table 2", yard_world)
    refusal = over_capacity(yard_world, goal)
    assert refusal is not None and refusal.cause is Cause.CAPACITY
    assert refusal.reason == "table 2 holds one object of that size; the goal puts two there"
    assert "Put some of them elsewhere, e.g. on " in refusal.way_out
    assert explain_goal("crate.1 and crate.2 on table 2", yard_world).refusal == refusal


def test_what_fits_is_not_refused(yard_world: World) -> None:
    assert over_capacity(yard_world, parse_goal("all boxes on table 2", yard_world)) is None


# the grammar table -------------------------------------------------------------------------------
def test_every_example_of_the_grammar_table_names_a_form() -> None:
    assert len(FORMS) == len({form for form, _ in FORMS})
    docs = Path(__file__).parents[3] / "docs" / "goals-grammar.md"
    assert grammar_markdown() in docs.read_text(encoding="utf-8")


def _object(oid: str, footprint: tuple[float, float], surface: str = "bench") -> WorldObject:
    local = Pose.from_xyz_yaw(0.1, 0.1, 0.05)
    return WorldObject(oid, oid, "crate", (*footprint, 0.1), 1.0, OnSurface(surface, local))


def _moved(obj: WorldObject, surface: str) -> WorldObject:
    return WorldObject(obj.id, obj.label, obj.kind, obj.size, obj.mass, OnSurface(surface, Pose()))
