"""Planning for the time to finish (makespan), not the number of steps.

``plan`` (the one the executor and the CLI call) plans with the chosen engine and schedules the
result (:mod:`planner.planning.schedule`). With ``auto`` it also tries task allocation: every
"object on surface" goal clause is given to one robot, the assignments ranked by an estimated
makespan (every robot doing its objects alone in the best order; exhaustively up to
:data:`MAX_ASSIGNMENTS`, else greedily), and the best :data:`TRIED` planned two ways: the whole
problem with the other robots barred from each object, and each robot's clauses planned alone
and merged (:mod:`planner.planning.compose`); for goals of up to ``optimum.MAX_TASKS`` such
clauses also the least-makespan plan of an exhaustive search (:mod:`planner.planning.optimum`).
The plan with the lowest scheduled makespan wins; its schedule then predicts the traffic on
the floor (drives that meet give way, robots standing in a route are driven round:
:mod:`planner.planning.traffic`), which is the estimate it is given (choosing by it chose worse
plans, measured).
Measured with ``skillplan bench makespan``: satisficing engines put the goals on whichever robot
they reach first, and cost-optimal search (``fast-downward-opt`` with the action costs) minimises
the sum of durations and leaves robots idle; allocation balances the robots.
"""

from __future__ import annotations

import itertools
import logging
import time
from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import Literal

from domain.goals.goal import Goal
from domain.pddl.export import PlannedAction, build_problem
from domain.predicates import OFF_STATION, Atom
from domain.world.entities import OnSurface
from domain.world.model import World
from planner.planning import costs, engines, optimum
from planner.planning.compose import actions_of, merge, subgoal, unbound
from planner.planning.costs import duration_s
from planner.planning.engines import PlanResult, PlanStatus
from planner.planning.prune import reaches
from planner.planning.schedule import schedule
from skills.durations import RouteModel
from skills.library import planning_schemas
from skills.profile import RobotProfile

log = logging.getLogger(__name__)

MAX_ASSIGNMENTS = 729  # robots ** clauses up to which every assignment is estimated
TRIED = 4  # the best estimated assignments that are planned
MAX_CLAUSES = 8  # no allocation for larger goals (planning time)

Task = tuple[str, str, str]  # (object, from station, to station)
Objective = Literal["makespan", "cost"]
OBJECTIVES: tuple[Objective, ...] = ("makespan", "cost")


def plan(
    world: World,
    goal: Goal,
    profiles: Mapping[str, RobotProfile],
    *,
    routes: RouteModel,
    planner: str = "auto",
    robots: Sequence[str] | None = None,
    timeout_s: float = 60.0,
    seed: int = 0,
    objective: Objective = "makespan",
) -> PlanResult:
    """Plan ``goal`` (see :func:`planner.planning.engines.plan`) with a schedule, drives timed
    by ``routes``. ``auto`` keeps, of the plans it finds, the one of least estimated
    ``objective``: the makespan with the robots working at once, or the sum of the durations
    ("cost", steps one at a time)."""
    with costs.using(routes):
        return _plan(
            world,
            goal,
            profiles,
            planner=planner,
            robots=robots,
            timeout_s=timeout_s,
            seed=seed,
            objective=objective,
        )


def _plan(
    world: World,
    goal: Goal,
    profiles: Mapping[str, RobotProfile],
    *,
    planner: str,
    robots: Sequence[str] | None,
    timeout_s: float,
    seed: int,
    objective: Objective,
) -> PlanResult:
    if objective not in OBJECTIVES:
        raise ValueError(f"objective must be one of {OBJECTIVES}, not {objective!r}")
    kw = {"planner": planner, "robots": robots, "timeout_s": timeout_s, "seed": seed}
    best = _scheduled(world, engines.plan(world, goal, profiles, **kw))  # type: ignore[arg-type]
    if not best.solved or planner != "auto":
        return _traffic(world, best)

    def value(r: PlanResult) -> float:
        assert r.schedule is not None
        return r.schedule.makespan_s if objective == "makespan" else r.schedule.cost_s

    acting = sorted(robots if robots is not None else world.robots)
    t0 = time.perf_counter()
    exact = _optimal(world, goal, profiles, acting, seed)
    if exact is not None and value(exact) < value(best) - 1e-6:
        best = exact
    solo: dict[tuple[str, tuple[int, ...]], PlanResult] = {}  # per robot and clauses
    for who in assignments(world, goal, acting)[:TRIED]:
        trial = world.copy()
        trial.out_of_reach |= _forbidden(world, goal, acting, who)
        candidates = [
            _scheduled(world, engines.plan(trial, goal, profiles, **kw)),  # type: ignore[arg-type]
            _composed(world, goal, profiles, acting, who, seed, timeout_s, solo),
        ]
        for result in candidates:
            if result is None or not result.solved:
                continue
            if value(result) < value(best) - 1e-6:
                best = replace(result, planner=f"{result.planner}+allocation")
    return _traffic(world, replace(best, time_s=best.time_s + time.perf_counter() - t0))


