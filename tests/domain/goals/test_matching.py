"""Which option certifies each clause: the preferred (first) option where it leaves the clauses
of a distinct group different things, else a matching that gives as many clauses one as can,
the same every time."""

from __future__ import annotations

from domain.goals.matching import assign
from domain.predicates import Atom


def on(thing: str, surface: str) -> Atom:
    return Atom("on", (thing, surface))


def test_the_first_options_are_kept_where_they_are_different_things() -> None:
    got = assign({0: [on("a", "t1"), on("b", "t1")], 1: [on("b", "t2")]}, [(0, 1)])
    assert got == {0: on("a", "t1"), 1: on("b", "t2")}


def test_a_group_whose_first_options_collide_is_matched() -> None:
    # "a box on a table and another box on table 2": box a on table 2 is the first option of
    # both clauses; b on table 1 certifies the first so that a certifies the second
    got = assign({0: [on("a", "t2"), on("b", "t1")], 1: [on("a", "t2")]}, [(0, 1)])
    assert got == {0: on("b", "t1"), 1: on("a", "t2")}


def test_clauses_outside_a_group_may_share_a_thing_and_a_clause_without_options_is_left_out() -> (
    None
):
    got = assign({0: [on("a", "t1")], 1: [on("a", "t1")], 2: []}, [])
    assert got == {0: on("a", "t1"), 1: on("a", "t1")}
    # one thing for two clauses of a group: the earlier clause has it, in every process
    assert assign({0: [on("a", "t1")], 1: [on("a", "t2")]}, [(0, 1)]) == {0: on("a", "t1")}
