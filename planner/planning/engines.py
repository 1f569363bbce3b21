"""Goal -> plan, bound to skill calls.

Planners: ``auto`` (the default: the task grounded straight from the world model and searched in
process when small, by the Fast Downward search binary on a SAS+ task otherwise; see
planner/planning/direct.py), and the unified-planning engines ``pyperplan``, ``fast-downward``
and ``fast-downward-opt`` (through the PDDL export, domain/pddl.py), and ``temporal`` (the PDDL 2.1
export with the skills' durations, solved by TAMER: planner/planning/temporal.py). Every
planner's plan has its redundant steps eliminated, is checked by unified-planning's plan
validator (planner/planning/check.py; a plan that fails it is an error, not a plan) and is then
bound (place spots from the placement sampler).
"""

from __future__ import annotations

import logging
import random
import time
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from enum import Enum

from domain.goals.check import joint_choice
from domain.goals.goal import AnyOf, Goal
from domain.pddl.export import Export, PlannedAction, build_problem, read_up_plan
from domain.pddl.plans import chosen_options, eliminate_redundant
from domain.predicates import Atom
from domain.world.model import World
from planner.errors import PlannerError
from planner.planning import costs, direct, temporal
from planner.planning.children import end_child
from planner.planning.costs import COSTED_ENGINES, add_costs
from planner.planning.grounding import GroundTask, ground
from planner.planning.oneshot import oneshot_planner, result_status
from planner.planning.prune import drop_idle_moves
from planner.planning.reachability import refusal
from planner.planning.schedule import Schedule
from skills.context import SkillContext
from skills.effects import apply_effects
from skills.library import get_skill, planning_schemas
from skills.profile import RobotProfile
from skills.results import SkillCall
from skills.symbolic import SymbolicBackend

log = logging.getLogger(__name__)

ENGINES = {
    "pyperplan": "pyperplan",
    "fast-downward": "fast-downward",
    "fast-downward-opt": "fast-downward-opt",
    "temporal": temporal.ENGINE,
}
PLANNERS = (*ENGINES, "auto")
ENGINE_PARAMS: dict[str, dict[str, str]] = {"pyperplan": {"search": "gbf", "heuristic": "hff"}}
"""Engine options: pyperplan's greedy best-first search with h_FF (the engine's default, weighted
A* with h_add, is about twice as slow on these domains; `skillplan bench run` shows it)."""


class PlanStatus(Enum):
    SOLVED = "solved"
    UNSOLVABLE = "unsolvable"
    TIMEOUT = "timeout"
    ERROR = "error"


@dataclass(frozen=True)
class PlanResult:
    status: PlanStatus
    goal: Goal
    planner: str
    calls: tuple[SkillCall, ...] = ()
    chosen: tuple[Atom, ...] = ()  # the options an existential goal was reached by
    time_s: float = 0.0
    timings: Mapping[str, float] = field(default_factory=dict)
    message: str = ""
    schedule: Schedule | None = None  # partial order and estimated times (planning.makespan)
    bound_s: float | None = None  # the fleet model's proven lower bound on the makespan [s]
    gap: float | None = None  # (makespan - bound) / makespan of the model's solution

    @property
    def solved(self) -> bool:
        return self.status is PlanStatus.SOLVED

    def to_json(self) -> dict[str, object]:
        timed = self.schedule.steps if self.schedule else ()
        steps = [c.to_json() for c in self.calls]
        return {
            "cost_s": round(self.schedule.cost_s, 3) if self.schedule else None,
            "makespan_s": round(self.schedule.makespan_s, 3) if self.schedule else None,
            "bound_s": None if self.bound_s is None else round(self.bound_s, 3),
            "gap": None if self.gap is None else round(self.gap, 4),
            "status": self.status.value,
            "planner": self.planner,
            "time_s": round(self.time_s, 6),
            "goal": self.goal.literals,
            "chosen": [str(a) for a in self.chosen],
            "plan": [{**c, **t.to_json()} for c, t in zip(steps, timed, strict=True)] or steps,
            "message": self.message,
        }


def ground_size(export: Export) -> int:
    """Candidate ground actions (product of parameter domains), a cheap size measure."""
    counts: dict[str, int] = {}
    for obj in export.problem.all_objects:
        counts[obj.type.name] = counts.get(obj.type.name, 0) + 1
    total = 0
    for schema in export.schemas.values():
        n = 1
        for p in schema.entity_params:
            n *= counts.get(p.type, 0)
        total += n
    return total


