"""Planning for the time to finish (makespan): which goal takes which path.

``plan`` (the one the executor, the CLI and the console call):

- planner ``auto``, and a goal made only of positive "object on surface" clauses whose objects
  rest on a station's surface (plus clauses true already), every acting robot's gripper and
  platform empty: the fleet model (:mod:`planner.planning.fleet`, OR-Tools CP-SAT) allocates
  the transports to robots and orders them, least makespan first, then fewest robots idle,
  then least sum of the transports' ends (no robot idle while a transport waits), then least sum
  of durations
  (``objective="cost"``: the other way round); its plan is checked by unified-planning's plan
  validator and carries the solver's proven bound (``bound_s``, ``gap``);
- every other goal (negations, existential clauses, objects held or unknown, robots holding
  something), or ``auto`` when the model finds no valid plan: the classical planners
  (:func:`planner.planning.engines.plan`), then the schedule of their plan;
- planners ``pyperplan``, ``fast-downward``, ``fast-downward-opt``: that planner, then the
  schedule (no allocation).

When a plan's place finds no free spot within its robot's reach on the surface
(:class:`domain.errors.NoRoomError`, raised when the place is bound to a spot), that robot and
surface are taken as ``may_place`` false and the goal is planned again (on a copy of the world),
up to ``ROOM_RETRIES`` times; the last plan's result says which surfaces had no room.
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

from domain.errors import NoRoomError
from domain.goals.goal import Goal
from domain.world.model import World
from planner.planning import costs, engines
from planner.planning.engines import PlanResult, PlanStatus
from planner.planning.fleet import fleet_plan
from planner.planning.schedule import schedule
from skills.durations import RouteModel
from skills.profile import RobotProfile
from skills.results import SkillCall

if TYPE_CHECKING:  # the model imports OR-Tools (and pandas): only when it plans
    from planner.planning.fleet.model import Objective

OBJECTIVES: tuple[Objective, ...] = ("makespan", "cost")
FLEET_LIMIT_S = 2.5  # [s] the fleet model's time limit (at most; ``timeout_s`` if less)
REPLAN_LIMIT_S = 0.3  # [s] its limit warm-started from a plan: after a failure on the five
# 10-robot / 16-goal floors of bench fleet, the same makespans as with 1 s on four, 3.7% longer
# on one (99.9 s against 96.3 s)
ROOM_RETRIES = 8  # plans again after a place found no room, at most this many times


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
    hint: Sequence[SkillCall] = (),
) -> PlanResult:
    """Plan ``goal`` with a schedule (see the module docstring), drives timed by ``routes``;
    ``hint``: a plan to start the fleet model from (the remaining plan when replanning)."""
    with costs.using(routes):
        full: list[NoRoomError] = []
        for _ in range(ROOM_RETRIES + 1):
            try:
                result = _plan(
                    world, goal, profiles, planner, robots, timeout_s, seed, objective, hint
                )
            except NoRoomError as e:
                full.append(e)
                world = world.copy()
                world.cannot_place.add((e.robot, e.surface))
                continue
            if full and not result.solved:
                said = "; ".join(str(e) for e in full)
                return replace(result, message=f"{result.message} ({said})")
            return result
        return PlanResult(PlanStatus.UNSOLVABLE, goal, planner, (), message=str(full[-1]))


def _plan(
    world: World,
    goal: Goal,
    profiles: Mapping[str, RobotProfile],
    planner: str,
    robots: Sequence[str] | None,
    timeout_s: float,
    seed: int,
    objective: Objective,
    hint: Sequence[SkillCall],
) -> PlanResult:
    if objective not in OBJECTIVES:
        raise ValueError(f"objective must be one of {OBJECTIVES}, not {objective!r}")
    t0 = time.perf_counter()
    acting = sorted(robots if robots is not None else world.robots)
    if planner == "auto":
        full = min(FLEET_LIMIT_S, timeout_s)
        limit = min(REPLAN_LIMIT_S, full) if hint else full
        kw = {"seed": seed, "time_limit_s": limit, "hint": hint, "objective": objective}
        # a replan's short solve that finds no plan: again with a plan's limit, before the
        # classical planners
        found = fleet_plan(world, goal, profiles, acting, again_s=full, **kw)  # type: ignore[arg-type]
        if found is not None:
            return found
    result = engines.plan(
        world, goal, profiles, planner=planner, robots=robots, timeout_s=timeout_s, seed=seed
    )
    if not result.solved:
        return result
    sched = schedule(world, result.calls)
    return replace(result, schedule=sched, time_s=time.perf_counter() - t0)
