"""`skillplan bench fleet`: the fleet model against the classical driver on warehouse floors.

Floors come from :func:`scenarios.generators.logistics`: a grid of stations with a table each,
Little Helpers and PR2s alternating (starting off every station), "box on table" goals, one
floor per (robots, goals, seed). Per floor:

- the route estimates of every drive the fleet model may take are computed first (the route
  model's cache, as a session keeps it between plans; ``routes_s``), so that the planning times
  below are the planners', on the same footing;
- once per process, before its first floor, each planner plans a small floor (:data:`WARM_UP`:
  a session's first plan), so that neither planner's time holds the imports and first calls the
  other's share (unified-planning's validator, CP-SAT, the PDDL export: about 2 s on this
  machine, which the planner measured first paid alone);
- the plan check's kept problems (:mod:`planner.planning.check`) are forgotten before each
  planner plans the floor: each planner's check builds the floor's problem and grounds its
  plan's steps, as a session's first plan of a floor does (kept, the planner measured first
  built it for the next one: on 10 robots / 12 goals seed 3 the fleet model's first check took
  0.19 s, the FD driver's after it 0.07 s);
- ``auto`` (the CP-SAT fleet model, :mod:`planner.planning.fleet`): makespan of its schedule,
  the solver's proven bound and gap, the robots that do work, planning time;
- the Fast Downward driver (``fast-downward``, then the schedule) and the temporal engine
  (``temporal``, TAMER on the PDDL 2.1 export) on the same problem: makespan and time;
- with ``replan``: a failure a third of the way into the plan (the step running then that
  started first fails and leaves the world as it was; the other steps started by then finish,
  unless they wait for one that does not),
  and the replan from there warm-started from the remaining plan (``hint``), its time and path,
  and its time again with the new poses' route estimates cached.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass
from pathlib import Path

from domain.goals.goal import Goal
from domain.goals.parse import parse_goal
from domain.world.model import World
from planner.bench.results import write_rows
from planner.execution.session import MODELS, ROUTES, SKILL_PROFILES
from planner.planning import PlanResult, costs, plan
from planner.planning.fleet.build import build
from planner.planning.fleet.durations import Durations
from planner.planning.fleet.tasks import tasks
from planner.planning.schedule import Scheduled
from scenarios.generators import logistics
from skills.effects import apply_effects
from skills.library import get_skill
from skills.results import SkillCall

MODELS_CYCLE = ("little_helper", "pr2")
FD, TEMPORAL = "fast-downward", "temporal"
FAIL_AT = 1 / 3  # the failure's time as a share of the planned makespan
WARM_UP = (2, 2, 0)  # robots, goals, seed: the floor each planner plans first in a process
_warmed: set[str] = set()  # the planners that planned the warm-up floor in this process


@dataclass(frozen=True)
class Floor:
    robots: int
    goals: int
    seed: int


@dataclass(frozen=True)
class FleetRow:
    robots: int
    goals: int
    seed: int
    used: int  # robots with at least one step
    makespan_s: float
    bound_s: float
    gap: float
    plan_s: float  # wall-clock planning time [s]
    solve_s: float  # of it: the start schedule and CP-SAT [s]
    bind_s: float  # of it: binding the steps to skill calls (place and parking poses) [s]
    planner: str
    routes_s: float  # the route estimates, computed once per floor [s]
    fd_makespan_s: float  # nan: no plan
    fd_s: float
    fd_used: int
    temporal_makespan_s: float  # nan: no plan within the timeout (or not run)
    temporal_s: float
    replan_s: float = math.nan  # nan: not measured; the new poses' route estimates included
    replan_planner: str = ""
    replan_makespan_s: float = math.nan
    replan_warm_s: float = math.nan  # the same replan again: route estimates cached [s]
    replan_bind_s: float = math.nan  # of it: binding (place and parking poses) [s]

    @property
    def ratio(self) -> float:
        return self.makespan_s / self.bound_s if self.bound_s else math.nan


@dataclass(frozen=True)
class Settings:
    timeout_s: float = 60.0  # per classical planner call [s]
    temporal_timeout_s: float = 20.0  # 0: the temporal engine is not run
    replan: bool = False


def floors(
    robots: Sequence[int], goals: Sequence[int], seeds: int, first: int = 0
) -> Iterator[Floor]:
    for r in robots:
        for g in goals:
            for s in range(first, first + seeds):
                yield Floor(r, g, s)


def floor_world(f: Floor) -> tuple[World, Goal]:
    """The floor's world and goal: ``max(6, goals)`` stations, ``goals + 2`` boxes."""
    models = [MODELS_CYCLE[i % 2] for i in range(f.robots)]
    gen = logistics(max(6, f.goals), f.goals + 2, f.goals, MODELS, models, seed=f.seed)
    return gen.world, parse_goal(gen.goal, gen.world)


