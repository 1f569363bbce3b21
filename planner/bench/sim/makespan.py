"""`skillplan bench makespan`: planned and executed makespan, parallel against sequential, and
a lower bound, on the bundled multi-robot goals and on generated 2- and 3-robot problems.

Lower bound (:func:`lower_bound`): the fleet model's proven lower bound on the makespan
(:mod:`planner.planning.fleet`, OR-Tools CP-SAT: each goal object carried by one robot, one
transport at a time per robot, one robot per station); nan for goals the model does not cover.
``planned`` is the first plan's schedule, ``blind`` the same plan's schedule recomputed (the
two agree since the traffic prediction is gone); ``exec/pl`` is over ``planned``.
"""

from __future__ import annotations

import os
import random
import statistics
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from multiprocessing import get_context
from pathlib import Path

from domain.goals.parse import parse_goal
from domain.world.entities import OnSurface
from domain.world.model import World
from planner.execution.backends import BackendOptions, make_backend
from planner.execution.executor import Executor, RunResult
from planner.execution.session import ROUTES, SKILL_PROFILES, open_session
from planner.planning import costs
from planner.planning.fleet import fleet_plan
from planner.planning.schedule import schedule
from skills.faults import FaultPlan

BUNDLED = (
    ("factory_small", "finished pump on packing table and full rotor box on assembly table"),
    ("factory_small", "bring the screw box to the packing station"),
    (
        "factory_trio",
        "finished pump on packing table and full rotor box on assembly table "
        "and motor housing on warehouse table",
    ),
)


@dataclass(frozen=True)
class Problem:
    name: str
    world: World
    goal: str


@dataclass(frozen=True)
class Row:
    problem: str
    robots: int
    goals: int
    planned_s: float
    bound_s: float
    parallel_s: float
    sequential_s: float  # the parallel run's plan, one step at a time
    own_s: float  # one step at a time, on a plan of least sum of durations
    ok: bool
    contacts: int  # robot-robot contacts, parallel and sequential runs together
    blind_s: float = float("nan")  # planned, without the traffic predicted (the bound's model)
    failed: tuple[str, ...] = ()  # "run: message" of each run that did not reach the goal

    @property
    def ratio(self) -> float:
        return self.parallel_s / self.sequential_s if self.sequential_s else float("nan")

    @property
    def own_ratio(self) -> float:
        return self.parallel_s / self.own_s if self.own_s else float("nan")


LAYOUTS = {2: "factory_small", 3: "factory_trio"}
"""Generated problems use these layouts (every object within the robots' reach where it rests,
which the planning families do not promise) with random goals."""


