"""`skillplan bench fleet`: the fleet model against the classical driver on warehouse floors.

Floors come from :func:`scenarios.generators.logistics`: a grid of stations with a table each,
Little Helpers and PR2s alternating (starting off every station), "box on table" goals. Per
floor: the ``auto`` planner (the CP-SAT fleet model, :mod:`planner.planning.fleet`) with its
makespan, proven bound and gap, how many robots do work, and its planning time; the Fast
Downward driver (``fast-downward`` then the schedule) and the temporal engine (planner
``temporal`` when it is registered) on the same problem, timed in the same process.
"""

from __future__ import annotations

import csv
import json
import math
import time
from collections.abc import Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass
from pathlib import Path

from domain.goals.parse import parse_goal
from planner.execution.session import MODELS, ROUTES, SKILL_PROFILES
from planner.planning import PLANNERS, PlanResult, plan
from scenarios.generators import logistics

MODELS_CYCLE = ("little_helper", "pr2")
TEMPORAL = "temporal"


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
    planner: str
    fd_makespan_s: float
    fd_s: float
    temporal_makespan_s: float  # nan: not registered / no plan
    temporal_s: float

    @property
    def ratio(self) -> float:
        return self.makespan_s / self.bound_s if self.bound_s else math.nan


def floors(robots: Sequence[int], goals: Sequence[int], seeds: int) -> Iterator[Floor]:
    for r in robots:
        for g in goals:
            for s in range(seeds):
                yield Floor(r, g, s)


def _world(f: Floor):  # type: ignore[no-untyped-def]
    models = [MODELS_CYCLE[i % 2] for i in range(f.robots)]
    gen = logistics(max(6, f.goals), f.goals + 2, f.goals, MODELS, models, seed=f.seed)
    return gen.world, parse_goal(gen.goal, gen.world)


def _timed(world, goal, planner: str, timeout_s: float) -> tuple[PlanResult, float]:  # type: ignore[no-untyped-def]
    t0 = time.perf_counter()
    res = plan(world, goal, SKILL_PROFILES, routes=ROUTES, planner=planner, timeout_s=timeout_s)
    return res, time.perf_counter() - t0


def _span(res: PlanResult) -> float:
    return res.schedule.makespan_s if res.solved and res.schedule else math.nan


def measure(f: Floor, timeout_s: float = 60.0) -> FleetRow:
    """One floor: the fleet model, the FD driver and (if registered) the temporal engine."""
    world, goal = _world(f)
    res, took = _timed(world, goal, "auto", timeout_s)
    fd, fd_s = _timed(world, goal, "fast-downward", timeout_s)
    tm, tm_s = (math.nan, math.nan)
    if TEMPORAL in PLANNERS:
        tres, tm_s = _timed(world, goal, TEMPORAL, timeout_s)
        tm = _span(tres)
    used = len({c.binding["robot"] for c in res.calls})
    bound = res.bound_s if res.bound_s is not None else math.nan
    gap = res.gap if res.gap is not None else math.nan
    return FleetRow(
        f.robots, f.goals, f.seed, used, _span(res), bound, gap, took, res.planner,
        _span(fd), fd_s, tm, tm_s,
    )  # fmt: skip


def run_all(items: Sequence[Floor], jobs: int = 1, timeout_s: float = 60.0) -> list[FleetRow]:
    if jobs <= 1:
        return [measure(f, timeout_s) for f in items]
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        return list(pool.map(measure, items, [timeout_s] * len(items)))


def _num(x: float, fmt: str = ".1f") -> str:
    return "n/a" if math.isnan(x) else format(x, fmt)


def format_table(rows: Sequence[FleetRow]) -> str:
    head = (
        f"{'rob':>3} {'goals':>5} {'seed':>4} {'used':>4} {'makespan':>8} {'bound':>6} "
        f"{'ms/bd':>6} {'gap':>5} {'plan s':>7} {'FD ms':>7} {'FD s':>6} {'pl/FD':>6} "
        f"{'temp ms':>7} {'temp s':>6}"
    )
    lines = [head]
    for r in rows:
        vs_fd = r.plan_s / r.fd_s if r.fd_s else math.nan
        lines.append(
            f"{r.robots:>3} {r.goals:>5} {r.seed:>4} {r.used:>4} {_num(r.makespan_s):>8} "
            f"{_num(r.bound_s):>6} {_num(r.ratio, '.2f'):>6} {_num(r.gap, '.2f'):>5} "
            f"{r.plan_s:>7.2f} {_num(r.fd_makespan_s):>7} {_num(r.fd_s, '.2f'):>6} "
            f"{_num(vs_fd, '.2f'):>6} {_num(r.temporal_makespan_s):>7} "
            f"{_num(r.temporal_s, '.2f'):>6}"
        )
    lines += ["", *summary(rows)]
    return "\n".join(lines)


def summary(rows: Sequence[FleetRow]) -> list[str]:
    """The issue's targets over the rows: robots doing work, makespan against bound, time."""
    if not rows:
        return []
    busy = sum(r.used >= 0.8 * min(r.robots, r.goals) for r in rows)
    near = sum(r.ratio <= 1.25 for r in rows)
    fast = sum(r.plan_s <= 5.0 for r in rows)
    quicker = sum(r.plan_s <= r.fd_s for r in rows)
    n = len(rows)
    return [
        f">= 80% of min(robots, goals) robots working: {busy}/{n}; makespan <= 1.25x bound: "
        f"{near}/{n}; planning <= 5 s: {fast}/{n}; no slower than FD: {quicker}/{n}"
    ]


def write(rows: Sequence[FleetRow], out: Path) -> list[Path]:
    """results.csv, results.json and fleet.png (makespan and planning time against fleet size)."""
    out.mkdir(parents=True, exist_ok=True)
    data = [asdict(r) for r in rows]
    with (out / "results.csv").open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(data[0]) if data else ["robots"])
        w.writeheader()
        w.writerows(data)
    (out / "results.json").write_text(json.dumps(data, indent=1, default=str))
    return [out / "results.csv", out / "results.json", plot(rows, out / "fleet.png")]


def plot(rows: Sequence[FleetRow], path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for goals in sorted({r.goals for r in rows}):
        mine = [r for r in rows if r.goals == goals]
        xs = sorted({r.robots for r in mine})

        def mean(f, rs=mine, xs=xs):  # type: ignore[no-untyped-def]
            out = []
            for x in xs:
                at = [f(r) for r in rs if r.robots == x]
                out.append(sum(at) / len(at))
            return out

        a.plot(xs, mean(lambda r: r.makespan_s), "o-", label=f"model, {goals} goals")
        a.plot(xs, mean(lambda r: r.fd_makespan_s), "x--", label=f"FD driver, {goals} goals")
        b.plot(xs, mean(lambda r: r.plan_s), "o-", label=f"model, {goals} goals")
        b.plot(xs, mean(lambda r: r.fd_s), "x--", label=f"FD driver, {goals} goals")
    a.set(xlabel="robots", ylabel="planned makespan [s]")
    b.set(xlabel="robots", ylabel="planning time [s]")
    a.legend(fontsize=7)
    b.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
