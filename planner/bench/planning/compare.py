"""The planning comparison behind `skillplan bench planning`: skillplan's ``auto`` (goal text -> bound plan, in process) against
the Fast Downward driver and the ``pyperplan`` command on the exported PDDL files and against the
in-process unified-planning engines (goal text -> bound plan, like ``auto``), side by side in one
run, from rotor_press and generated problems of growing size.

Baselines: ``fast-downward.py --alias lama-first`` (the driver shipped with up-fast-downward),
``pyperplan -H hff -s gbf``, and ``plan(planner="pyperplan")`` / ``plan(planner="fast-downward")``
(each in a child process, so that it can be stopped). Each time is the median of ``--repeat``
runs; a baseline over ``--timeout`` counts as that timeout. ``auto/fastest`` divides auto's time
by the fastest baseline's (below 1: auto is the fastest); ``FD/auto`` is the FD driver's over auto's.
"""

from __future__ import annotations

import contextlib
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

from domain.goal_parse import parse_goal
from domain.pddl import build_problem, write_pddl
from domain.world import World
from planner.bench.planning.jobs import FD_DRIVER
from planner.execution.session import MODELS, SKILL_PROFILES, open_session
from planner.planning import plan
from scenarios.generators import logistics
from skills.library import planning_schemas

SIZES = ((3, 5, 2), (5, 10, 3), (8, 20, 5), (12, 40, 8), (16, 70, 12), (20, 100, 15))


IN_PROCESS = ("pyperplan", "fast-downward")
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


def _median(fn: Callable[[], object], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def _command(args: list[str], cwd: Path, timeout: float) -> None:
    with contextlib.suppress(subprocess.TimeoutExpired):
        subprocess.run(
            args,
            cwd=cwd,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            timeout=timeout,
            check=False,
        )


def _plan_times(
    world: World, goal_text: str, planner: str, repeat: int, out: multiprocessing.Queue
) -> None:
    """In a child process: the time of each of ``repeat`` plans [s], one message each."""
    for _ in range(repeat):
        t = time.perf_counter()
        plan(world, parse_goal(goal_text, world), SKILL_PROFILES, planner=planner)
        out.put(time.perf_counter() - t)


def _in_process(world: World, goal_text: str, planner: str, repeat: int, timeout: float) -> float:
    """The median time of an in-process engine; a run over ``timeout`` counts as ``timeout``."""
    ctx = multiprocessing.get_context("fork")
    queue: multiprocessing.Queue = ctx.Queue()
    child = ctx.Process(target=_plan_times, args=(world, goal_text, planner, repeat, queue))
    child.start()
    times = []
    try:
        for _ in range(repeat):
            try:
                times.append(min(timeout, queue.get(timeout=timeout)))
            except Empty:
                times += [timeout] * (repeat - len(times))
                break
    finally:
        child.kill()
        child.join()
    return statistics.median(times)


def measure(name: str, world: World, goal_text: str, repeat: int, timeout: float) -> Row:
    def auto() -> object:
        goal = parse_goal(goal_text, world)
        result = plan(world, goal, SKILL_PROFILES, planner="auto")
        if not result.solved:
            raise RuntimeError(f"{name}: auto did not solve it: {result.message}")
        return result

    result = auto()
    auto_s = _median(auto, repeat)
    up = [_in_process(world, goal_text, p, repeat, timeout) for p in IN_PROCESS]
    with tempfile.TemporaryDirectory(prefix="skillplan-bench-") as tmp:
        folder = Path(tmp)
        write_pddl(build_problem(world, parse_goal(goal_text, world), planning_schemas()), folder)
        fd = [
            sys.executable,
            str(FD_DRIVER),
            "--alias",
            "lama-first",
            "domain.pddl",
            "problem.pddl",
        ]
        fd_s = min(timeout, _median(lambda: _command(fd, folder, timeout), repeat))
        pyperplan = [
            str(Path(sys.executable).parent / "pyperplan"),
            "-H",
            "hff",
            "-s",
            "gbf",
            "domain.pddl",
            "problem.pddl",
        ]
        pp_s = min(timeout, _median(lambda: _command(pyperplan, folder, timeout), repeat))
    steps = len(result.calls)  # type: ignore[attr-defined]
    return Row(name, auto_s, result.planner, fd_s, pp_s, steps, *up)  # type: ignore[attr-defined]


def measure_all(
    repeat: int, timeout: float, max_size: int, seed: int, progress: Callable[[str], None]
) -> list[Row]:
    """rotor_press, then the first ``max_size`` generated logistics sizes."""
    rotor = open_session("rotor_press")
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