def _timed(
    world: World, goal: Goal, planner: str, timeout_s: float, hint: Sequence[SkillCall] = ()
) -> tuple[PlanResult, float]:
    t0 = time.perf_counter()
    res = plan(
        world, goal, SKILL_PROFILES, routes=ROUTES, planner=planner, timeout_s=timeout_s, hint=hint
    )
    return res, time.perf_counter() - t0


def _first(world: World, goal: Goal, planner: str, timeout_s: float) -> tuple[PlanResult, float]:
    """:func:`_timed` as the planner's first plan of the floor: its check builds the floor's
    problem (the kept ones forgotten, see the module)."""
    # imported here: unified-planning's engines load with the plan check, not with the CLI
    from planner.planning.check import forget

    forget()
    return _timed(world, goal, planner, timeout_s)


def _span(res: PlanResult) -> float:
    return res.schedule.makespan_s if res.solved and res.schedule else math.nan


def _used(res: PlanResult) -> int:
    return len({c.binding["robot"] for c in res.calls})


def _warm(world: World, goal: Goal) -> float:
    """Compute (and cache) the route estimates of the floor's drives [s]."""
    t0 = time.perf_counter()
    with costs.using(ROUTES):
        build(
            world, SKILL_PROFILES, sorted(world.robots), goal, tasks(world, goal), Durations(world)
        )
    return time.perf_counter() - t0


def warm_up(planners: Sequence[str], timeout_s: float) -> None:
    """Each planner of ``planners`` plans the :data:`WARM_UP` floor, once per process."""
    for p in planners:
        if p not in _warmed:
            world, goal = floor_world(Floor(*WARM_UP))
            _timed(world, goal, p, timeout_s)
            _warmed.add(p)


def measure(f: Floor, settings: Settings = Settings()) -> FleetRow:
    """One floor: the fleet model, the FD driver and the temporal engine (see the module)."""
    temporal = (TEMPORAL,) if settings.temporal_timeout_s > 0 else ()
    warm_up(("auto", FD, *temporal), settings.timeout_s)
    world, goal = floor_world(f)
    routes_s = _warm(world, goal)
    res, took = _first(world, goal, "auto", settings.timeout_s)
    fd, fd_s = _first(world, goal, FD, settings.timeout_s)
    tm, tm_s = math.nan, math.nan
    if settings.temporal_timeout_s > 0:
        tres, tm_s = _first(world, goal, TEMPORAL, settings.temporal_timeout_s)
        tm = _span(tres)
    row = FleetRow(
        f.robots, f.goals, f.seed, _used(res), _span(res),
        math.nan if res.bound_s is None else res.bound_s,
        math.nan if res.gap is None else res.gap,
        took, res.timings.get("solve_s", math.nan), res.timings.get("bind_s", math.nan),
        res.planner, routes_s, _span(fd), fd_s, _used(fd), tm, tm_s,
    )  # fmt: skip
    if settings.replan and res.solved:
        again, again_s = replan(world, goal, res, settings.timeout_s)
        warm, warm_s = replan(world, goal, res, settings.timeout_s)
        row = FleetRow(**{**asdict(row), "replan_s": again_s, "replan_planner": again.planner,
                          "replan_makespan_s": _span(again), "replan_warm_s": warm_s,
                          "replan_bind_s": warm.timings.get("bind_s", math.nan)})  # fmt: skip
    return row