def _traffic(world: World, result: PlanResult) -> PlanResult:
    """The chosen plan's schedule with the waits of the traffic on the floor predicted."""
    if not result.solved:
        return result
    return replace(result, schedule=schedule(world, result.calls, give_way=True))


def _composed(
    world: World,
    goal: Goal,
    profiles: Mapping[str, RobotProfile],
    robots: Sequence[str],
    who: Sequence[int],
    seed: int,
    timeout_s: float,
    solo: dict[tuple[str, tuple[int, ...]], PlanResult],
) -> PlanResult | None:
    """Each robot's clauses planned with it alone, merged (planning.compose); None if that
    fails."""
    index = task_clauses(world, goal)
    if len(index) != len(goal.clauses):
        return None  # clauses other than "object on table": no split
    plans = {}
    engine = "auto"
    for k, r in enumerate(robots):
        mine = [index[i] for i, w in enumerate(who) if w == k]
        if not mine:
            continue
        key = (r, tuple(mine))
        if key not in solo:
            sub = subgoal(goal, mine)
            solo[key] = engines.plan(
                world, sub, profiles, robots=[r], timeout_s=timeout_s, seed=seed
            )
        res = solo[key]
        if not res.solved:
            return None
        engine = res.planner
        plans[r] = actions_of(res.calls)
    init = build_problem(world, goal, planning_schemas(), robots).init
    best: tuple[float, list[PlannedAction]] | None = None
    for order in [(), *itertools.permutations(sorted(plans))]:
        merged = merge(world, plans, order)
        if merged is None or not reaches(init, merged, goal):
            continue
        span = schedule(world, unbound(merged)).makespan_s
        if best is None or span < best[0] - 1e-6:
            best = (span, merged)
    if best is None:
        log.info("no composed plan for %s", who)
        return None
    calls = engines.bind_plan(world, best[1], profiles, seed)
    sched = schedule(world, calls)
    return PlanResult(PlanStatus.SOLVED, goal, f"{engine}+composed", calls, schedule=sched)


def _optimal(
    world: World,
    goal: Goal,
    profiles: Mapping[str, RobotProfile],
    robots: Sequence[str],
    seed: int,
) -> PlanResult | None:
    """The plan of least estimated makespan among those :mod:`planner.planning.optimum`
    searches (goals of up to ``optimum.MAX_TASKS`` "object on table" clauses not yet true, the
    other clauses true already, as after some steps of a run); None if the goal has other
    clauses, is larger, or the plan found does not reach it."""
    index = task_clauses(world, goal)
    rest = [c for k, c in enumerate(goal.clauses) if k not in index]
    if not index or not all(isinstance(c, Atom) and c.holds(world) for c in rest):
        return None
    t0 = time.perf_counter()
    todo = tasks(world, goal)
    init = build_problem(world, goal, planning_schemas(), robots).init
    tables = []
    for k in index:
        obj, dst = goal.clauses[k].args  # type: ignore[union-attr]
        loc = world.objects[obj].location
        assert isinstance(loc, OnSurface)
        tables.append((loc.surface, dst))
    sol = optimum.solve(world, robots, todo, init, tables=[dst for _, dst in tables])
    if sol is None:
        return None
    acts = optimum.actions(world, tables, todo, sol)
    if not reaches(init, acts, goal):
        log.warning("the optimal plan for %s does not reach the goal", goal)
        return None
    calls = engines.bind_plan(world, acts, profiles, seed)
    sched = schedule(world, calls)
    log.info(
        "optimum: makespan %.1f s (searched %.1f s, %d orders)",
        sched.makespan_s,
        sol.makespan_s,
        sol.evaluations,
    )
    return PlanResult(
        PlanStatus.SOLVED,
        goal,
        "optimum",
        calls,
        time_s=time.perf_counter() - t0,
        schedule=sched,
    )


