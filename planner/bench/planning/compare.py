"""The planning comparison behind `skillplan bench planning`: skillplan's ``auto`` (goal text -> bound plan, in process) against
the Fast Downward driver and the ``pyperplan`` command on the exported PDDL files and against the
in-process unified-planning engines (goal text -> bound plan, like ``auto``), side by side in one
run, from rotor_press and generated problems of growing size.

Baselines: ``fast-downward.py --alias lama-first`` (the driver shipped with up-fast-downward),
``pyperplan -H hff -s gbf``, and ``plan(planner="pyperplan")`` / ``plan(planner="fast-downward")``
(each in a child process forked from one where every engine has planned once, so that it can
be stopped and starts warm). Each time is the median of ``--repeat``
runs; a baseline over ``--timeout`` counts as that timeout. ``auto/fastest`` divides auto's time
by the fastest baseline's (below 1: auto is the fastest); ``FD/auto`` is the FD driver's over auto's.
"""

from __future__ import annotations

import multiprocessing
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from queue import Empty

from domain.goals.parse import parse_goal
from domain.pddl.export import build_problem, write_pddl
from domain.world.model import World
from planner.bench.planning.jobs import FD_DRIVER
from planner.execution.session import MODELS, ROUTES, SKILL_PROFILES, open_session
from planner.planning import PlanResult, grounding, plan
from scenarios.generators import logistics
from skills.library import planning_schemas

SIZES = ((3, 5, 2), (5, 10, 3), (8, 20, 5), (12, 40, 8), (16, 70, 12), (20, 100, 15))


IN_PROCESS = ("pyperplan", "fast-downward")  # the Row's up_pyperplan_s and up_fd_s
"""The unified-planning engines measured in process (the planners ``auto`` does not use)."""


@dataclass(frozen=True)
class Row:
    name: str
    auto_s: float
    engine: str
    fd_s: float
    pyperplan_s: float
    steps: int
    up_pyperplan_s: float = float("inf")
    up_fd_s: float = float("inf")

    @property
    def fastest(self) -> float:
        """The fastest baseline's time [s] (auto not included)."""
        return min(self.fd_s, self.pyperplan_s, self.up_pyperplan_s, self.up_fd_s)


def _timed(fn: Callable[[], object]) -> float:
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def _command(args: list[str], cwd: Path, timeout: float) -> float:
    """The wall time of a command [s], ``timeout`` when it runs over."""
    t = time.perf_counter()
    try:
        subprocess.run(
            args,
            cwd=cwd,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            timeout=timeout,
            check=False,
        )
    except subprocess.TimeoutExpired:
        return timeout
    return min(timeout, time.perf_counter() - t)


def _plan_time(world: World, goal_text: str, planner: str, out: multiprocessing.Queue) -> None:
    """In a child process: the time of one plan [s] (goal text -> bound plan)."""
    out.put(_timed(lambda: plan(world, parse_goal(goal_text, world), SKILL_PROFILES, routes=ROUTES, planner=planner)))  # fmt: skip


def _in_process(world: World, goal_text: str, planner: str, timeout: float) -> float:
    """The time of an in-process engine's plan, measured in a child process so that a run over
    ``timeout`` can be stopped (it counts as ``timeout``)."""
    ctx = multiprocessing.get_context("fork")
    queue: multiprocessing.Queue = ctx.Queue()
    child = ctx.Process(target=_plan_time, args=(world, goal_text, planner, queue))
    child.start()
    try:
        return min(timeout, queue.get(timeout=timeout))
    except Empty:
        return timeout
    finally:
        child.kill()
        child.join()


def measure(name: str, world: World, goal_text: str, repeat: int, timeout: float) -> Row:
    """Every planner once per round, ``repeat`` rounds (interleaved, so that a change of the
    machine's load hits all of them alike); medians. A baseline that ran over ``timeout`` once
    is not run again (its later rounds count as ``timeout``). ``auto`` plans cold each time (the
    operators it keeps between replans are cleared)."""

    def auto() -> PlanResult:
        grounding.clear_cache()
        result = plan(
            world, parse_goal(goal_text, world), SKILL_PROFILES, routes=ROUTES, planner="auto"
        )
        if not result.solved:
            raise RuntimeError(f"{name}: auto did not solve it: {result.message}")
        return result

    result = auto()
    with tempfile.TemporaryDirectory(prefix="skillplan-bench-") as tmp:
        folder = Path(tmp)
        write_pddl(build_problem(world, parse_goal(goal_text, world), planning_schemas()), folder)
        fd = [sys.executable, str(FD_DRIVER), "--alias", "lama-first", "domain.pddl", "problem.pddl"]  # fmt: skip
        pp = [str(Path(sys.executable).parent / "pyperplan"), "-H", "hff", "-s", "gbf", "domain.pddl", "problem.pddl"]  # fmt: skip
        runs: dict[str, Callable[[], float]] = {
            "auto": lambda: _timed(auto),
            "fd": lambda: _command(fd, folder, timeout),
            "pyperplan": lambda: _command(pp, folder, timeout),
            **{f"up:{p}": _up(world, goal_text, p, timeout) for p in IN_PROCESS},
        }
        times: dict[str, list[float]] = {k: [] for k in runs}
        for _ in range(repeat):
            for key, run in runs.items():
                over = key != "auto" and timeout in times[key]
                times[key].append(timeout if over else run())
    med = {k: statistics.median(v) for k, v in times.items()}
    return Row(
        name,
        med["auto"],
        result.planner,
        med["fd"],
        med["pyperplan"],
        len(result.calls),
        med["up:pyperplan"],
        med["up:fast-downward"],
    )


def _up(world: World, goal_text: str, planner: str, timeout: float) -> Callable[[], float]:
    return lambda: _in_process(world, goal_text, planner, timeout)


def measure_all(
    repeat: int, timeout: float, max_size: int, seed: int, progress: Callable[[str], None]
) -> list[Row]:
    """rotor_press, then the first ``max_size`` generated logistics sizes."""
    rotor = open_session("rotor_press")
    for p in IN_PROCESS:  # warm: the children forked later start with the engines loaded
        plan(
            rotor.world, rotor.goal("box1 on press table"), SKILL_PROFILES, routes=ROUTES, planner=p
        )
    progress("measuring rotor_press ...")
    rows = [measure("rotor_press", rotor.world, "box1 on press table", repeat, timeout)]
    for size in SIZES[:max_size]:
        gen = logistics(*size, MODELS, seed=seed)
        progress(f"measuring {size[0]} stations / {size[1]} objects / {size[2]} goals ...")
        name = f"s{size[0]}/o{size[1]}/g{size[2]}"
        rows.append(measure(name, gen.world, gen.goal, repeat, timeout))
    return rows


def table(rows: list[Row]) -> str:
    head = (
        f"{'problem':<14} {'steps':>5} {'auto [s]':>9} {'engine':<15} {'FD drv [s]':>10} "
        f"{'pyperplan [s]':>13} {'UP pyperplan [s]':>16} {'UP FD [s]':>9} {'auto/fastest':>12} {'FD/auto':>8}"
    )
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append(
            f"{r.name:<14} {r.steps:>5} {r.auto_s:>9.3f} {r.engine:<15} {r.fd_s:>10.3f} "
            f"{r.pyperplan_s:>13.3f} {r.up_pyperplan_s:>16.3f} {r.up_fd_s:>9.3f} "
            f"{r.auto_s / r.fastest:>12.2f} {r.fd_s / r.auto_s:>8.1f}"
        )
    lines.append("targets: auto/fastest <= 1.0 at every size; FD/auto >= 5 on rotor_press")
    return "\n".join(lines)
