"""`skillplan bench fleet --backend sim`: generated warehouse floors run in MuJoCo.

One job per (robots, seed), in a process of its own: the floor (:func:`scenarios.warehouse.
warehouse`: two rows of stations along an aisle, Little Helpers and PR2s alternating; a floor
its load-time checks reject is counted as rejected, not run), ``goals`` "part on table" goals
(:func:`scenarios.warehouse.floor_goals`, among the pairs that the geometric check before
planning gives to one robot: reach, sight, IK and a way to drive there), run on the sim backend
by the executor as `skillplan run` does (parallel dispatch, monitoring, replanning). Per floor:
whether every goal was reached, the first plan's makespan and the executed one (simulated time,
first step's start to last step's end), robot-robot contacts (physics ticks with any contact
between two robots' geoms), objects lost or duplicated counted in the physics (the truth, as
:mod:`planner.bench.sim.layouts` counts them), replans and wall time.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass
from multiprocessing import get_context
from pathlib import Path
from typing import Any

from planner.bench.results import write_rows
from planner.bench.sim.figures import Sample

SIZES = (4, 6)  # robots per floor, by default


@dataclass(frozen=True)
class SimFloor:
    robots: int
    goals: int  # asked for (0: one per robot)
    seed: int


@dataclass(frozen=True)
class SimFleetRow:
    robots: int
    goals: int  # drawn
    seed: int
    status: str  # succeeded / unreachable / failed / rejected / crashed
    reached: bool  # every goal, nothing lost or duplicated
    planned_s: float  # the first plan's makespan [s] (nan: no plan)
    executed_s: float  # simulated, first step's start to last step's end [s]
    contacts: int  # physics ticks with robot-robot contact
    lost: int
    duplicated: int
    replans: int
    steps: int
    wall_s: float
    goal: str
    message: str = ""
    figures: tuple[Sample, ...] = ()  # the duration figures measured (planner/bench/sim/figures)

    @property
    def ratio(self) -> float:
        """Executed over planned makespan."""
        return self.executed_s / self.planned_s if self.planned_s > 0 else math.nan


def floors(
    robots: Sequence[int], goals: Sequence[int], seeds: int, first: int = 0
) -> Iterator[SimFloor]:
    for r in robots:
        for g in goals or (0,):
            for s in range(first, first + seeds):
                yield SimFloor(r, g, s)


def run_floor(f: SimFloor, out_dir: str | None = None) -> SimFleetRow:
    """One floor (call it in a fresh process: MuJoCo's and OMPL's state start from the seed);
    a crash is this floor's result, not the bench's end."""
    start = time.perf_counter()
    try:
        return _floor(f, out_dir, start)
    except Exception as e:  # a crash is a result of this benchmark
        msg = f"{type(e).__name__}: {e}"
        return _row(f, 0, "crashed", time.perf_counter() - start, "", msg)


def _row(f: SimFloor, goals: int, status: str, wall: float, goal: str, msg: str) -> SimFleetRow:
    nan = math.nan
    return SimFleetRow(f.robots, goals, f.seed, status, False, nan, nan, 0, 0, 0, 0, 0, wall,
                       goal, msg)  # fmt: skip


def _floor(f: SimFloor, out_dir: str | None, start: float) -> SimFleetRow:
    from domain.goals.parse import parse_goal
    from planner.bench.sim.figures import samples
    from planner.bench.sim.layouts import audit, one_robot_feasible
    from planner.execution.backends import BackendOptions, make_backend
    from planner.execution.executor import Executor
    from planner.execution.session import MODELS, ROUTES, SKILL_PROFILES
    from scenarios.layouts import Rejected, to_toml
    from scenarios.warehouse import floor_goals, warehouse
    from skills.faults import FaultPlan

    try:
        layout = warehouse(f.robots, f.seed, MODELS)
    except Rejected as e:
        return _row(f, 0, "rejected", time.perf_counter() - start, "", str(e))
    world = layout.world.copy()
    opts = BackendOptions(FaultPlan(), f.seed)
    backend = make_backend("sim", world.copy(), SKILL_PROFILES, opts)
    try:
        count = f.goals or f.robots
        texts = floor_goals(layout, count, f.seed, one_robot_feasible(world, backend))
        goal = " and ".join(texts)
        if out_dir is not None:
            name = f"floor-r{f.robots}-s{f.seed}.toml"
            Path(out_dir, name).write_text(to_toml(layout), encoding="utf-8")
        if len(texts) < count:
            why = f"only {len(texts)} of {count} goals pass the geometric check"
            return _row(f, len(texts), "rejected", time.perf_counter() - start, goal, why)
        executor = Executor(world, backend, SKILL_PROFILES, seed=f.seed, concurrency="parallel")
        result = executor.run(parse_goal(goal, world))
        lost, dup = audit(world, backend)
    finally:
        backend.close()
    planned = result.plans[0].schedule if result.plans else None
    if out_dir is not None:
        _write_steps(Path(out_dir, f"floor-r{f.robots}-s{f.seed}.json"), result)
    return SimFleetRow(
        f.robots,
        len(texts),
        f.seed,
        result.status.value,
        result.ok and not (lost or dup),
        planned.makespan_s if planned is not None else math.nan,
        result.makespan_s,
        result.robot_contacts,
        lost,
        dup,
        result.replans,
        len(result.steps),
        time.perf_counter() - start,
        goal,
        result.message if not result.ok else "",
        tuple(samples(layout.world, result, ROUTES, SKILL_PROFILES)),
    )


def _write_steps(path: Path, result: Any) -> None:
    """The run's steps as executed and the first plan's schedule, for reading a floor's run."""
    from planner.bench.sim.makespan import timeline

    first = result.plans[0].schedule if result.plans else None
    planned = [{"call": str(s.call), **s.to_json()} for s in first.steps] if first else []
    executed = timeline(result)
    for row, step in zip(executed, result.steps, strict=True):
        if not step.result.ok:
            row["failure"] = step.result.describe()
    data = {"executed": executed, "planned": planned, "message": result.message}
    path.write_text(json.dumps(data, indent=1), encoding="utf-8")