def choose_engine(planner: str) -> str:
    """The unified-planning engine of a planner name (``auto`` has its own route)."""
    if planner not in ENGINES:
        raise PlannerError(f"unknown planner {planner!r}; choose one of {', '.join(PLANNERS)}")
    return ENGINES[planner]


def plan(
    world: World,
    goal: Goal,
    profiles: Mapping[str, RobotProfile],
    *,
    planner: str = "auto",
    robots: Sequence[str] | None = None,
    timeout_s: float = 60.0,
    seed: int = 0,
) -> PlanResult:
    """Plan for ``goal`` from ``world`` with the acting ``robots`` (all when None)."""
    if planner not in PLANNERS:
        raise PlannerError(f"unknown planner {planner!r}; choose one of {', '.join(PLANNERS)}")
    t0 = time.perf_counter()
    if joint_choice(goal.clauses, world) is None:
        spent = time.perf_counter() - t0
        return PlanResult(PlanStatus.UNSOLVABLE, goal, planner, time_s=spent, message=_no_joint_choice(goal))  # fmt: skip
    task = ground(world, goal, planning_schemas(), robots)
    refused = refusal(world, goal, task)  # the relaxed check: milliseconds, before any search
    if refused is not None:
        spent = time.perf_counter() - t0
        return PlanResult(PlanStatus.UNSOLVABLE, goal, planner, time_s=spent, message=str(refused))  # fmt: skip
    if planner == "auto":
        t1 = time.perf_counter()
        status, message, actions, engine = _solve_direct(task, timeout_s)
        init, acting = task.world_facts, _acting(world, robots)
    else:
        export = build_problem(world, goal, planning_schemas(), robots)
        t1 = time.perf_counter()
        engine = choose_engine(planner)
        if engine in COSTED_ENGINES:
            add_costs(export, world)
        if engine == temporal.ENGINE:
            status, message, actions = _solve_temporal(export, world, timeout_s)
        else:
            status, message, actions, _ = solve_export(export, engine, timeout_s)
        init, acting = export.init, export.robots
    if status is PlanStatus.UNSOLVABLE:
        message += f" (robots that may act: {', '.join(acting) or 'none'})"
    t2 = time.perf_counter()
    calls: tuple[SkillCall, ...] = ()
    chosen: list[Atom] = []
    t3 = t2
    if status is PlanStatus.SOLVED:
        actions = eliminate_redundant(init, actions, goal)
        actions = drop_idle_moves(init, actions, goal)
        chosen = chosen_options(init, actions, goal)
        # imported here, not at the top: unified-planning's engines (0.8 s once per process)
        # load when a plan is checked, not for the commands that plan nothing
        from planner.planning.check import fault

        why = fault(world, goal, acting, actions, chosen=chosen)
        t3 = time.perf_counter()
        if why is None:
            calls = bind_plan(world, actions, profiles, seed)
        else:
            status, chosen = PlanStatus.ERROR, []
            message = f"the planner's plan failed unified-planning's plan validator: {why}"
    t4 = time.perf_counter()
    timings = {"build_s": t1 - t0, "solve_s": t2 - t1, "check_s": t3 - t2, "bind_s": t4 - t3}
    name = f"auto:{engine}" if planner == "auto" else planner
    return PlanResult(status, goal, name, calls, tuple(chosen), t4 - t0, timings, message)


def _acting(world: World, robots: Sequence[str] | None) -> tuple[str, ...]:
    return tuple(sorted(robots if robots is not None else world.robots))


_DIRECT_STATUS = {
    "solved": PlanStatus.SOLVED,
    "unsolvable": PlanStatus.UNSOLVABLE,
    "timeout": PlanStatus.TIMEOUT,
    "error": PlanStatus.ERROR,
}


def _solve_direct(
    task: GroundTask, timeout_s: float
) -> tuple[PlanStatus, str, list[PlannedAction], str]:
    out = direct.solve(task, timeout_s)
    status = _DIRECT_STATUS[out.status]
    message = out.message
    if status is PlanStatus.UNSOLVABLE:
        message = "no sequence of skills reaches the goal from this world"
    return status, message, list(out.actions), out.engine