def after_failure(world: World, res: PlanResult) -> tuple[World, list[SkillCall]]:
    """The world a third of the way into ``res``'s schedule when the step running then that
    started first fails (leaving the world as it was) and the other steps started by then
    whose predecessors finished finish; and the remaining plan (every step not finished)."""
    assert res.schedule is not None
    steps = res.schedule.steps
    at = FAIL_AT * res.schedule.makespan_s
    running = [s for s in steps if s.start_s <= at < s.end_s]
    failed = min(running, key=lambda s: (s.start_s, s.index)).index if running else None
    done: list[Scheduled] = []
    gone: set[int] = set()
    for s in steps:  # in plan order: a step's predecessors come before it
        # a step finishes if it started and what it waits for finished (a staged drive that
        # started waits near its station for the robot there to leave)
        if s.start_s <= at and s.index != failed and all(i in gone for i in s.after):
            done.append(s)
            gone.add(s.index)
    now = world.copy()
    for s in done:
        apply_effects(now, get_skill(s.call.skill).schema(s.call.schema), s.call, SKILL_PROFILES)
    return now, [s.call for s in steps if s.index not in gone]


def replan(world: World, goal: Goal, res: PlanResult, timeout_s: float) -> tuple[PlanResult, float]:
    """The replan after :func:`after_failure`, warm-started from the remaining plan."""
    now, remaining = after_failure(world, res)
    return _timed(now, goal, "auto", timeout_s, hint=remaining)


def run_all(
    items: Sequence[Floor],
    settings: Settings = Settings(),
    jobs: int = 1,
    progress: Callable[[int, int, FleetRow], None] | None = None,
) -> list[FleetRow]:
    """Every floor measured (``jobs`` at once), rows in the order of ``items``."""
    rows: dict[Floor, FleetRow] = {}

    def done(f: Floor, row: FleetRow) -> None:
        rows[f] = row
        if progress is not None:
            progress(len(rows), len(items), row)

    if jobs <= 1:
        for f in items:
            done(f, measure(f, settings))
    else:
        with ProcessPoolExecutor(max_workers=jobs) as pool:
            futures = {pool.submit(measure, f, settings): f for f in items}
            for fut in as_completed(futures):
                done(futures[fut], fut.result())
    return [rows[f] for f in items]


def _num(x: float, fmt: str = ".1f") -> str:
    return "n/a" if math.isnan(x) else format(x, fmt)


def describe(row: FleetRow) -> str:
    """One floor in a line (progress)."""
    return (
        f"{row.robots} robots, {row.goals} goals, seed {row.seed}: {row.used} robots work, "
        f"makespan {_num(row.makespan_s)} s (bound {_num(row.bound_s)} s) in {row.plan_s:.2f} s; "
        f"FD {_num(row.fd_makespan_s)} s in {row.fd_s:.2f} s"
    )


def format_table(rows: Sequence[FleetRow]) -> str:
    head = (
        f"{'rob':>3} {'goals':>5} {'seed':>4} {'used':>4} {'makespan':>8} {'bound':>6} "
        f"{'ms/bd':>5} {'plan s':>6} {'solve':>5} {'bind':>5} {'FD ms':>6} {'FD s':>5} {'pl/FD':>5} {'FD/ms':>5} "
        f"{'temp ms':>7} {'temp s':>6} {'replan s':>8} {'warm':>5}"
    )
    lines = [head]
    for r in rows:
        lines.append(
            f"{r.robots:>3} {r.goals:>5} {r.seed:>4} {r.used:>4} {_num(r.makespan_s):>8} "
            f"{_num(r.bound_s):>6} {_num(r.ratio, '.2f'):>5} {r.plan_s:>6.2f} "
            f"{_num(r.solve_s, '.2f'):>5} {_num(r.bind_s, '.2f'):>5} "
            f"{_num(r.fd_makespan_s):>6} {_num(r.fd_s, '.2f'):>5} "
            f"{_num(_ratio(r.plan_s, r.fd_s), '.2f'):>5} "
            f"{_num(_ratio(r.fd_makespan_s, r.makespan_s), '.2f'):>5} "
            f"{_num(r.temporal_makespan_s):>7} {_num(r.temporal_s, '.1f'):>6} "
            f"{_num(r.replan_s, '.3f'):>8} {_num(r.replan_warm_s, '.2f'):>5}"
        )
    return "\n".join([*lines, "", *summary(rows)])


