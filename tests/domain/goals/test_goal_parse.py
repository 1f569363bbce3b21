"""Specification of the operator's goal language (domain/goal_parse.py), on the worlds of
conftest.py: rotor_world (one robot, boxes box1 'full rotor box' and box2 'empty rotor box') and
yard_world (robots lh and pr2; box.1 red, box.2 blue on table 1; box.3 green on table 2)."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from domain.errors import GoalError
from domain.goals.goal import AnyOf, Goal
from domain.goals.limits import MAX_GOAL_CHARS
from domain.goals.parse import parse_goal, split_clauses
from domain.predicates import Atom
from domain.world.entities import OnSurface, WorldObject
from domain.world.model import World
from domain.world.pose import Pose


def on(item: str, surface: str) -> Atom:
    return Atom("on", (item, surface))


def at(robot: str, station: str) -> Atom:
    return Atom("robot_at", (robot, station))


def holding(robot: str, item: str) -> Atom:
    return Atom("holding", (robot, item))


def atoms(goal: Goal) -> list[Atom]:
    """The clauses of a goal that are single atoms (fails on an AnyOf)."""
    assert all(isinstance(c, Atom) for c in goal.clauses), goal.literals
    return list(goal.clauses)


def options(goal: Goal) -> set[Atom]:
    """The options of a goal made of exactly one AnyOf."""
    (clause,) = goal.clauses
    assert isinstance(clause, AnyOf), goal.literals
    return set(clause.options)


def error(text: str, world: World, robot: str | None = None) -> str:
    with pytest.raises(GoalError) as caught:
        parse_goal(text, world, robot)
    return str(caught.value)


# state forms -----------------------------------------------------------------------------------
def test_item_on_surface_by_part_of_its_label(rotor_world: World) -> None:
    assert atoms(parse_goal("box3 on press table", rotor_world)) == [
        on("box3", "rotor_press_table")
    ]


def test_full_labels_with_articles(rotor_world: World) -> None:
    goal = parse_goal("the full rotor box on the rotor press table", rotor_world)
    assert atoms(goal) == [on("box1", "rotor_press_table")]


def test_robot_at_station_by_label(rotor_world: World) -> None:
    goal = parse_goal("little helper at the rotor press station", rotor_world)
    assert atoms(goal) == [at("little_helper", "rotor_press_station")]


def test_the_word_robot_with_one_robot_is_that_robot(rotor_world: World) -> None:
    assert atoms(parse_goal("robot at warehouse", rotor_world)) == [
        at("little_helper", "warehouse")
    ]


def test_robot_at_a_surface_means_at_the_station_it_is_worked_from(yard_world: World) -> None:
    assert atoms(parse_goal("pr2 at the inspection table", yard_world)) == [at("pr2", "inspection")]


def test_item_at_a_surface_means_on_it(yard_world: World) -> None:
    assert atoms(parse_goal("red box at table 2", yard_world)) == [on("box.1", "table.2")]


@pytest.mark.parametrize("text", ["box.1 is on table 2", "box.1 onto table 2", "box.1 to table 2"])
def test_is_onto_and_to_read_as_on(yard_world: World, text: str) -> None:
    assert atoms(parse_goal(text, yard_world)) == [on("box.1", "table.2")]


def test_item_on_the_platform(rotor_world: World) -> None:
    assert atoms(parse_goal("box1 on platform", rotor_world)) == [on("box1", "platform")]


@pytest.mark.parametrize(
    "text",
    [
        "little helper holding blue box",
        "little helper holds blue box",
        "the little helper is holding the blue box",
        "lh has box.2",
    ],
)
def test_robot_holding_item(yard_world: World, text: str) -> None:
    assert atoms(parse_goal(text, yard_world)) == [holding("lh", "box.2")]


# implied robot ---------------------------------------------------------------------------------
def test_holding_implies_the_only_robot(rotor_world: World) -> None:
    assert atoms(parse_goal("holding box3", rotor_world)) == [holding("little_helper", "box3")]


def test_holding_with_several_robots_means_any_robot(yard_world: World) -> None:
    goal = parse_goal("holding the red box", yard_world)
    assert options(goal) == {holding("lh", "box.1"), holding("pr2", "box.1")}


def test_holding_implies_the_given_robot(yard_world: World) -> None:
    goal = parse_goal("holding the red box", yard_world, robot="pr2")
    assert atoms(goal) == [holding("pr2", "box.1")]


@pytest.mark.parametrize(
    "text", ["pick up the red box", "pick box.1 up", "grab box.1", "grasp box.1"]
)
def test_pick_up_means_holding(yard_world: World, text: str) -> None:
    assert atoms(parse_goal(text, yard_world, robot="lh")) == [holding("lh", "box.1")]


# imperative forms ------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "text",
    [
        "put the red box on table 2",
        "place box.1 onto table 2",
        "set box.1 on top of table 2",
        "bring the red box to table 2",
        "move red box to table 2",
        "take the red box to table 2",
        "carry the red box to table 2",
        "deliver the red box to table 2",
    ],
)
def test_imperatives_put_the_item_on_the_surface(yard_world: World, text: str) -> None:
    assert atoms(parse_goal(text, yard_world)) == [on("box.1", "table.2")]


def test_verb_to_a_station_means_any_surface_worked_from_it(yard_world: World) -> None:
    goal = parse_goal("bring the green box to the warehouse", yard_world)
    assert options(goal) == {on("box.3", "table.1"), on("box.3", "table.2")}


def test_verb_to_a_station_with_one_surface_means_that_surface(rotor_world: World) -> None:
    goal = parse_goal("deliver box1 to the rotor press station", rotor_world)
    assert atoms(goal) == [on("box1", "rotor_press_table")]


def test_a_station_and_its_surface_named_together_are_one_place(rotor_world: World) -> None:
    assert atoms(parse_goal("box1 at the rotor press", rotor_world)) == [
        on("box1", "rotor_press_table")
    ]


@pytest.mark.parametrize("text", ["go to warehouse", "drive to the warehouse", "move to warehouse"])
def test_go_to_station_moves_the_implied_robot(rotor_world: World, text: str) -> None:
    assert atoms(parse_goal(text, rotor_world)) == [at("little_helper", "warehouse")]


def test_go_to_station_with_several_robots_means_any_robot(yard_world: World) -> None:
    assert options(parse_goal("go to the dock", yard_world)) == {
        at("lh", "dock"),
        at("pr2", "dock"),
    }


@pytest.mark.parametrize(
    "text", ["drive the little helper to the dock", "move lh to charging dock", "send lh to dock"]
)
def test_drive_robot_to_station(yard_world: World, text: str) -> None:
    assert atoms(parse_goal(text, yard_world)) == [at("lh", "dock")]


def test_drive_robot_to_a_surface_means_to_its_station(rotor_world: World) -> None:
    goal = parse_goal("drive the little helper to the press table", rotor_world)
    assert atoms(goal) == [at("little_helper", "rotor_press_station")]


# conjunctions ----------------------------------------------------------------------------------
def test_clauses_joined_by_and(rotor_world: World) -> None:
    goal = parse_goal("box1 on platform and box2 on rotor press table", rotor_world)
    assert atoms(goal) == [on("box1", "platform"), on("box2", "rotor_press_table")]


def test_clauses_joined_by_commas_and_semicolons(yard_world: World) -> None:
    goal = parse_goal("red box on table 2, blue box on table 2; pr2 at dock", yard_world)
    assert atoms(goal) == [on("box.1", "table.2"), on("box.2", "table.2"), at("pr2", "dock")]


def test_imperatives_and_states_mix(yard_world: World) -> None:
    goal = parse_goal("put box.1 on table 2 and go to the dock", yard_world, robot="lh")
    assert atoms(goal) == [on("box.1", "table.2"), at("lh", "dock")]


def test_a_repeated_clause_appears_once(yard_world: World) -> None:
    goal = parse_goal("box.1 on table 2 and the red box on table 2", yard_world)
    assert atoms(goal) == [on("box.1", "table.2")]


def test_please_and_sentence_punctuation_are_ignored(yard_world: World) -> None:
    goal = parse_goal("Please, put the red box on table 2!", yard_world)
    assert atoms(goal) == [on("box.1", "table.2")]


def test_split_clauses_keeps_punctuation_inside_words() -> None:
    assert split_clauses("Box.1 on Table-2. And box_3 on 'table 1'") == [
        "box.1 on table-2",
        "box_3 on table 1",
    ]


def test_goal_keeps_its_text_and_each_any_of_its_clause(yard_world: World) -> None:
    goal = parse_goal("A box on table 2", yard_world)
    assert goal.text == "A box on table 2"
    (clause,) = goal.clauses
    assert isinstance(clause, AnyOf)
    assert clause.phrase == "a box on table 2"


def test_a_name_containing_a_relation_word_splits_where_both_sides_resolve(
    yard_world: World,
) -> None:
    on_wheels = OnSurface("table.1", Pose())
    yard_world.add_object(WorldObject("cart", "crate on wheels", "crate", (1, 1, 1), 9, on_wheels))
    assert atoms(parse_goal("the crate on wheels on table 2", yard_world)) == [
        on("cart", "table.2")
    ]
    assert atoms(parse_goal("put crate on wheels on table 2", yard_world)) == [
        on("cart", "table.2")
    ]


def test_a_name_containing_and_is_read_whole(yard_world: World) -> None:
    bin_on = OnSurface("table.1", Pose())
    yard_world.add_object(WorldObject("bin", "nuts and bolts bin", "bin", (1, 1, 1), 2, bin_on))
    goal = parse_goal("nuts and bolts bin on table 2 and red box on table 2", yard_world)
    assert atoms(goal) == [on("bin", "table.2"), on("box.1", "table.2")]


def test_when_no_split_resolves_the_first_split_is_reported(yard_world: World) -> None:
    assert "no surface or station is called 'wheels on table 9'" in error(
        "red box on wheels on table 9", yard_world
    )


# quantifiers -----------------------------------------------------------------------------------
def test_bare_name_with_several_matches_is_existential(rotor_world: World) -> None:
    goal = parse_goal("box on press table", rotor_world)
    assert options(goal) == {on("box1", "rotor_press_table"), on("box2", "rotor_press_table")}


def test_indefinite_name_with_several_matches_is_existential(yard_world: World) -> None:
    goal = parse_goal("a box on table 2", yard_world)
    assert options(goal) == {on("box.1", "table.2"), on("box.2", "table.2"), on("box.3", "table.2")}


@pytest.mark.parametrize("text", ["a red box on table 2", "the red box on table 2"])
def test_a_name_with_one_match_is_that_entity_whatever_the_article(
    yard_world: World, text: str
) -> None:
    assert atoms(parse_goal(text, yard_world)) == [on("box.1", "table.2")]


def test_open_names_on_both_sides_give_the_cross_product(yard_world: World) -> None:
    goal = parse_goal("box on a table", yard_world)
    boxes, tables = ("box.1", "box.2", "box.3"), ("table.1", "table.2", "table.3")
    assert options(goal) == {on(b, t) for b in boxes for t in tables}


def test_the_word_robot_with_several_robots_is_existential(yard_world: World) -> None:
    assert options(parse_goal("robot at the dock", yard_world)) == {
        at("lh", "dock"),
        at("pr2", "dock"),
    }


@pytest.mark.parametrize("robot", ["pr2", "PR2"])
def test_robot_argument_narrows_the_word_robot(yard_world: World, robot: str) -> None:
    assert atoms(parse_goal("the robot at the dock", yard_world, robot)) == [at("pr2", "dock")]


def test_robot_argument_may_be_a_label(yard_world: World) -> None:
    assert atoms(parse_goal("robot at dock", yard_world, "little helper")) == [at("lh", "dock")]


def test_robot_argument_does_not_rename_another_robot(yard_world: World) -> None:
    assert atoms(parse_goal("pr2 at dock", yard_world, robot="lh")) == [at("pr2", "dock")]


@pytest.mark.parametrize(
    "text",
    [
        "all boxes on table 2",
        "all the boxes on table 2",
        "all of the boxes on table 2",
        "every box on table 2",
        "each box on table 2",
        "boxes on table 2",
        "the boxes on table 2",
    ],
)
def test_universal_name_gives_one_atom_per_match(yard_world: World, text: str) -> None:
    goal = parse_goal(text, yard_world)
    assert atoms(goal) == [on("box.1", "table.2"), on("box.2", "table.2"), on("box.3", "table.2")]


def test_universal_item_to_an_open_place_gives_one_any_of_per_item(yard_world: World) -> None:
    goal = parse_goal("bring all boxes to the warehouse", yard_world)
    assert len(goal.clauses) == 3
    for box, clause in zip(("box.1", "box.2", "box.3"), goal.clauses, strict=True):
        assert isinstance(clause, AnyOf)
        assert set(clause.options) == {on(box, "table.1"), on(box, "table.2")}


def test_every_robot_at_one_station_is_a_contradiction(yard_world: World) -> None:
    assert "holds one robot" in error("every robot at the dock", yard_world)


def test_an_abbreviation_of_a_station_and_its_surface_is_one_place(yard_world: World) -> None:
    assert atoms(parse_goal("red box on insp", yard_world)) == [on("box.1", "table.3")]


# bad input -------------------------------------------------------------------------------------
@pytest.mark.parametrize("text", ["", "   ", "...", "and, ;", "please"])
def test_an_empty_goal_is_an_error(yard_world: World, text: str) -> None:
    message = error(text, yard_world)
    assert message.startswith("empty goal: say what should be true")
    assert "red box on" not in message  # the examples use the world's first labels
    assert "screw bag on assembly bench" in message


@pytest.mark.parametrize("text", ["the table", "box.1 on", "stack box.1 upon table 2"])
def test_unsupported_phrasing_lists_the_accepted_forms_with_examples(
    yard_world: World, text: str
) -> None:
    message = error(text, yard_world)
    assert message.startswith(f"cannot read {text.rstrip('.')!r} as a goal")
    for form in (
        "<object> on <surface or station>",
        "<robot> at <station>",
        "<robot> holding <object>",
        "holding <object>",
        "put/place <object> on <surface>",
        "bring/move/take/carry/deliver <object> to <surface or station>",
        "go/drive to <station>",
        "drive <robot> to <station>",
    ):
        assert form in message
    assert "drive little helper to assembly station" in message
    assert "'a box' for any one box, 'all boxes' for each box" in message


def test_a_collective_subject_puts_each_thing_there(yard_world: World) -> None:
    goal = parse_goal("red box and blue box on table 2", yard_world)
    assert atoms(goal) == [on("box.1", "table.2"), on("box.2", "table.2")]


def test_an_unknown_name_is_an_error_with_the_closest_names(yard_world: World) -> None:
    message = error("red bux on table 2", yard_world)
    assert "no object or robot is called 'red bux'" in message
    assert "Did you mean 'red box'" in message
    assert "Known objects or robots: bag.1 (screw bag), box.1 (red box)" in message


def test_an_unknown_place_is_an_error_with_the_closest_names(yard_world: World) -> None:
    message = error("red box on tabel 2", yard_world)
    assert "no surface or station is called 'tabel 2'" in message
    assert "Did you mean 'table 2'" in message


def test_a_name_of_the_wrong_type_says_what_it_names(yard_world: World) -> None:
    message = error("go to the red box", yard_world)
    assert "no surface or station is called 'red box'" in message
    assert "'red box' names the object box.1 (red box)" in message


def test_definite_name_with_several_matches_is_ambiguous_listing_every_match(
    yard_world: World,
) -> None:
    message = error("the box on table 2", yard_world)
    assert "'the box' is ambiguous: it names 3 objects" in message
    assert "box.1 (red box), box.2 (blue box), box.3 (green box)" in message
    assert "say 'a box' for any one of them, 'every box' for each" in message


def test_definite_subset_name_with_several_matches_is_ambiguous(rotor_world: World) -> None:
    message = error("bring the rotor box to the press table", rotor_world)
    assert "box1 (full rotor box), box2 (empty rotor box)" in message


def test_definite_place_with_several_matches_is_ambiguous(yard_world: World) -> None:
    message = error("red box on the table", yard_world)
    assert "'the table' is ambiguous: it names 3 surfaces" in message
    assert "table.1 (table 1), table.2 (table 2), table.3 (inspection table)" in message
    assert "every" not in message


def test_the_robot_with_several_robots_is_ambiguous(yard_world: World) -> None:
    message = error("the robot at the dock", yard_world)
    assert "'the robot' is ambiguous: it names 2 robots: lh (little helper), pr2" in message


def test_an_abbreviation_of_several_names_is_ambiguous_whatever_the_article(
    yard_world: World,
) -> None:
    message = error("a bo on table 2", yard_world)
    assert "'a bo' is an abbreviation of 3 objects" in message
    assert "Type more of the name" in message


def test_a_name_of_several_types_is_ambiguous(yard_world: World) -> None:
    message = error("helper at warehouse", yard_world)
    assert "'helper' is ambiguous" in message
    assert "the object kit (helper kit), the robot lh (little helper)" in message


def test_an_unknown_robot_argument_is_an_error(yard_world: World) -> None:
    message = error("holding box.1", yard_world, robot="r2d2")
    assert "no robot is called 'r2d2'" in message
    assert "Known robots: lh (little helper), pr2" in message


def test_an_ambiguous_robot_argument_is_an_error(yard_world: World) -> None:
    assert "it names 2 robots" in error("holding box.1", yard_world, robot="robot")


def test_a_universal_place_is_an_error(yard_world: World) -> None:
    message = error("red box on every table", yard_world)
    assert "'every table': 'all', 'every', 'each' and 'both' may only quantify" in message


def test_a_station_without_surfaces_takes_no_items(yard_world: World) -> None:
    message = error("bring the red box to the charging dock", yard_world)
    assert "names dock (charging dock), where nothing can be put" in message


def test_a_robot_cannot_stand_at_a_platform(yard_world: World) -> None:
    message = error("pr2 at the platform", yard_world)
    assert "'the platform' names lh.platform (platform), carried by a robot" in message
    assert "A robot stands at a station, e.g. 'warehouse', 'assembly station'" in message


# contradictions --------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("text", "why"),
    [
        (
            "box.1 on table 1 and box.1 on table 2",
            "box.1 (red box) cannot be on table.1 (table 1) and table.2 (table 2) at once",
        ),
        (
            "lh at dock and little helper at warehouse",
            "lh (little helper) cannot be at dock (charging dock) and warehouse at once",
        ),
        (
            "pr2 holding red box and pr2 holding blue box",
            "pr2 cannot hold both box.1 (red box) and box.2 (blue box)",
        ),
        (
            "lh holding red box and pr2 holding the red box",
            "box.1 (red box) cannot be held by both lh (little helper) and pr2",
        ),
        (
            "pr2 holding red box, red box on table 2",
            "box.1 (red box) cannot be held by pr2 and on table.2 (table 2) at once",
        ),
        (
            "all boxes on table 1 and every box on table 2",
            "box.1 (red box) cannot be on table.1 (table 1) and table.2 (table 2) at once",
        ),
        ("holding all boxes", "pr2 cannot hold both box.1 (red box) and box.2 (blue box)"),
    ],
)
def test_a_self_contradicting_goal_is_an_error(yard_world: World, text: str, why: str) -> None:
    message = error(text, yard_world, robot="pr2")
    assert message.startswith("contradictory goal: ")
    assert why in message


def test_an_any_of_whose_every_option_conflicts_is_a_contradiction(yard_world: World) -> None:
    message = error("red box on the inspection table and bring red box to warehouse", yard_world)
    assert "no way to make 'bring red box to warehouse' true with the rest" in message


def test_held_by_any_robot_and_on_a_surface_is_a_contradiction(yard_world: World) -> None:
    message = error("holding the red box and red box on table 2", yard_world)
    assert "no way to make 'holding the red box' true" in message


def test_an_any_of_with_one_consistent_option_is_accepted(yard_world: World) -> None:
    goal = parse_goal("red box on table 1 and bring red box to warehouse", yard_world)
    assert goal.clauses[0] == on("box.1", "table.1")


def test_open_clauses_that_could_clash_are_not_contradictions(yard_world: World) -> None:
    goal = parse_goal("a box on table 1 and a box on table 2", yard_world)
    assert len(goal.clauses) == 2


def test_goal_errors_exit_with_code_2(yard_world: World) -> None:
    with pytest.raises(GoalError) as caught:
        parse_goal("", yard_world)
    assert caught.value.exit_code == 2


# laws ------------------------------------------------------------------------------------------
_FIXTURE_OK = settings(suppress_health_check=[HealthCheck.function_scoped_fixture])
_CLAUSES = (
    ("red box", "on", "table 2"),
    ("blue box", "on", "inspection table"),
    ("pr2", "at", "charging dock"),
    ("little helper", "holding", "green box"),
)


@st.composite
def _spelled(draw: st.DrawFn, clauses: list[tuple[str, str, str]]) -> str:
    """The clauses written with random articles, quotes, case, spacing and punctuation."""

    def name(words: str) -> str:
        article = draw(st.sampled_from(["", "the ", "The "]))
        quote = draw(st.sampled_from(["", "'", '"']))
        return f"{article}{quote}{words}{quote}"

    said = [f"{name(s)} {relation} {name(o)}" for s, relation, o in clauses]
    text = draw(st.sampled_from([" and ", ", ", "; ", ", and "])).join(said)
    text += draw(st.sampled_from(["", ".", "!", " ."]))
    text = "".join(c.upper() if draw(st.booleans()) else c for c in text)
    return text.replace(" ", " " * draw(st.integers(1, 3)))


@_FIXTURE_OK
@given(data=st.data(), chosen=st.lists(st.sampled_from(_CLAUSES), min_size=1, unique=True))
def test_case_articles_quotes_and_punctuation_do_not_change_the_goal(
    yard_world: World, data: st.DataObject, chosen: list[tuple[str, str, str]]
) -> None:
    plain = " and ".join(" ".join(c) for c in chosen)
    text = data.draw(_spelled(chosen))
    assert parse_goal(text, yard_world).literals == parse_goal(plain, yard_world).literals


@_FIXTURE_OK
@given(chosen=st.permutations(_CLAUSES))
def test_the_order_of_clauses_does_not_change_what_they_require(
    yard_world: World, chosen: list[tuple[str, str, str]]
) -> None:
    text = ", ".join(" ".join(c) for c in chosen)
    reference = ", ".join(" ".join(c) for c in _CLAUSES)
    assert set(parse_goal(text, yard_world).clauses) == set(
        parse_goal(reference, yard_world).clauses
    )


@_FIXTURE_OK
@given(data=st.data())
def test_every_item_label_on_every_surface_label_parses_to_their_ids(
    rotor_world: World, data: st.DataObject
) -> None:
    item = data.draw(st.sampled_from(sorted(rotor_world.objects.values(), key=lambda o: o.id)))
    surface = data.draw(st.sampled_from(sorted(rotor_world.surfaces.values(), key=lambda s: s.id)))
    verb = data.draw(
        st.sampled_from(["{} on {}", "put the {} on the {}", "bring the {} to the {}"])
    )
    goal = parse_goal(verb.format(item.label, surface.label), rotor_world)
    assert atoms(goal) == [on(item.id, surface.id)]


@_FIXTURE_OK
@given(text=st.text(max_size=60))
def test_any_text_gives_a_goal_or_a_goal_error(yard_world: World, text: str) -> None:
    try:
        goal = parse_goal(text, yard_world)
    except GoalError as e:
        assert str(e)
    else:
        assert goal.clauses


@_FIXTURE_OK
@given(
    words=st.lists(
        st.sampled_from(
            ["box", "red", "table", "2", "on", "at", "the", "and", "holding", "lh", ","]
        ),
        max_size=8,
    )
)
def test_goal_like_word_salad_gives_a_goal_or_a_goal_error(
    yard_world: World, words: list[str]
) -> None:
    try:
        goal = parse_goal(" ".join(words), yard_world)
    except GoalError as e:
        assert str(e)
    else:
        assert all(isinstance(c, Atom | AnyOf) for c in goal.clauses)


# input limits ----------------------------------------------------------------------------------
def test_a_goal_over_the_length_limit_is_refused(yard_world: World) -> None:
    text = "box " * 3000 + "on table 2"
    assert f"at most {MAX_GOAL_CHARS} are accepted" in error(text, yard_world)
    long_but_fine = " and ".join(["red box on table 2"] * (MAX_GOAL_CHARS // 25))
    assert len(long_but_fine) <= MAX_GOAL_CHARS
    assert atoms(parse_goal(long_but_fine, yard_world)) == [on("box.1", "table.2")]


@pytest.mark.parametrize("text", ["box box box on table 2", "red box on table table 2"])
def test_a_name_of_repeated_words_is_refused(yard_world: World, text: str) -> None:
    assert "twice in a row" in error(text, yard_world)


def test_a_repetition_that_is_part_of_a_name_is_accepted(yard_world: World) -> None:
    obj = WorldObject(
        "bb", "bye bye box", "box", (0.1, 0.1, 0.1), 1.0, OnSurface("table.1", Pose())
    )
    yard_world.add_object(obj)
    assert atoms(parse_goal("bye bye box on table 2", yard_world)) == [on("bb", "table.2")]