def _no_joint_choice(goal: Goal) -> str:
    said = [c.phrase or str(c) for c in goal.clauses if isinstance(c, AnyOf)]
    return (
        "no choice of objects makes every clause true at once in the end ("
        + "; ".join(repr(p) for p in said)
        + "): an object is in one place, a platform holds one object, a station one robot;"
        " add objects or drop a clause"
    )


def solve_export(
    export: Export, engine: str, timeout_s: float
) -> tuple[PlanStatus, str, list[PlannedAction], list[Atom]]:
    """Solve the PDDL export with the unified-planning engine named (``pyperplan``,
    ``fast-downward``, ``fast-downward-opt``) in at most ``timeout_s``: (status, message, the
    plan's actions, the chosen options). The engine alone: no relaxed check before it."""
    kinds = result_status()
    try:
        with (
            warnings.catch_warnings(),
            oneshot_planner(engine, ENGINE_PARAMS.get(engine)) as solver,
        ):
            warnings.simplefilter("ignore", UserWarning)  # "Pyperplan does not support timeout"
            try:
                result = solver.solve(export.problem, timeout=timeout_s)
            finally:  # interrupted (SIGINT, SIGTERM): the planner's process group ends with us
                end_child(solver)
    except Exception as e:  # an engine crash is an outcome, not a traceback
        log.exception("planner %s failed", engine)
        return PlanStatus.ERROR, f"{engine} failed: {e}", [], []
    if result.status in (kinds.SOLVED_SATISFICING, kinds.SOLVED_OPTIMALLY):
        actions, chosen = read_up_plan(export, result.plan)
        return PlanStatus.SOLVED, "", actions, chosen
    if result.status in (kinds.UNSOLVABLE_PROVEN, kinds.UNSOLVABLE_INCOMPLETELY):
        return (
            PlanStatus.UNSOLVABLE,
            "no sequence of skills reaches the goal from this world",
            [],
            [],
        )
    if result.status is kinds.TIMEOUT:
        return PlanStatus.TIMEOUT, f"{engine} found no plan within {timeout_s:g} s", [], []
    return PlanStatus.ERROR, f"{engine} ended with {result.status.name}", [], []


def _solve_temporal(
    export: Export, world: World, timeout_s: float
) -> tuple[PlanStatus, str, list[PlannedAction]]:
    """The temporal engine's plan (its own makespan in the message)."""
    problem = temporal.build(export, costs.of(world))
    out = temporal.run(problem, timeout_s)
    if out.status in temporal.SOLVED:
        actions, _ = temporal.read(problem, out)
        own = f"{temporal.ENGINE}'s own schedule: makespan {out.makespan_s:.2f} s"
        return PlanStatus.SOLVED, own, actions
    if out.status in temporal.UNSOLVABLE:
        return PlanStatus.UNSOLVABLE, "no sequence of skills reaches the goal from this world", []
    if out.status == "TIMEOUT":
        return PlanStatus.TIMEOUT, f"{temporal.ENGINE} found no plan within {timeout_s:g} s", []
    return PlanStatus.ERROR, f"{temporal.ENGINE} ended with {out.status} {out.detail}", []


def bind_plan(
    world: World,
    actions: Sequence[PlannedAction],
    profiles: Mapping[str, RobotProfile],
    seed: int = 0,
) -> tuple[SkillCall, ...]:
    """Skill calls with every argument bound: place spots from the placement sampler, on a copy
    of the world progressed by each call's declared effects."""
    progressed = world.copy()
    by_model = {r.id: profiles[r.model] for r in world.robots.values()}
    backend = SymbolicBackend(progressed, profiles)
    calls = []
    for action in actions:
        robot = action.binding["robot"]
        ctx = SkillContext(progressed, robot, by_model[robot], backend, random.Random(seed))
        call = bind_action(ctx, action)
        apply_effects(progressed, action.schema, call, profiles)
        calls.append(call)
    return tuple(calls)


def bind_action(ctx: SkillContext, action: PlannedAction) -> SkillCall:
    """The skill call of one planned action: entity arguments from the plan, numbers (x, y)
    from the placement sampler."""
    schema = action.schema
    args: dict[str, object] = {}
    numbers = [p.name for p in schema.params if p.type == "number"]
    if numbers:
        spot = get_skill(schema.skill).bind(ctx, surface=action.binding["surface"]).binding
        args.update({n: spot[n] for n in numbers})
    ordered = {p.name: action.binding.get(p.name, args.get(p.name)) for p in schema.params}
    return SkillCall.make(schema.skill, schema.name, ordered)