def problems(generated: int, seed: int, bundled: bool = True) -> Iterator[Problem]:
    for scenario, goal in BUNDLED if bundled else ():
        yield Problem(f"{scenario}: {goal}", open_session(scenario).world, goal)
    for k in range(generated):
        robots = 2 + k % 2
        world = open_session(LAYOUTS[robots]).world
        goals = 2 + (k // 2) % 2
        yield Problem(f"gen-{robots}r-{seed + k}", world, random_goal(world, goals, seed + k))


def random_goal(world: World, goals: int, seed: int) -> str:
    """``goals`` clauses "OBJECT on TABLE", each object to another station's table, at most two
    onto one table (room for the placement sampler)."""
    rng = random.Random(seed)
    tables = sorted(s.id for s in world.surfaces.values() if s.station is not None)
    objs = rng.sample(sorted(world.objects), goals)
    used: dict[str, int] = {}
    clauses = []
    for obj in objs:
        loc = world.object(obj).location
        here = loc.surface if isinstance(loc, OnSurface) else None
        options = [t for t in tables if t != here and used.get(t, 0) < 2]
        target = rng.choice(options)
        used[target] = used.get(target, 0) + 1
        clauses.append(f"{obj} on {target}")
    return " and ".join(clauses)


def lower_bound(world: World, goal_text: str) -> float:
    """The fleet model's proven lower bound on the makespan [s] (nan when it does not cover the
    goal)."""
    goal = parse_goal(goal_text, world)
    with costs.using(ROUTES):
        found = fleet_plan(world, goal, SKILL_PROFILES, sorted(world.robots))
    return found.bound_s if found is not None and found.bound_s is not None else float("nan")


def execute(
    world: World,
    goal_text: str,
    backend: str,
    concurrency: str,
    seed: int,
    objective: str | None = None,
) -> RunResult:
    goal = parse_goal(goal_text, world)
    be = make_backend(backend, world.copy(), SKILL_PROFILES, BackendOptions(FaultPlan(), seed))
    try:
        ex = Executor(
            world.copy(),
            be,
            SKILL_PROFILES,
            concurrency=concurrency,  # type: ignore[arg-type]
            objective=objective,  # type: ignore[arg-type]
            seed=seed,
        )
        return ex.run(goal)
    finally:
        be.close()


def _fresh(
    world: World,
    goal_text: str,
    backend: str,
    concurrency: str,
    seed: int,
    objective: str | None = None,
) -> RunResult:
    """:func:`execute` in a new process of its own: MuJoCo and OMPL (whose random generator
    takes its seed once per process) start from the seed as in a ``skillplan run``, and string
    hashing (the planners' set orders) from the seed too."""
    ctx = get_context("spawn")
    before = os.environ.get("PYTHONHASHSEED")
    os.environ["PYTHONHASHSEED"] = str(seed)  # the same plan in the parallel and sequential run
    try:
        with ProcessPoolExecutor(max_workers=1, mp_context=ctx, max_tasks_per_child=1) as pool:
            job = pool.submit(execute, world, goal_text, backend, concurrency, seed, objective)
            return job.result()
    finally:
        if before is None:
            os.environ.pop("PYTHONHASHSEED", None)
        else:
            os.environ["PYTHONHASHSEED"] = before


def measure(p: Problem, backend: str, seed: int) -> tuple[Row, RunResult]:
    """Planned makespan: of the first plan of the parallel run itself (planning can differ from
    process to process: pyperplan iterates over sets of strings, whose order follows the
    process's hash seed)."""
    goal = parse_goal(p.goal, p.world)
    run = execute if backend == "symbolic" else _fresh
    par = run(p.world, p.goal, backend, "parallel", seed)
    seq = run(p.world, p.goal, backend, "sequential", seed, "makespan")  # the same plan
    own = run(p.world, p.goal, backend, "sequential", seed)  # planned for one step at a time
    first = par.plans[0].schedule if par.plans else None
    with costs.using(ROUTES):
        blind = schedule(p.world, par.plans[0].calls).makespan_s if par.plans else float("nan")
    row = Row(
        p.name,
        len(p.world.robots),
        len(goal.clauses),
        first.makespan_s if first is not None else float("nan"),
        lower_bound(p.world, p.goal),
        par.makespan_s,
        seq.makespan_s,
        own.makespan_s,
        par.ok and seq.ok and own.ok,
        par.robot_contacts + seq.robot_contacts + own.robot_contacts,
        blind,
        tuple(
            f"{name}: {r.status.value}: {r.message}"
            for name, r in (("parallel", par), ("sequential", seq), ("seq-own", own))
            if not r.ok
        ),
    )
    return row, par


def run_all(
    items: Sequence[Problem], backend: str, seed: int, progress: Callable[[int, int, Row], None]
) -> tuple[list[Row], list[RunResult]]:
    rows, runs = [], []
    for k, p in enumerate(items, 1):
        row, par = measure(p, backend, seed)
        rows.append(row)
        runs.append(par)
        progress(k, len(items), row)
    return rows, runs


def timeline(run: RunResult) -> list[dict[str, object]]:
    """A parallel run's steps: robot, call, outcome, simulated start and end [s]."""
    return [
        {
            "robot": s.result.call.binding.get("robot"),
            "call": str(s.result.call),
            "outcome": s.result.outcome.value,
            "start_s": s.start_s,
            "end_s": s.end_s,
        }
        for s in run.steps
    ]


def format_table(rows: Sequence[Row]) -> str:
    head = (
        f"{'problem':<44} {'rob':>3} {'goals':>5} {'planned':>8} {'blind':>6} {'bound':>7} "
        f"{'pl/bd':>6} "
        f"{'parallel':>9} {'sequent.':>9} {'par/seq':>8} {'seq-own':>8} {'par/own':>8} "
        f"{'bd/own':>7} {'exec/pl':>8} {'ok':>3} {'contacts':>8}"
    )
    lines = [head]
    for r in rows:
        lines.append(
            f"{r.problem[:44]:<44} {r.robots:>3} {r.goals:>5} {r.planned_s:>8.1f} "
            f"{r.blind_s:>6.1f} {r.bound_s:>7.1f} "
            f"{r.planned_s / r.bound_s:>6.2f} {r.parallel_s:>9.1f} {r.sequential_s:>9.1f} "
            f"{r.ratio:>8.2f} {r.own_s:>8.1f} {r.own_ratio:>8.2f} {r.bound_s / r.own_s:>7.2f} "
            f"{r.parallel_s / r.planned_s:>8.2f} {'yes' if r.ok else 'NO':>3} "
            f"{r.contacts:>8}"
        )
    lines += [f"not ok: {r.problem}: {why}" for r in rows for why in r.failed]
    gen = [r for r in rows if r.problem.startswith("gen-")]
    if gen:
        fast = sum(r.ratio <= 0.7 for r in gen)
        own = sum(r.own_ratio <= 0.7 for r in gen)
        cannot = sum(r.bound_s > 0.7 * r.own_s for r in gen)
        near = sum(r.planned_s <= 1.2 * r.bound_s for r in gen)
        blind = sum(r.blind_s <= 1.2 * r.bound_s for r in gen)
        lines += [
            "",
            f"generated: parallel <= 0.7x sequential (the same plan) on {fast}/{len(gen)}; "
            f"planned <= 1.2x bound on {near}/{len(gen)} (blind to traffic: {blind}); "
            f"median par/seq {statistics.median(r.ratio for r in gen):.2f}",
            f"against the sequential run's own plan: parallel <= 0.7x on {own}/{len(gen)}, "
            f"median {statistics.median(r.own_ratio for r in gen):.2f}; on {cannot} the bound "
            "is above 0.7x it already (no parallel plan can be)",
        ]
    return "\n".join(lines)


def gantt(run: RunResult, path: Path, title: str) -> Path:
    """A Gantt chart (PNG) of a run's steps per robot over simulated time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    steps = [s for s in run.steps if s.start_s is not None and s.end_s is not None]
    robots = sorted({str(s.result.call.binding["robot"]) for s in steps})
    colours = {"drive_to_station": "tab:blue", "pick": "tab:green", "place": "tab:orange"}
    fig, ax = plt.subplots(figsize=(10, 1.0 + 0.7 * len(robots)))
    for s in steps:
        y = robots.index(str(s.result.call.binding["robot"]))
        start, end = float(s.start_s), float(s.end_s)  # type: ignore[arg-type]
        colour = colours.get(s.result.call.skill, "tab:gray") if s.result.ok else "tab:red"
        ax.barh(y, end - start, left=start, color=colour, edgecolor="black", height=0.6)
        label = s.result.call.skill.replace("drive_to_station", "drive")
        ax.text(start + 0.3, y, label, va="center", fontsize=7)
    ax.set_yticks(range(len(robots)), robots)
    ax.set_xlabel("simulated time [s]")
    ax.set_title(f"{title}: makespan {run.makespan_s:.1f} s")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
