"""The fleet model's plans: no step that no goal or robot needs (factory_small), most of a
fleet at work where its neighbourhoods alone left many robots idle, an object addressed to a
robot moved by it alone, a chain learned by a robot alone no fleet's chain, and a search that
still gains is not cut short by its work budget, and solving neighbourhoods ahead changes no
plan (generated floors)."""

from __future__ import annotations

import pytest

from domain.goals.parse import parse_goal
from planner.execution.session import ROUTES, SKILL_PROFILES, open_session
from planner.planning import plan


@pytest.mark.parametrize(
    "goal",
    [
        "box2 on packing_table and box3 on assembly_table",  # bench makespan's gen-2r-8
        "box4 on packing_table and box3 on assembly_table",  # and gen-2r-12
    ],
)
def test_no_robot_parks_at_the_end_when_no_one_needs_its_station(goal: str) -> None:
    # a relative gap on the model's one weighted objective (the makespan first) let the solver
    # stop with a Little Helper's park as its last step, its station wanted by no one after it
    world = open_session("factory_small").world
    res = plan(world, parse_goal(goal, world), SKILL_PROFILES, routes=ROUTES, planner="auto")
    assert res.solved and res.planner == "fleet-cpsat"
    calls = res.calls
    for i, c in enumerate(calls):
        if c.schema != "park":
            continue
        later = calls[i + 1 :]
        robot, station = c.binding["robot"], c.binding["origin"]
        needed = any(station in (d.binding.get("station"), d.binding.get("origin")) for d in later)
        assert needed or any(d.binding["robot"] == robot for d in later), (c, calls)


def test_most_robots_work_when_the_neighbourhoods_leave_many_idle() -> None:
    # bench fleet's 10 robots / 12 goals, seed 5: the neighbourhoods stopped with seven robots
    # at work (three Little Helpers idle, five PR2s with two transports each; 120.3 s with the
    # duration figures before 7a1c22a); the wide neighbourhood gives one of them a PR2's
    # transport within that makespan
    from planner.bench.fleet import Floor, floor_world

    world, goal = floor_world(Floor(10, 12, 5))
    res = plan(world, goal, SKILL_PROFILES, routes=ROUTES, planner="auto")
    assert res.solved and res.schedule is not None and res.bound_s is not None
    assert len({c.binding["robot"] for c in res.calls}) >= 8
    assert res.schedule.makespan_s <= 1.25 * res.bound_s


def test_a_search_still_gaining_goes_on_within_its_work_budget() -> None:
    # 8 robots / 16 goals, seed 8: a budget of 0.25 work per second of the limit stopped the
    # neighbourhoods while they still gained, at 161.6 s (1.264x the bound); 0.35: 153.3 s
    from planner.bench.fleet import Floor, floor_world

    world, goal = floor_world(Floor(8, 16, 8))
    res = plan(world, goal, SKILL_PROFILES, routes=ROUTES, planner="auto")
    assert res.solved and res.schedule is not None and res.bound_s is not None
    assert res.schedule.makespan_s <= 1.25 * res.bound_s


@pytest.mark.parametrize("seed", [0, 5])
def test_an_object_addressed_to_a_robot_is_moved_by_that_robot_alone(seed: int) -> None:
    """An object addressed to a robot ("little_helper_1: put box_0 on table_0"): the fleet
    model plans it (its options as the PDDL problem allows: the other robots may not pick the
    box), and the addressed robot picks."""
    from robots.profiles import MODELS
    from scenarios.generators import logistics

    world = logistics(4, 4, 0, MODELS, ("little_helper", "pr2", "little_helper"), seed=seed).world
    moved = [o for o in sorted(world.objects) if world.objects[o].location.surface != "table_0"]  # type: ignore[union-attr]
    for robot in sorted(world.robots):
        goal = parse_goal(f"{robot}: put {moved[0]} on table_0", world)
        res = plan(world, goal, SKILL_PROFILES, routes=ROUTES, planner="auto")
        assert res.solved and res.planner == "fleet-cpsat"
        assert {c.binding["robot"] for c in res.calls if c.skill == "pick"} == {robot}


def test_a_chain_learned_by_a_robot_alone_leaves_a_fleet_its_way_off_a_station() -> None:
    """A Little Helper alone (rotor_press) learns no park, there being nobody to make way for;
    a fleet's Little Helpers planned later in the same process still have theirs."""
    from planner.planning.fleet import chains
    from planner.planning.fleet.tasks import tasks
    from robots.profiles import MODELS
    from scenarios.generators import logistics

    chains._CHAINS.clear()
    alone = open_session("rotor_press").world
    goal = parse_goal("box1 on press table", alone)
    assert plan(alone, goal, SKILL_PROFILES, routes=ROUTES, planner="auto").solved
    gen = logistics(4, 4, 2, MODELS, ("little_helper", "little_helper"), seed=1)
    world = gen.world
    todo = tasks(world, parse_goal(gen.goal, world))
    robot = sorted(world.robots)[0]
    chain = chains.chain_for(world, SKILL_PROFILES, robot, todo, 0)
    assert chain is not None and chain.park is not None


def test_solving_the_next_neighbourhood_ahead_leaves_the_plan_as_it_was(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # 8 robots / 12 goals, seed 2 (a bench fleet floor): the same model, hint and work limit
    # give the same result on either core, so the plan is that of one neighbourhood at a time
    from planner.bench.fleet import Floor, floor_world
    from planner.planning.fleet import neighbourhoods

    world, goal = floor_world(Floor(8, 12, 2))
    plans = {}
    for ahead in (False, True):
        monkeypatch.setattr(neighbourhoods, "AHEAD", ahead)
        res = plan(world, goal, SKILL_PROFILES, routes=ROUTES, planner="auto")
        assert res.solved and res.schedule is not None
        plans[ahead] = (res.calls, res.schedule.makespan_s)
    assert plans[True] == plans[False]
