"""A goal of transports planned by the fleet model: tasks -> chains -> CP-SAT -> checked plan."""

from __future__ import annotations

import logging
import time
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

from domain.goals.goal import Goal
from domain.world.model import World
from planner.planning import engines
from planner.planning.engines import PlanResult, PlanStatus
from planner.planning.fleet.build import build, hint_of, steps
from planner.planning.fleet.durations import Durations
from planner.planning.fleet.tasks import only_tasks, tasks
from planner.planning.schedule import schedule
from skills.profile import RobotProfile
from skills.results import SkillCall

if TYPE_CHECKING:
    from planner.planning.fleet import model

log = logging.getLogger(__name__)
NAME = "fleet-cpsat"


def covers(world: World, goal: Goal, robots: Sequence[str]) -> bool:
    """Whether the fleet model plans ``goal``: only transports (and clauses true already); an
    acting robot holds (gripper and platform) at most one object, and only one the goal moves."""
    todo = tasks(world, goal)
    if not only_tasks(world, goal, todo):
        return False
    moved = {t.obj for t in todo}
    for r in robots:
        platform = world.platform_of(r)
        held = [o.id for o in (world.held_by(r),) if o is not None]
        held += [o.id for o in world.objects_on(platform.id)] if platform else []
        if len(held) > 1 or not set(held) <= moved:
            return False
    return True


def fleet_plan(
    world: World,
    goal: Goal,
    profiles: Mapping[str, RobotProfile],
    robots: Sequence[str],
    *,
    seed: int = 0,
    time_limit_s: float = 5.0,
    hint: Sequence[SkillCall] = (),
    objective: model.Objective = "makespan",
    again_s: float | None = None,
) -> PlanResult | None:
    """The plan of the fleet model (module :mod:`planner.planning.fleet.model`), checked by the
    plan validator; None when the model does not cover the goal or finds no valid plan (the
    caller plans classically). ``again_s``: a longer limit [s] to solve again with when
    ``time_limit_s`` finds no plan (a replan's short solve has no start schedule when robots
    under way are bound for each other's stations; bench fleet's 8/12 seed 3: 136.3 s in 2.5-3.3 s,
    the FD driver's 173.2 s in 0.7 s)."""
    if not covers(world, goal, robots):
        return None
    # imported where used: OR-Tools' cp_model imports pandas, the validator unified-planning's
    # engines (with scipy.stats); a goal the model does not cover needs neither
    from planner.planning.check import fault
    from planner.planning.fleet import model

    t0 = time.perf_counter()
    todo = tasks(world, goal)
    built = build(world, profiles, robots, goal, todo, Durations(world), seed)
    if built is None:
        return None
    t1 = time.perf_counter()
    hinted = hint_of(built, todo, hint) if hint else None
    sol = model.solve(built.fleet, time_limit_s, hinted, objective)
    if not sol.found and again_s is not None and again_s > time_limit_s:
        log.info(
            "fleet model: %s in %g s; again with %g s", sol.status.value, time_limit_s, again_s
        )
        sol = model.solve(built.fleet, again_s, hinted, objective)
    t2 = time.perf_counter()
    if not sol.found:
        log.info("fleet model: %s", sol.status.value)
        return None
    actions = steps(world, built, todo, sol)
    facts = built.facts if list(robots) == sorted(robots) else None  # as the check's
    why = fault(world, goal, robots, actions, facts)
    if why is not None:
        log.error("fleet model's plan failed validation (a bug: %s); planning classically", why)
        return None
    t3 = time.perf_counter()
    calls = engines.bind_plan(world, actions, profiles, seed)
    sched = schedule(world, calls)
    t4 = time.perf_counter()
    timings = {"build_s": t1 - t0, "solve_s": t2 - t1, "check_s": t3 - t2, "bind_s": t4 - t3}
    return PlanResult(
        PlanStatus.SOLVED,
        goal,
        NAME,
        calls,
        time_s=t4 - t0,
        timings=timings,
        schedule=sched,
        bound_s=sol.bound_s,
        gap=sol.gap,
    )