def _ratio(a: float, b: float) -> float:
    return a / b if b and not math.isnan(b) else math.nan


def summary(rows: Sequence[FleetRow]) -> list[str]:
    """The issue's targets over the rows: robots doing work, makespan against bound, time."""
    if not rows:
        return []
    n = len(rows)
    busy = sum(r.used >= 0.8 * min(r.robots, r.goals) for r in rows)
    near = sum(r.ratio <= 1.25 for r in rows)
    fast = sum(r.plan_s <= 5.0 for r in rows)
    quicker = sum(r.plan_s <= r.fd_s for r in rows)
    temporal = sum(not math.isnan(r.temporal_makespan_s) for r in rows)
    out = [
        f">= 80% of min(robots, goals) robots working: {busy}/{n}; makespan <= 1.25x bound: "
        f"{near}/{n}; planning <= 5 s: {fast}/{n}; no slower than FD: {quicker}/{n}; "
        f"temporal engine plans: {temporal}/{n}",
        f"means: makespan/bound {_mean([r.ratio for r in rows]):.2f}, FD makespan/model "
        f"{_mean([_ratio(r.fd_makespan_s, r.makespan_s) for r in rows]):.2f}, planning "
        f"{_mean([r.plan_s for r in rows]):.2f} s (FD {_mean([r.fd_s for r in rows]):.2f} s)",
    ]
    again = sorted(r.replan_s for r in rows if not math.isnan(r.replan_s))
    if again:
        warm = [r.replan_warm_s for r in rows if not math.isnan(r.replan_warm_s)]
        fleet = sum(r.replan_planner == rows[0].planner for r in rows if r.replan_planner)
        out.append(
            f"replan after a failure: p50 {_p50(again) * 1000:.0f} ms, max "
            f"{again[-1] * 1000:.0f} ms over {len(again)} (route estimates cached: p50 "
            f"{_p50(warm) * 1000:.0f} ms); by the fleet model {fleet}/{len(again)}"
        )
    return out


def _mean(xs: Sequence[float]) -> float:
    ok = [x for x in xs if not math.isnan(x)]
    return sum(ok) / len(ok) if ok else math.nan


def _p50(xs: Sequence[float]) -> float:
    ys = sorted(xs)
    m = len(ys) // 2
    return ys[m] if len(ys) % 2 else (ys[m - 1] + ys[m]) / 2


def write(rows: Sequence[FleetRow], out: Path, *, png: bool = True) -> list[Path]:
    """results.csv, results.json (:mod:`planner.bench.results`: the floors measured so far are
    written after each one) and, with ``png``, fleet.png (makespan and planning time against
    fleet size)."""
    made = write_rows([asdict(r) for r in rows], out)
    return [*made, plot(rows, out / "fleet.png")] if png else made


def plot(rows: Sequence[FleetRow], path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for goals in sorted({r.goals for r in rows}):
        mine = [r for r in rows if r.goals == goals]
        xs = sorted({r.robots for r in mine})

        def at(field: str, rs: list[FleetRow] = mine, xs: list[int] = xs) -> list[float]:
            return [_mean([getattr(r, field) for r in rs if r.robots == x]) for x in xs]

        a.plot(xs, at("makespan_s"), "o-", label=f"fleet model, {goals} goals")
        a.plot(xs, at("bound_s"), "v:", label=f"its bound, {goals} goals")
        a.plot(xs, at("fd_makespan_s"), "x--", label=f"FD driver, {goals} goals")
        b.plot(xs, at("plan_s"), "o-", label=f"fleet model, {goals} goals")
        b.plot(xs, at("fd_s"), "x--", label=f"FD driver, {goals} goals")
    a.set(xlabel="robots", ylabel="planned makespan [s]", title="makespan (mean over seeds)")
    b.set(xlabel="robots", ylabel="planning time [s]", title="planning time (mean)")
    for ax in (a, b):
        ax.legend(fontsize=7)
        ax.set_xticks(sorted({r.robots for r in rows}))
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
