"""Goal -> plan: the paper's sequence, capabilities shaping plans, every engine, plain failures."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from domain.goals.parse import parse_goal
from planner.errors import PlannerError
from planner.execution.session import ROUTES
from planner.planning import ENGINES, PlanStatus, plan


def _skills(result):
    return [(c.skill, c.binding.get("surface") or c.binding.get("station")) for c in result.calls]


def test_little_helper_uses_its_platform_as_in_the_paper(rotor):
    result = plan(
        rotor.world, parse_goal("box on press table", rotor.world), rotor.profiles, routes=ROUTES
    )
    assert result.solved
    assert _skills(result) == [
        ("drive_to_station", "warehouse"),
        ("pick", "warehouse_table"),
        ("place", "platform"),
        ("drive_to_station", "rotor_press_station"),
        ("pick", "platform"),
        ("place", "rotor_press_table"),
    ]
    assert len(result.chosen) == 1  # "box" is existential: the plan says which one


def test_pr2_plans_without_a_platform(rotor_pr2):
    w = rotor_pr2.world
    result = plan(
        w,
        parse_goal("box on press table", w),
        rotor_pr2.profiles,
        routes=ROUTES,
        robots=rotor_pr2.robots,
    )
    assert [s for s, _ in _skills(result)] == [
        "drive_to_station",
        "pick",
        "drive_to_station",
        "place",
    ]


@pytest.mark.parametrize("engine", sorted(ENGINES))
def test_every_engine_gives_the_same_six_step_plan(rotor, engine):
    result = plan(
        rotor.world,
        parse_goal("box1 on press table", rotor.world),
        rotor.profiles,
        routes=ROUTES,
        planner=engine,
    )
    assert result.solved and len(result.calls) == 6
    assert result.planner == engine


@pytest.mark.parametrize("engine", ["fast-downward", "fast-downward-opt"])
def test_fast_downward_plans_at_once_in_one_folder_do_not_mix(rotor, engine):
    """Two Fast Downward plans at once in one working directory (threads here; pytest's
    workers, ``bench --jobs 2``): each reads its own translation (the driver's default
    output.sas in the working directory mixed them: 5-8 of 30 came back unsolvable)."""
    from concurrent.futures import ThreadPoolExecutor

    goal = parse_goal("box1 on press table", rotor.world)

    def one(_: int) -> bool:
        got = plan(rotor.world, goal, rotor.profiles, routes=ROUTES, planner=engine)
        return got.solved and len(got.calls) == 6

    with ThreadPoolExecutor(2) as pool:
        assert all(pool.map(one, range(8)))


def test_place_spots_are_bound_free_and_on_the_surface(rotor):
    result = plan(
        rotor.world,
        parse_goal("all boxes on press table", rotor.world),
        rotor.profiles,
        routes=ROUTES,
    )
    spots = [
        (c.binding["x"], c.binding["y"])
        for c in result.calls
        if c.skill == "place" and c.binding["surface"] == "rotor_press_table"
    ]
    assert len(spots) == 2 and spots[0] != spots[1]
    table = rotor.world.surface("rotor_press_table")
    assert all(table.contains(x, y) for x, y in spots)


def test_unreachable_goal_says_so(rotor):
    w = rotor.world
    result = plan(
        w, parse_goal("box1 on press table", w), rotor.profiles, routes=ROUTES, robots=()
    )  # nobody may act
    assert result.status is PlanStatus.UNSOLVABLE
    assert "no robot acts in this plan" in result.message  # refused by the relaxed check


def _no_room_for(world, robot, surface):
    """Every spot of ``surface`` marked as one where ``robot``'s place failed to reach."""
    sx, sy = world.surface(surface).size
    world.bad_spots |= {
        (robot, surface, x / 20, y / 20)
        for x in range(int(sx * 20) + 1)
        for y in range(int(sy * 20) + 1)
    }


def test_a_place_with_no_room_in_reach_goes_to_a_robot_with_room(factory):
    w = factory.world
    goal = parse_goal("box1 on packing table", w)
    first = plan(w, goal, factory.profiles, routes=ROUTES)
    placer = next(
        c.binding["robot"] for c in first.calls if c.binding.get("surface") == "packing_table"
    )
    _no_room_for(w, placer, "packing_table")
    result = plan(w, goal, factory.profiles, routes=ROUTES)
    assert result.solved
    placers = {
        c.binding["robot"] for c in result.calls if c.binding.get("surface") == "packing_table"
    }
    assert placers and placer not in placers


