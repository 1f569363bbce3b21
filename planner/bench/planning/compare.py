"""The planning comparison behind `skillplan bench planning`: skillplan's ``auto`` (goal text -> bound plan, in process) against
the Fast Downward driver and the ``pyperplan`` command on the exported PDDL files, side by side in
one run, from rotor_press and generated problems of growing size.

Baselines: ``fast-downward.py --alias lama-first`` (the driver shipped with up-fast-downward) and
``pyperplan -H hff -s gbf``. Each time is the median of ``--repeat`` runs; a baseline over
``--timeout`` counts as that timeout.
"""

from __future__ import annotations

import contextlib
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from domain.goal_parse import parse_goal
from domain.pddl import build_problem, write_pddl
from domain.world import World
from planner.bench.planning.jobs import FD_DRIVER
from planner.execution.session import MODELS, SKILL_PROFILES, open_session
from planner.planning import PlanResult, plan
from scenarios.generators import logistics
from skills.library import planning_schemas

SIZES = ((3, 5, 2), (5, 10, 3), (8, 20, 5), (12, 40, 8), (16, 70, 12), (20, 100, 15))


@dataclass(frozen=True)
class Row:
    name: str
    auto_s: float
    engine: str
    fd_s: float
    pyperplan_s: float
    steps: int

    @property
    def fastest(self) -> float:
        return min(self.auto_s, self.fd_s, self.pyperplan_s)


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


def measure(name: str, world: World, goal_text: str, repeat: int, timeout: float) -> Row:
    def auto() -> PlanResult:
        goal = parse_goal(goal_text, world)
        result = plan(world, goal, SKILL_PROFILES, planner="auto")
        if not result.solved:
            raise RuntimeError(f"{name}: auto did not solve it: {result.message}")
        return result

    result = auto()
    auto_s = _median(auto, repeat)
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
    return Row(name, auto_s, result.planner, fd_s, pp_s, len(result.calls))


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
    head = f"{'problem':<14} {'steps':>5} {'auto [s]':>9} {'engine':<18} {'FD drv [s]':>10} {'pyperplan [s]':>13} {'auto/fastest':>12} {'FD/auto':>8}"
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append(
            f"{r.name:<14} {r.steps:>5} {r.auto_s:>9.3f} {r.engine:<18} {r.fd_s:>10.3f} {r.pyperplan_s:>13.3f} "
            f"{r.auto_s / r.fastest:>12.2f} {r.fd_s / r.auto_s:>8.1f}"
        )
    lines.append("targets: auto/fastest <= 1.2 at every size; FD/auto >= 5 on rotor_press")
    return "\n".join(lines)
