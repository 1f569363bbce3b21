"""Specification of name resolution (domain/goal_names.py), on the yard and rotor worlds of
conftest.py."""

from __future__ import annotations

import pytest

from domain.errors import GoalError
from domain.goals.names import entities, find, is_plural, resolve, singular, tier_of, words
from domain.world.entities import OnSurface, WorldObject
from domain.world.model import World
from domain.world.pose import Pose


def ids(phrase: str, world: World, *types: str) -> tuple[str, ...]:
    return find(phrase, world, types).ids


@pytest.mark.parametrize("phrase", ["box.1", "BOX.1", "box 1", "box_1", "Box-1", "box1"])
def test_dotted_id_matches_however_its_punctuation_is_typed(yard_world: World, phrase: str) -> None:
    assert ids(phrase, yard_world, "item") == ("box.1",)


def test_label_matches_case_insensitively(yard_world: World) -> None:
    assert ids("Red BOX", yard_world, "item") == ("box.1",)


def test_articles_and_punctuation_are_ignored(yard_world: World) -> None:
    assert ids("the red box!", yard_world, "item") == ("box.1",)


def test_kind_names_every_entity_of_that_kind(yard_world: World) -> None:
    assert ids("box", yard_world, "item") == ("box.1", "box.2", "box.3")
    assert ids("table", yard_world, "surface") == ("table.1", "table.2", "table.3")


def test_simple_plural_folds_to_the_singular(yard_world: World) -> None:
    assert ids("boxes", yard_world, "item") == ("box.1", "box.2", "box.3")
    assert ids("tables", yard_world, "surface") == ("table.1", "table.2", "table.3")


def test_the_word_robot_names_every_robot(yard_world: World) -> None:
    assert ids("robot", yard_world, "robot") == ("lh", "pr2")
    assert ids("robots", yard_world, "robot") == ("lh", "pr2")


def test_a_robot_is_also_named_by_its_model(yard_world: World) -> None:
    assert ids("little_helper", yard_world, "robot") == ("lh",)


def test_the_word_station_names_every_station(yard_world: World) -> None:
    assert ids("station", yard_world, "station") == ("assembly", "dock", "inspection", "warehouse")


@pytest.mark.parametrize("phrase", ["little helper's platform", "lh platform", "LH's platform"])
def test_a_platform_is_also_named_by_its_robot(yard_world: World, phrase: str) -> None:
    assert ids(phrase, yard_world, "surface") == ("lh.platform",)


def test_word_subset_matches_a_longer_label(rotor_world: World) -> None:
    assert ids("press table", rotor_world, "surface") == ("rotor_press_table",)


def test_word_subset_matching_several_labels_returns_all(rotor_world: World) -> None:
    assert ids("rotor box", rotor_world, "item") == ("box1", "box2")


def test_unique_prefix_matches(rotor_world: World) -> None:
    found = find("rot", rotor_world, ["surface"])
    assert found.ids == ("rotor_press_table",)
    assert found.tier == "prefix"


def test_prefix_of_every_word_matches(rotor_world: World) -> None:
    assert ids("wa ta", rotor_world, "surface") == ("warehouse_table",)


def test_exact_match_beats_subset_match(rotor_world: World) -> None:
    found = find("warehouse", rotor_world, ["surface", "station"])
    assert (found.tier, found.ids) == ("exact", ("warehouse",))


def test_subset_match_beats_prefix_match(yard_world: World) -> None:
    on = OnSurface("table.2", Pose())
    yard_world.add_object(WorldObject("cap.2", "red cap", "part", (0.1, 0.1, 0.1), 0.1, on))
    yard_world.add_object(WorldObject("capacitor", "capacitor", "part", (0.1, 0.1, 0.1), 0.1, on))
    found = find("cap", yard_world, ["item"])
    assert (found.tier, found.ids) == ("subset", ("cap.2",))


def test_numbers_never_abbreviate() -> None:
    assert tier_of(words("table 1"), words("table 10")) is None
    assert tier_of(words("tab 10"), words("table 10")) == "prefix"


def test_only_the_expected_types_are_searched(yard_world: World) -> None:
    assert ids("warehouse", yard_world, "item", "robot") == ()
    assert ids("warehouse", yard_world, "station") == ("warehouse",)


def test_matches_of_several_types_are_returned_together(rotor_world: World) -> None:
    found = find("rotor press", rotor_world, ["surface", "station"])
    assert found.ids == ("rotor_press_station", "rotor_press_table")
    assert found.types == {"surface", "station"}


def test_an_unknown_name_raises_with_the_closest_names_and_the_known_ones(
    yard_world: World,
) -> None:
    with pytest.raises(GoalError) as caught:
        resolve("tabel 2", yard_world, ["surface"])
    message = str(caught.value)
    assert "no surface is called 'tabel 2'" in message
    assert "Did you mean 'table 2'" in message
    assert "Known surfaces: bench (assembly bench), lh.platform (platform)" in message


def test_an_unknown_name_says_which_other_entity_it_names(yard_world: World) -> None:
    with pytest.raises(GoalError, match=r"names the object box\.1 \(red box\), which is not a"):
        resolve("red box", yard_world, ["station"])


@pytest.mark.parametrize(
    ("word", "one"),
    [
        ("boxes", "box"),
        ("tables", "table"),
        ("assemblies", "assembly"),
        ("benches", "bench"),
        ("presses", "press"),
        ("cases", "case"),
        ("glass", "glass"),
        ("press", "press"),
        ("status", "status"),
        ("box", "box"),
    ],
)
def test_singular_folds_simple_english_plurals(word: str, one: str) -> None:
    assert singular(word) == one


def test_a_plural_is_a_folded_word_no_name_spells(yard_world: World) -> None:
    assert is_plural("boxes", yard_world, ["item"])
    assert not is_plural("box", yard_world, ["item"])
    assert not is_plural("glass", yard_world, ["item"])


def test_every_entity_is_found_by_its_id_and_its_label(yard_world: World) -> None:
    everything = entities(yard_world, ["item", "surface", "station", "robot"])
    for e in everything:
        assert e.id in find(e.id, yard_world, [e.type]).ids
        assert e.id in find(e.label, yard_world, [e.type]).ids
