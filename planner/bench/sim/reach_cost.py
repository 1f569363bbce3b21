"""The cost of the geometric check before planning (planner.execution.feasibility), per call:
reach shell only, and reach shell + IK on the sim backend, over every pick and place of every
robot of a scenario (each call a cache miss)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ReachCost:
    scenario: str
    calls: int  # checks per pass (robots x (objects + tables))
    shell_ms: float  # per call, reach shell only
    ik_ms: float  # per call, reach shell + IK


def reach_check_cost(scenario: str = "factory_small", passes: int = 3) -> ReachCost:
    from planner.execution.backends import BackendOptions, make_backend
    from planner.execution.feasibility import Feasibility
    from planner.execution.session import SKILL_PROFILES, open_session
    from skills.faults import FaultPlan

    world = open_session(scenario).world
    backend = make_backend("sim", world.copy(), SKILL_PROFILES, BackendOptions(FaultPlan(), 0))
    robots = sorted(world.robots)
    per: list[float] = []
    calls = 0
    for ik in (None, getattr(backend, "reach_ik", None)):
        seconds = 0.0
        for _ in range(passes):
            check = Feasibility(SKILL_PROFILES, ik)  # a fresh cache: every call is computed
            check.apply(world.copy(), robots)
            seconds, calls = seconds + check.seconds, check.calls
        per.append(seconds / max(1, calls * passes) * 1e3)
    backend.close()
    return ReachCost(scenario, calls, per[0], per[1])


def format_cost(cost: ReachCost) -> str:
    return (
        f"reach check before planning ({cost.scenario}, {cost.calls} picks and places): "
        f"{cost.shell_ms:.3f} ms per call (reach shell), {cost.ik_ms:.2f} ms per call "
        "(reach shell + IK)"
    )