def run_all(
    items: Sequence[SimFloor],
    jobs: int,
    out_dir: Path | None,
    progress: Callable[[int, int, SimFleetRow], None],
) -> list[SimFleetRow]:
    """Each floor in a new process of its own (MuJoCo and OMPL, whose random generator takes
    its seed once per process, start from the floor's seed as in a ``skillplan run``)."""
    rows: list[SimFleetRow] = []
    where = None if out_dir is None else str(out_dir)
    ctx = get_context("spawn")
    with ProcessPoolExecutor(max(1, jobs), mp_context=ctx, max_tasks_per_child=1) as pool:
        for row in pool.map(run_floor, items, [where] * len(items)):
            rows.append(row)
            progress(len(rows), len(items), row)
    return rows


def describe(r: SimFleetRow) -> str:
    head = f"{r.robots} robots, {r.goals} goals, seed {r.seed}: {r.status}"
    if r.status in ("rejected", "crashed"):
        return f"{head}: {r.message}"
    tail = f"; {r.message}" if r.message else ""
    return (
        f"{head}, planned {r.planned_s:.1f} s, executed {r.executed_s:.1f} s "
        f"({r.ratio:.2f}x), {r.contacts} contacts, {r.lost} lost, {r.replans} replans, "
        f"wall {r.wall_s:.0f} s{tail}"
    )


def format_table(rows: Sequence[SimFleetRow]) -> str:
    head = (
        f"{'robots':>6} {'goals':>5} {'seed':>4} {'reached':>7} {'planned':>8} {'executed':>8} "
        f"{'exec/pl':>7} {'contacts':>8} {'lost':>4} {'dup':>4} {'replans':>7} {'wall [s]':>8}"
    )
    lines = [head]
    for r in rows:
        reached = "yes" if r.reached else "no" if r.status == "succeeded" else r.status[:7]
        lines.append(
            f"{r.robots:>6} {r.goals:>5} {r.seed:>4} {reached:>7} {r.planned_s:>8.1f} "
            f"{r.executed_s:>8.1f} {r.ratio:>7.2f} {r.contacts:>8} {r.lost:>4} "
            f"{r.duplicated:>4} {r.replans:>7} {r.wall_s:>8.0f}"
        )
    run = [r for r in rows if r.status not in ("rejected", "crashed")]
    if run:
        ok = sum(r.reached for r in run)
        close = sum(r.reached and r.ratio <= 1.15 for r in run)
        lines += [
            "",
            f"every goal reached on {ok}/{len(run)} floors; executed within 15% of planned on "
            f"{close}/{len(run)}; robot-robot contacts {sum(r.contacts for r in run)}, "
            f"objects lost {sum(r.lost for r in run)}, duplicated "
            f"{sum(r.duplicated for r in run)}",
        ]
    lines += [f"not reached: seed {r.seed} ({r.robots} robots): {r.message}" for r in rows
              if not r.reached and r.message]  # fmt: skip
    measured = [x for r in rows for x in r.figures]
    if measured:
        from planner.bench.sim.figures import format_figures
        from planner.execution.session import SKILL_PROFILES

        lines += ["", "duration figures as the steps took them:"]
        lines += format_figures(measured, SKILL_PROFILES)
    return "\n".join(lines)


def write(rows: Sequence[SimFleetRow], out: Path) -> list[Path]:
    """results.csv and results.json (a row per floor, with exec/planned), each written whole or
    not at all (the bench writes the floors run so far after each one)."""
    data = [{**asdict(r), "exec_over_planned": r.ratio} for r in rows]
    rounded = [
        {k: round(v, 3) if isinstance(v, float) else v for k, v in d.items() if k != "figures"}
        for d in data
    ]
    return write_rows(data, out, rounded)
