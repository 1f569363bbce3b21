"""The relaxed-reachability check (planner/planning/reachability.py): an unsolvable goal is
refused before any search with the clause, the cause (capacity, reach, a contradiction) and what
would make it solvable; every goal of the scenario catalogue that is solvable passes it."""

from __future__ import annotations

import pytest

from domain.goals.parse import parse_goal
from domain.goals.refusal import Cause, Refusal
from domain.world.model import World
from planner import open_session
from planner.execution.session import MODELS, ROUTES, SKILL_PROFILES
from planner.planning import PlanStatus, plan
from planner.planning.reachability import check_goal
from scenarios.catalogue import CATALOGUE, Case
from scenarios.families import Size, generate
from scenarios.loader import load_world


def refused(world: World, text: str, robots: tuple[str, ...] | None = None) -> Refusal:
    found = check_goal(world, parse_goal(text, world), robots)
    assert found is not None, f"{text!r} passed the relaxed check"
    return found


@pytest.fixture
def rotor() -> World:
    return load_world("rotor_press", MODELS)


@pytest.fixture
def trio() -> World:
    return load_world("factory_trio", MODELS)


def test_two_objects_on_a_platform_that_holds_one_is_a_capacity_clash(rotor: World) -> None:
    why = refused(rotor, "a box on the platform and the other box on the platform")
    assert why.cause is Cause.CAPACITY
    assert why.clause == "the other box on the platform"
    assert why.reason == "platform holds one object of that size; the goal puts two there"
    assert why.way_out.startswith("Put some of them elsewhere, e.g. on ")


def test_a_surface_out_of_every_robots_reach_is_refused_with_the_reachable_ones(
    trio: World,
) -> None:
    trio.cannot_place |= {(r, "press_table") for r in trio.robots}
    why = refused(trio, "box1 on the press table")
    assert why.cause is Cause.REACH and why.clause == "box1 on press_table"
    assert (
        why.reason == "press_table is out of reach of every acting robot (helper_a, helper_b, pr2)"
    )
    assert "assembly_table" in why.way_out and "press_table" not in why.way_out


def test_a_clause_addressed_to_a_robot_that_does_not_act_names_it(trio: World) -> None:
    why = refused(trio, "pr2: put box1 on the press table", ("helper_a",))
    assert why.cause is Cause.REACH
    assert why.reason == "box1 is addressed to pr2, which does not act in this plan"


def test_an_object_out_of_reach_is_refused(trio: World) -> None:
    trio.out_of_reach |= {(r, "box1") for r in trio.robots}
    why = refused(trio, "box1 on the press table")
    assert why.reason == "box1 is out of reach of helper_a, helper_b, pr2"


def test_a_count_that_too_few_reachable_things_meet_is_a_contradiction(rotor: World) -> None:
    rotor.out_of_reach.add(("little_helper", "box2"))
    why = refused(rotor, "a box on the press table and the other box on the press table")
    assert why.cause is Cause.CONTRADICTION
    assert why.reason == "it needs 2 different objects, and only 1 can get there (box1)"


def test_clearing_a_platform_whose_robot_does_not_act_is_refused(trio: World) -> None:
    trio.objects["box1"] = _on(trio, "box1", "platform_a")
    why = refused(trio, "nothing on platform a", ("pr2",))
    assert why.cause is Cause.REACH and "helper_a" in why.reason


def test_plan_refuses_before_it_searches(trio: World) -> None:
    trio.cannot_place |= {(r, "press_table") for r in trio.robots}
    goal = parse_goal("box1 on the press table", trio)
    for planner in ("auto", "pyperplan"):
        result = plan(trio, goal, SKILL_PROFILES, routes=ROUTES, planner=planner)
        assert result.status is PlanStatus.UNSOLVABLE and not result.timings  # no search ran
        assert result.message.startswith("'box1 on press_table' cannot be met (reach): ")


SOLVABLE = [c for c in CATALOGUE if c.solvable]


@pytest.mark.parametrize("case", SOLVABLE, ids=lambda c: f"{c.scenario}:{c.goal}:{c.robot}")
def test_every_solvable_catalogue_goal_passes(case: Case) -> None:
    s = open_session(case.scenario, case.robot)
    assert check_goal(s.world, s.goal(case.goal), s.robots) is None


def _on(world: World, item: str, surface: str):  # type: ignore[no-untyped-def]
    from dataclasses import replace

    from domain.world.entities import OnSurface
    from domain.world.pose import Pose

    return replace(world.objects[item], location=OnSurface(surface, Pose()))


@pytest.mark.parametrize("seed", range(6))
def test_an_idle_robot_docked_where_the_goal_must_be_worked_is_named(seed: int) -> None:
    """Generated floors: a robot that does not act stands at the station of the clause's
    destination. The refusal names it, the station and the way out (let it act); letting it act
    passes the check."""
    inst = generate("multi-robot", Size(4, 6, 1), MODELS, seed)
    world = inst.world
    goal = parse_goal(inst.goal, world)
    _item, target = goal.clauses[0].args  # type: ignore[union-attr]
    station = world.surface(target).station
    assert station is not None
    idle, *acting = sorted(world.robots)
    for r in acting:  # nobody else on that station
        if world.robot(r).station == station:
            world.move_robot(r, world.robot(r).pose, None)
    world.move_robot(idle, world.station(station).pose, station)
    why = check_goal(world, goal, tuple(acting))
    assert why is not None and why.cause is Cause.REACH
    assert f"{idle} stands at {station}" in why.reason and f"placed on {target}" in why.reason
    assert why.way_out.startswith(f"Let {idle} act")
    assert check_goal(world, goal, None) is None


def test_a_missing_object_is_named_as_missing(rotor: World) -> None:
    rotor.mark_missing("box1")
    why = refused(rotor, "box1 on the press table")
    assert why.reason == "box1 is missing: no robot has seen it where the world model had it"
    assert why.way_out.startswith("Put box1 back where a robot can see it")