def test_no_room_in_any_robots_reach_makes_the_goal_unreachable(factory):
    w = factory.world
    for robot in w.robots:
        _no_room_for(w, robot, "packing_table")
    result = plan(w, parse_goal("box1 on packing table", w), factory.profiles, routes=ROUTES)
    assert result.status is PlanStatus.UNSOLVABLE
    assert "no free spot on packing table" in result.message


def test_multi_robot_plans_over_all_robots_unless_one_is_named(factory):
    w = factory.world
    goal = parse_goal("finished pump on packing table and full rotor box on platform", w)
    both = plan(w, goal, factory.profiles, routes=ROUTES)
    assert both.solved
    assert {c.binding["robot"] for c in both.calls} == {"pr2", "little_helper"}
    only_pr2 = plan(w, goal, factory.profiles, routes=ROUTES, robots=("pr2",))
    assert only_pr2.status is PlanStatus.UNSOLVABLE  # the platform is the Little Helper's


def test_unknown_planner_lists_the_known_ones(rotor):
    with pytest.raises(PlannerError, match="pyperplan"):
        plan(
            rotor.world,
            parse_goal("box1 on press table", rotor.world),
            rotor.profiles,
            routes=ROUTES,
            planner="magic",
        )


def test_auto_gives_the_same_plan_in_every_process() -> None:
    """Python's string hashing differs between processes; auto's plan must not."""
    goal = "finished pump on packing table and full rotor box on assembly table"
    cli = "from planner.cli import main; raise SystemExit(main())"
    argv = [sys.executable, "-c", cli, "plan", "factory_trio", "--goal", goal, "--json"]
    plans = []
    for hash_seed in ("1", "2"):
        env = {**os.environ, "PYTHONHASHSEED": hash_seed}
        out = subprocess.run(argv, env=env, capture_output=True, text=True, check=True).stdout
        plans.append(json.loads(out)["plan"])
    assert plans[0] == plans[1]


def test_a_replan_the_short_solve_cannot_plan_gets_a_plan_s_limit(rotor, monkeypatch):
    """A replan (warm-started from the remaining plan) whose short solve finds no plan, as when
    no start schedule exists, is planned by the fleet model with a plan's limit before the
    classical planners are asked."""
    from planner.planning import makespan
    from planner.planning.fleet import model
    from planner.planning.fleet.problem import Solution, SolveStatus

    goal = parse_goal("box1 on press table", rotor.world)
    first = plan(rotor.world, goal, rotor.profiles, routes=ROUTES)
    limits: list[float] = []
    solve = model.solve

    def short_finds_none(fleet, time_limit_s=5.0, hint=None, objective="makespan"):
        limits.append(time_limit_s)
        if time_limit_s < makespan.FLEET_LIMIT_S:
            return Solution(SolveStatus.UNKNOWN, {}, 0.0, 0.0, 0.0)
        return solve(fleet, time_limit_s, hint, objective)

    monkeypatch.setattr(model, "solve", short_finds_none)
    again = plan(rotor.world, goal, rotor.profiles, routes=ROUTES, hint=first.calls)
    assert limits == [makespan.REPLAN_LIMIT_S, makespan.FLEET_LIMIT_S]
    assert again.solved and again.planner == first.planner


@pytest.mark.parametrize("planner", ["auto", "pyperplan"])
def test_a_plan_the_validator_refuses_is_an_error_not_a_plan(rotor, planner, monkeypatch):
    """Every planner's plan is checked by unified-planning's plan validator before it is bound:
    a search that returned a plan one pick short (a bug in it) gives an error naming the step
    that fails, and no steps."""
    from planner.planning import engines

    goal = parse_goal("box on press table", rotor.world)
    if planner == "auto":
        solve = engines._solve_direct

        def one_pick_short(task, timeout_s):
            status, message, actions, engine = solve(task, timeout_s)
            return status, message, [a for a in actions if a.schema.skill != "pick"][:3], engine

        monkeypatch.setattr(engines, "_solve_direct", one_pick_short)
    else:
        solve_export = engines.solve_export

        def one_pick_short(export, engine, timeout_s):
            status, message, actions, chosen = solve_export(export, engine, timeout_s)
            return status, message, [a for a in actions if a.schema.skill != "pick"][:3], chosen

        monkeypatch.setattr(engines, "solve_export", one_pick_short)
    res = engines.plan(rotor.world, goal, rotor.profiles, planner=planner)
    assert res.status is PlanStatus.ERROR and not res.calls
    assert "plan validator" in res.message and "step " in res.message