def _scheduled(world: World, result: PlanResult) -> PlanResult:
    if not result.solved:
        return result
    return replace(result, schedule=schedule(world, result.calls))


def tasks(world: World, goal: Goal) -> list[Task]:
    """The goal's "object on a station's surface" clauses not yet true: (object, from, to)."""
    return [t for _, t in _tasks(world, goal)]


def task_clauses(world: World, goal: Goal) -> list[int]:
    """The indices of the clauses :func:`tasks` returns, in the same order."""
    return [k for k, _ in _tasks(world, goal)]


def _tasks(world: World, goal: Goal) -> list[tuple[int, Task]]:
    out = []
    for k, c in enumerate(goal.clauses):
        if not isinstance(c, Atom) or c.predicate != "on" or not c.positive or c.holds(world):
            continue
        obj, dst = c.args
        loc = world.objects[obj].location if obj in world.objects else None
        if not isinstance(loc, OnSurface):
            continue
        a, b = world.surface(loc.surface).station, world.surface(dst).station
        if a is not None and b is not None:
            out.append((k, (obj, a, b)))
    return out


def task_s(world: World, robot: str, here: str, task: Task) -> float:
    """Estimated seconds for ``robot`` at station ``here`` to carry out ``task``."""
    r = world.robot(robot)
    _obj, a, b = task
    n = 1 if r.capabilities.may_drive_holding else 2  # else: onto its platform and off again
    pick = duration_s(world, "pick", {"robot": robot})
    place = duration_s(world, "place", {"robot": robot})
    go = duration_s(world, "drive_to_station", {"robot": robot, "origin": here, "station": a})
    carry = duration_s(world, "drive_to_station", {"robot": robot, "origin": a, "station": b})
    return go + carry + n * (pick + place)


def _robot_s(world: World, robot: str, mine: list[Task]) -> float:
    best = float("inf")
    orders = itertools.permutations(mine) if len(mine) <= 3 else [tuple(mine)]
    for order in orders:
        here, t = world.robot(robot).station or OFF_STATION, 0.0
        for task in order:
            t += task_s(world, robot, here, task)
            here = task[2]
        best = min(best, t)
    return best


def _estimate(world: World, robots: Sequence[str], tasks_: list[Task], who: Sequence[int]) -> float:
    return max(
        _robot_s(world, r, [t for t, w in zip(tasks_, who, strict=True) if w == k])
        for k, r in enumerate(robots)
    )


def _forbidden(
    world: World, goal: Goal, robots: Sequence[str], who: Sequence[int]
) -> set[tuple[str, str]]:
    """The (robot, object) pairs an assignment forbids: every other robot's objects."""
    todo = tasks(world, goal)
    return {
        (r, t[0]) for t, w in zip(todo, who, strict=True) for j, r in enumerate(robots) if j != w
    }


def assignments(world: World, goal: Goal, robots: Sequence[str]) -> list[tuple[int, ...]]:
    """Assignments of the goal's tasks (:func:`tasks`) to robots (indices into ``robots``),
    best estimated makespan first."""
    todo = tasks(world, goal)
    if len(robots) < 2 or not todo or len(goal.clauses) > MAX_CLAUSES:
        return []
    k, n = len(robots), len(todo)
    if k**n <= MAX_ASSIGNMENTS:
        options = list(itertools.product(range(k), repeat=n))
    else:
        options = [_greedy(world, robots, todo)]
    return sorted(options, key=lambda who: (_estimate(world, robots, todo, who), who))


def _greedy(world: World, robots: Sequence[str], todo: list[Task]) -> tuple[int, ...]:
    """Longest task first, each to the robot that would finish it earliest."""
    who = [0] * len(todo)
    load: list[list[Task]] = [[] for _ in robots]
    order = sorted(range(len(todo)), key=lambda i: -task_s(world, robots[0], OFF_STATION, todo[i]))
    for i in order:
        ends = [_robot_s(world, r, [*load[k], todo[i]]) for k, r in enumerate(robots)]
        k = min(range(len(robots)), key=lambda j: ends[j])
        who[i] = k
        load[k].append(todo[i])
    return tuple(who)
