"""Seeded physics trials behind `skillplan bench trials`: seeded physics trials of the pick-and-place tasks on both robots, with
randomised object poses (±5 cm, ±15 deg) and masses (0.3-1.5 kg), and the sim and wall time of
every skill and of the whole task.

Trials: the Little Helper runs the paper's rotor-cap script on rotor_press; the PR2 runs
examples/pr2_tabletop_task.py on pr2_tabletop and the rotor-cap goal on rotor_press (planned: no
platform). A trial succeeds when the object *in the simulation* rests on the target surface
within 3 cm of the target point.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from domain.pose import Pose
    from domain.world import World
    from skills.results import SkillResult

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
TOLERANCE = 0.03  # [m]


@dataclass(frozen=True)
class Spec:
    name: str
    scenario: str
    robot: str | None
    script: str | None  # FILE:FUNCTION of a task script, or None to plan ``goal``
    goal: str
    obj: str
    surface: str
    target: tuple[float, float] | None  # None: any spot the placement sampler chose


SPECS = {
    "lh-rotor-cap": Spec(
        "lh-rotor-cap",
        "rotor_press",
        None,
        f"{EXAMPLES}/get_box_of_rotor_caps.py:get_box_of_rotor_caps",
        "",
        "box1",
        "rotor_press_table",
        (1.40, 0.25),
    ),
    "pr2-tabletop": Spec(
        "pr2-tabletop",
        "pr2_tabletop",
        None,
        f"{EXAMPLES}/pr2_tabletop_task.py:move_red_box",
        "",
        "red_box",
        "table_2",
        (0.40, 0.30),
    ),
    "pr2-rotor-cap": Spec(
        "pr2-rotor-cap",
        "rotor_press",
        "pr2",
        None,
        "full rotor box on press table",
        "box1",
        "rotor_press_table",
        None,
    ),
}


@dataclass(frozen=True)
class Trial:
    spec: str
    seed: int
    ok: bool
    error_m: float  # distance of the object from the target [m] (nan if not on the surface)
    failure: str
    sim_s: float
    wall_s: float
    skills: tuple[tuple[str, float, float], ...]  # (skill, sim s, wall s)


def run_trial(spec_name: str, seed: int) -> Trial:
    """One seeded trial in a fresh scene (runs in a worker process)."""
    from domain.goal_parse import parse_goal
    from planner.execution.backends import BackendOptions
    from planner.execution.executor import Executor
    from planner.execution.session import open_session
    from planner.execution.task_runner import load_function, run_task
    from robots.sim.backend import SimBackend
    from scenarios.perturb import perturb
    from skills.faults import FaultPlan

    spec = SPECS[spec_name]
    session = open_session(spec.scenario, spec.robot)
    world = perturb(session.world, seed)
    backend = SimBackend(world.copy(), session.profiles, BackendOptions(FaultPlan(), seed))
    start = time.perf_counter()
    if spec.script is not None:
        robot = next(iter(world.robots))
        outcome = run_task(world, robot, session.profiles, backend, load_function(spec.script))
        results, failure = outcome.results, outcome.error
    else:
        goal = parse_goal(spec.goal, world)
        run = Executor(world, backend, session.profiles, session.robots, max_replans=0).run(goal)
        results, failure = [s.result for s in run.steps], "" if run.ok else run.message
    wall = time.perf_counter() - start
    scene = backend.scene
    err = _placement_error(world, scene.object_pose(spec.obj), spec, results)
    ok = not failure and err <= TOLERANCE
    if not failure and not ok:
        failure = f"the object is {err * 100:.1f} cm from the target in the simulation"
    skills = tuple((r.call.skill, r.sim_time_s, r.duration_s) for r in results)
    return Trial(spec_name, seed, ok, err, failure, scene.time, wall, skills)


def _placement_error(world: World, pose: Pose, spec: Spec, results: Sequence[SkillResult]) -> float:
    """Distance [m] of the simulated object from the target on the target surface."""
    local = world.surface_pose(spec.surface).inverse() @ pose
    x, y, z = local.position
    size = world.object(spec.obj).size
    if abs(z - size[2] / 2) > 0.02 or not world.surface(spec.surface).contains(x, y):
        return math.nan
    target = spec.target
    if target is None:
        last = [r for r in results if r.call.skill == "place"]
        target = (float(last[-1].call.binding["x"]), float(last[-1].call.binding["y"]))
    return math.hypot(x - target[0], y - target[1])


def format_tables(trials: list[Trial], names: list[str]) -> str:
    lines = [
        f"{'task':<14} {'success':>8} {'median err [cm]':>16} {'sim [s]':>8} {'wall [s]':>9} {'RTF':>6}"
    ]
    for n in names:
        ts = [t for t in trials if t.spec == n]
        errs = [t.error_m * 100 for t in ts if not math.isnan(t.error_m)]
        sim, wall = statistics.median(t.sim_s for t in ts), statistics.median(t.wall_s for t in ts)
        err = f"{statistics.median(errs):.2f}" if errs else "-"
        lines.append(
            f"{n:<14} {sum(t.ok for t in ts):>4}/{len(ts):<3} {err:>16} {sim:>8.1f} {wall:>9.2f} {sim / wall:>6.1f}"
        )
    lines += [
        "",
        f"{'task':<14} {'skill':<18} {'calls':>5} {'sim [s]':>8} {'wall [s]':>9} {'RTF':>6}",
    ]
    for n in names:
        per: dict[str, list[tuple[float, float]]] = {}
        for t in trials:
            if t.spec == n:
                for skill, sim_s, wall_s in t.skills:
                    per.setdefault(skill, []).append((sim_s, wall_s))
        for skill, xs in per.items():
            sim, wall = statistics.median(x[0] for x in xs), statistics.median(x[1] for x in xs)
            lines.append(
                f"{n:<14} {skill:<18} {len(xs):>5} {sim:>8.2f} {wall:>9.3f} {sim / max(wall, 1e-9):>6.1f}"
            )
    failures = [t for t in trials if not t.ok]
    if failures:
        lines += ["", "failures:"] + [f"  {t.spec} seed {t.seed}: {t.failure}" for t in failures]
    return "\n".join(lines)
