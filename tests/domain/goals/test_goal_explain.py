"""The goal box's explanation (domain/goal_explain.py), on conftest.py's worlds: what each clause
means, how its names resolve, ambiguous names with their candidates, unknown words; and that it
agrees with parse_goal on whether the goal reads."""

from __future__ import annotations

import pytest

from domain.errors import GoalError
from domain.goals.explain import explain_goal
from domain.goals.parse import parse_goal
from domain.world.model import World


def test_any_of_clause_is_explained_with_its_candidates(rotor_world: World) -> None:
    ex = explain_goal("box on press table", rotor_world)
    (clause,) = ex.clauses
    assert ex.ok and clause.ok
    assert clause.meaning == "box on press table -> any of box1, box2 on rotor_press_table"
    box, table = clause.names
    assert (box.phrase, box.ids, box.ambiguous) == ("box", ("box1", "box2"), True)
    assert (table.tier, table.ids) == ("subset", ("rotor_press_table",))


def test_definite_ambiguous_name_fails_with_the_names_to_choose_from(rotor_world: World) -> None:
    (clause,) = explain_goal("the box on press table", rotor_world).clauses
    assert not clause.ok and "is ambiguous" in clause.error
    assert clause.names[0].ids == ("box1", "box2")


def test_unknown_words_are_listed_per_clause(rotor_world: World) -> None:
    ex = explain_goal("box1 on press tabel and go to warehouse", rotor_world)
    first, second = ex.clauses
    assert not ex.ok and not first.ok and second.ok
    assert first.unknown == ("tabel",)
    assert second.meaning == "go to warehouse -> little_helper at warehouse"


def test_universal_and_holding_clauses(yard_world: World) -> None:
    ex = explain_goal("all boxes on table 2, pr2 holding screw bag", yard_world)
    boxes, held = ex.clauses
    assert boxes.literals == ("on(box.1, table.2)", "on(box.2, table.2)", "on(box.3, table.2)")
    assert held.meaning.endswith("pr2 holding bag.1")


def test_a_collective_subject_is_one_clause_as_parse_goal_reads_it(rotor_world: World) -> None:
    ex = explain_goal("box1 and box2 on press table", rotor_world)
    assert [c.text for c in ex.clauses] == ["box1 and box2 on press table"]
    assert ex.ok and ex.clauses[0].literals == (
        "on(box1, rotor_press_table)",
        "on(box2, rotor_press_table)",
    )


def test_contradiction_is_the_whole_goals_error(rotor_world: World) -> None:
    ex = explain_goal("box1 on press table, holding box1", rotor_world)
    assert all(c.ok for c in ex.clauses) and not ex.ok
    assert "contradictory" in ex.error


@pytest.mark.parametrize(
    "text",
    ["", "box", "box on", "put box1 on the press table", "robot at warehouse", "frobnicate"],
)
def test_explanation_agrees_with_parse_goal(rotor_world: World, text: str) -> None:
    try:
        parse_goal(text, rotor_world)
        reads = True
    except GoalError:
        reads = False
    assert explain_goal(text, rotor_world).ok is reads
