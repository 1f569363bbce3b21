"""Seeded physics trials behind `skillplan bench trials`: seeded physics trials of the pick-and-place tasks on both robots, with
randomised object poses (±5 cm, ±15 deg) and masses (0.3-1.5 kg), and the sim and wall time of
every skill and of the whole task.

Trials: the Little Helper runs the paper's rotor-cap script on rotor_press; the PR2 runs
examples/pr2_tabletop_task.py on pr2_tabletop and the rotor-cap goal on rotor_press (planned: no
platform); on factory_small (the PR2 stands by) the Little Helper carries the empty rotor box
from the warehouse to the packing table on its platform, planned. The per-robot medians
of the skills (picks and places over both surface kinds, and the drives' time beyond their
route estimate) are the figures of the robot profiles' ``SkillDurations``; the medians by
surface kind (table or the robot's platform) are listed too. A trial succeeds when the object *in the simulation* rests on the target surface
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
    from domain.world.model import World
    from domain.world.pose import Pose
    from skills.results import SkillCall, SkillResult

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
    "lh-factory": Spec(
        "lh-factory",
        "factory_small",
        "little_helper",
        None,
        "empty rotor box on packing table",
        "box2",
        "packing_table",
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
    skills: tuple[tuple[str, float, float], ...]  # (skill label, sim s, wall s); "drive extra":
    # "drive extra (station | start)": a drive's sim s beyond its route estimate
    model: str = ""  # the robot model that acted


def run_trial(spec_name: str, seed: int, perception: str = "images") -> Trial:
    """One seeded trial in a fresh scene (runs in a worker process); ``perception``: the sim
    backend's (``images`` or ``geometric``)."""
    from domain.goals.parse import parse_goal
    from planner.execution.backends import BackendOptions, check_perception
    from planner.execution.executor import Executor
    from planner.execution.session import open_session
    from planner.execution.task_runner import load_function, run_task
    from robots.sim.backend import SimBackend
    from scenarios.perturb import perturb
    from skills.faults import FaultPlan

    spec = SPECS[spec_name]
    session = open_session(spec.scenario, spec.robot)
    world = perturb(session.world, seed)
    initial = world.copy()  # drives are estimated from where the robots started
    opts = BackendOptions(FaultPlan(), seed, perception=check_perception(perception))
    backend = SimBackend(world.copy(), session.profiles, opts)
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
    skills = tuple((label(world, r.call), r.sim_time_s, r.duration_s) for r in results)
    extras = tuple(
        (extra_label(initial, r.call), r.sim_time_s - route_s(initial, r.call), math.nan)
        for r in results
        if r.call.skill == "drive_to_station"
        and r.ok
        and r.call.binding["station"] in world.stations
    )
    model = world.robot(spec.robot or next(iter(world.robots))).model
    return Trial(spec_name, seed, ok, err, failure, scene.time, wall, skills + extras, model)


def label(world: World, call: SkillCall) -> str:
    """The skill's name, for a pick or place with the kind of surface: "pick (platform)" when
    the surface is carried by a robot, "pick (table)" otherwise (their arm motions differ)."""
    if call.skill not in ("pick", "place"):
        return call.skill
    surface = world.surfaces.get(str(call.binding.get("surface")))
    return f"{call.skill} ({'platform' if surface and surface.carried_by else 'table'})"


def extra_label(world: World, call: SkillCall) -> str:
    """ "drive extra (station)" for a drive from a station, "drive extra (start)" otherwise."""
    return f"drive extra ({'station' if call.binding['origin'] in world.stations else 'start'})"


def route_s(world: World, call: SkillCall) -> float:
    """The route estimate [s] of a drive (what the drive extras are measured against)."""
    from planner.execution.session import ROUTES
    from planner.planning.costs import Durations
    from robots.profiles import get_profile

    durations = get_profile(world.robot(str(call.binding["robot"])).model).durations
    extra = durations.extra_s(from_station=call.binding["origin"] in world.stations)
    return Durations(world, ROUTES).of(call.skill, call.binding) - extra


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


def format_profiles(trials: list[Trial]) -> list[str]:
    """Per robot model, the median sim seconds of each skill label over all its trials' calls
    (the figures of ``SkillDurations`` in robots/profiles.py)."""
    per: dict[tuple[str, str], list[float]] = {}
    for t in trials:
        for skill, sim_s, _ in t.skills:
            if skill != "drive_to_station":
                per.setdefault((t.model, skill), []).append(sim_s)
            if skill.startswith(("pick (", "place (")):  # both kinds: the profile's figure
                per.setdefault((t.model, skill.split(" ")[0]), []).append(sim_s)
    lines = [f"{'robot model':<14} {'skill':<22} {'calls':>5} {'median sim [s]':>15}"]
    for (model, skill), xs in sorted(per.items()):
        lines.append(f"{model:<14} {skill:<22} {len(xs):>5} {statistics.median(xs):>15.2f}")
    return lines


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
        f"{'task':<14} {'skill':<22} {'calls':>5} {'sim [s]':>8} {'wall [s]':>9} {'RTF':>6}",
    ]
    for n in names:
        per: dict[str, list[tuple[float, float]]] = {}
        for t in trials:
            if t.spec == n:
                for skill, sim_s, wall_s in t.skills:
                    per.setdefault(skill, []).append((sim_s, wall_s))
        for skill, xs in per.items():
            sim, wall = statistics.median(x[0] for x in xs), statistics.median(x[1] for x in xs)
            timed = not math.isnan(wall)  # a drive extra has no wall time of its own
            w = f"{wall:>9.3f}" if timed else f"{'-':>9}"
            rtf = f"{sim / max(wall, 1e-9):>6.1f}" if timed else f"{'-':>6}"
            lines.append(f"{n:<14} {skill:<22} {len(xs):>5} {sim:>8.2f} {w} {rtf}")
    lines += ["", *format_profiles(trials)]
    failures = [t for t in trials if not t.ok]
    if failures:
        lines += ["", "failures:"] + [f"  {t.spec} seed {t.seed}: {t.failure}" for t in failures]
    return "\n".join(lines)
