"""`skillplan bench makespan`: planned and executed makespan, parallel against sequential, and
a lower bound, on the bundled multi-robot goals and on generated 2- and 3-robot problems.

Lower bound (:func:`lower_bound`), with the estimated durations and without hand-overs of an
object between robots: every goal "object on table" needs some robot to drive to the object,
pick it, carry it and place it, so the makespan is at least the largest, over goals, of the
fastest robot's time for that goal from where it starts; and all the robots together do at
least the sum, over goals, of the cheapest pick + carry + place, so the makespan is at least
that sum over the number of robots. The bound is the larger of the two.
"""

from __future__ import annotations

import random
import statistics
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

from domain.entities import OnSurface
from domain.goal_parse import parse_goal
from domain.predicates import OFF_STATION
from domain.world import World
from planner.execution.backends import BackendOptions, make_backend
from planner.execution.executor import Executor, RunResult
from planner.execution.session import SKILL_PROFILES, open_session
from planner.planning import plan
from planner.planning.costs import duration_s
from planner.planning.makespan import tasks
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
    sequential_s: float
    ok: bool
    contacts: int

    @property
    def ratio(self) -> float:
        return self.parallel_s / self.sequential_s if self.sequential_s else float("nan")


LAYOUTS = {2: "factory_small", 3: "factory_trio"}
"""Generated problems use these layouts (every object within the robots' reach where it rests,
which the planning families do not promise) with random goals."""


def problems(generated: int, seed: int) -> Iterator[Problem]:
    for scenario, goal in BUNDLED:
        yield Problem(f"{scenario}: {goal}", open_session(scenario).world, goal)
    for k in range(generated):
        robots = 2 + k % 2
        world = open_session(LAYOUTS[robots]).world
        yield Problem(f"gen-{robots}r-{seed + k}", world, random_goal(world, 2 + k % 2, seed + k))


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
    """The makespan lower bound of the module docstring [s]."""
    goal = parse_goal(goal_text, world)
    robots = sorted(world.robots)
    per_goal, work = [], 0.0
    for _obj, a, b in tasks(world, goal):
        best, cheapest = float("inf"), float("inf")
        for r in robots:
            here = world.robot(r).station or OFF_STATION
            handle = duration_s(world, "pick", {"robot": r}) + duration_s(
                world, "place", {"robot": r}
            )
            if not world.robot(r).capabilities.may_drive_holding:
                handle *= 2  # onto its platform and off again
            carry = duration_s(world, "drive_to_station", {"robot": r, "origin": a, "station": b})
            go = duration_s(world, "drive_to_station", {"robot": r, "origin": here, "station": a})
            best, cheapest = min(best, go + handle + carry), min(cheapest, handle + carry)
        per_goal.append(best)
        work += cheapest
    return max(max(per_goal, default=0.0), work / max(1, len(robots)))


def execute(world: World, goal_text: str, backend: str, concurrency: str, seed: int) -> RunResult:
    goal = parse_goal(goal_text, world)
    be = make_backend(backend, world.copy(), SKILL_PROFILES, BackendOptions(FaultPlan(), seed))
    try:
        ex = Executor(world.copy(), be, SKILL_PROFILES, concurrency=concurrency, seed=seed)  # type: ignore[arg-type]
        return ex.run(goal)
    finally:
        be.close()


def measure(p: Problem, backend: str, seed: int) -> tuple[Row, RunResult]:
    goal = parse_goal(p.goal, p.world)
    planned = plan(p.world, goal, SKILL_PROFILES)
    par = execute(p.world, p.goal, backend, "parallel", seed)
    seq = execute(p.world, p.goal, backend, "sequential", seed)
    row = Row(
        p.name,
        len(p.world.robots),
        len(goal.clauses),
        planned.schedule.makespan_s if planned.schedule else float("nan"),
        lower_bound(p.world, p.goal),
        par.makespan_s,
        seq.makespan_s,
        par.ok and seq.ok,
        par.robot_contacts,
    )
    return row, par


def run_all(
    items: Sequence[Problem], backend: str, seed: int, progress: Callable[[int, int, Row], None]
) -> tuple[list[Row], RunResult | None]:
    rows, first = [], None
    for k, p in enumerate(items, 1):
        row, par = measure(p, backend, seed)
        first = first or par
        rows.append(row)
        progress(k, len(items), row)
    return rows, first


def format_table(rows: Sequence[Row]) -> str:
    head = (
        f"{'problem':<44} {'rob':>3} {'goals':>5} {'planned':>8} {'bound':>7} {'pl/bd':>6} "
        f"{'parallel':>9} {'sequent.':>9} {'par/seq':>8} {'exec/pl':>8} {'ok':>3} {'contacts':>8}"
    )
    lines = [head]
    for r in rows:
        lines.append(
            f"{r.problem[:44]:<44} {r.robots:>3} {r.goals:>5} {r.planned_s:>8.1f} {r.bound_s:>7.1f} "
            f"{r.planned_s / r.bound_s:>6.2f} {r.parallel_s:>9.1f} {r.sequential_s:>9.1f} "
            f"{r.ratio:>8.2f} {r.parallel_s / r.planned_s:>8.2f} {'yes' if r.ok else 'NO':>3} "
            f"{r.contacts:>8}"
        )
    gen = [r for r in rows if r.problem.startswith("gen-")]
    if gen:
        fast = sum(r.ratio <= 0.7 for r in gen)
        near = sum(r.planned_s <= 1.2 * r.bound_s for r in gen)
        lines += [
            "",
            f"generated: parallel <= 0.7x sequential on {fast}/{len(gen)}; "
            f"planned <= 1.2x bound on {near}/{len(gen)}; "
            f"median par/seq {statistics.median(r.ratio for r in gen):.2f}",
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
