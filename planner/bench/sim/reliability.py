"""Seeded episodes behind `skillplan bench reliability`: seeded sim episodes with random faults on rotor_press and
factory_small: success rate (of the episodes whose faults are recoverable), replans per episode,
objects lost or duplicated, wall time per episode, and the replanning latency (world update + new
plan). An episode whose goal object was taken out of the factory is not recoverable: it passes
when it ends with a plain "not found" failure."""

from __future__ import annotations

import math
import random
import statistics
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from domain.world.model import World
    from robots.sim.backend import SimBackend

GOALS = {
    "rotor_press": ("box1 on press table",),
    "factory_small": (
        "finished pump on packing table",
        "full rotor box on assembly table",
        "screw box on packing table",
    ),
}
RECOVERABLE = ("grasp_slip", "object_displaced", "place_occupied", "detection_miss")
TRIGGERS = {
    "grasp_slip": "pick",
    "object_displaced": "pick",
    "place_occupied": "place",
    "detection_miss": "pick",
    "object_removed": "pick",
}


@dataclass(frozen=True)
class Episode:
    seed: int
    scenario: str
    goal: str
    faults: str
    recoverable: bool
    status: str
    ok: bool  # reached the goal, or (unrecoverable) failed plainly
    replans: int
    lost: int  # objects neither resting, held nor taken out, in the physics
    duplicated: int  # objects the world model has somewhere the physics does not
    wall_s: float
    latencies: tuple[float, ...]
    message: str


def draw(seed: int) -> tuple[str, str, str]:
    """(scenario, goal, faults) of an episode."""
    rng = random.Random(seed)
    scenario = "rotor_press" if seed % 2 == 0 else "factory_small"
    goal = rng.choice(GOALS[scenario])
    kinds = rng.sample(RECOVERABLE, rng.choice((1, 1, 2)))
    if rng.random() < 0.1:
        kinds = ["object_removed"]
    faults = ",".join(
        f"{k}@{TRIGGERS[k] if rng.random() < 0.5 else rng.randint(1, 6)}" for k in kinds
    )
    return scenario, goal, faults


def run_episode(seed: int, perception: str = "images") -> Episode:
    """One episode (``perception``: the sim backend's, ``images`` or ``geometric``); a bug in it
    is recorded as that episode's failure, not the run's end."""
    try:
        return _episode(seed, perception)
    except Exception as e:  # a crash is a result of this benchmark
        scenario, goal, faults = draw(seed)
        return Episode(
            seed,
            scenario,
            goal,
            faults,
            "object_removed" not in faults,
            "crashed",
            False,
            0,
            0,
            0,
            0.0,
            (),
            f"{type(e).__name__}: {e}",
        )


def _episode(seed: int, perception: str) -> Episode:
    from domain.goals.parse import parse_goal
    from planner.execution.backends import BackendOptions, check_perception
    from planner.execution.executor import Executor, RunStatus
    from planner.execution.recovery import missing_goal_objects
    from planner.execution.session import open_session
    from robots.sim.backend import SimBackend
    from skills.faults import parse_faults

    scenario, goal_text, faults = draw(seed)
    session = open_session(scenario)
    world = session.world
    opts = BackendOptions(parse_faults(faults, seed), seed, perception=check_perception(perception))
    backend = SimBackend(world.copy(), session.profiles, opts)
    start = time.perf_counter()
    goal = parse_goal(goal_text, world)
    result = Executor(world, backend, session.profiles, seed=seed).run(goal)
    wall = time.perf_counter() - start
    removed = "object_removed" in faults
    lost, dup = _audit(world, backend, removed)
    not_found = result.status is RunStatus.UNREACHABLE and bool(missing_goal_objects(world, goal))
    ok = result.ok if not removed else (result.ok or not_found)  # said plainly: not found
    return Episode(
        seed,
        scenario,
        goal_text,
        faults,
        not removed,
        result.status.value,
        ok,
        result.replans,
        lost,
        dup,
        wall,
        result.replan_latency_s,
        result.message,
    )


def _audit(world: World, backend: SimBackend, removed: bool) -> tuple[int, int]:
    """Objects lost in the physics, and objects the model places where the physics does not."""
    from domain.world.entities import OnSurface
    from robots.sim.disturbances import resting

    scene, layout = backend.scene, backend.layout
    lost = dup = 0
    for oid in layout.objects:
        rest = resting(layout, scene, oid)
        held = any(p.gripper_state().holding for p in backend.prims.values())
        far = math.hypot(*scene.object_pose(oid).position[:2]) > 20  # taken out of the factory
        if rest is None and not held and not (removed and far):
            lost += 1
        loc = world.objects[oid].location if oid in world.objects else None
        if isinstance(loc, OnSurface) and (rest is None or rest[0] != loc.surface):
            dup += 1
    return lost, dup + abs(len(world.objects) - len(layout.objects))


def passed(episodes: list[Episode]) -> bool:
    """The targets: >= 95% of recoverable episodes reach the goal, nothing lost or duplicated."""
    good = [e for e in episodes if e.recoverable]
    rate = sum(e.ok for e in good) / max(1, len(good))
    return rate >= 0.95 and all(e.lost == 0 and e.duplicated == 0 for e in episodes)


def format_table(episodes: list[Episode]) -> str:
    lines = [
        f"{'scenario':<14} {'episodes':>8} {'recoverable ok':>15} {'unrecov. plain':>15} {'replans/ep':>10} {'lost':>5} {'dup':>4} {'wall/ep [s]':>11} {'replan p50 [ms]':>16}"
    ]
    for scenario in (*GOALS, "all"):
        eps = [e for e in episodes if scenario in ("all", e.scenario)]
        if not eps:
            continue
        good = [e for e in eps if e.recoverable]
        bad = [e for e in eps if not e.recoverable]
        lat = [x for e in eps for x in e.latencies]
        p50 = f"{statistics.median(lat) * 1000:.0f}" if lat else "-"
        lines.append(
            f"{scenario:<14} {len(eps):>8} {sum(e.ok for e in good):>7}/{len(good):<7} {sum(e.ok for e in bad):>7}/{len(bad):<7} "
            f"{statistics.mean(e.replans for e in eps):>10.2f} {sum(e.lost for e in eps):>5} {sum(e.duplicated for e in eps):>4} "
            f"{statistics.median(e.wall_s for e in eps):>11.1f} {p50:>16}"
        )
    failures = [e for e in episodes if not e.ok]
    if failures:
        lines += ["", "failures:"] + [
            f"  seed {e.seed} {e.scenario} '{e.goal}' {e.faults}: {e.message}" for e in failures
        ]
    lines.append(
        "targets: >= 95% of recoverable episodes reach the goal; 0 lost, 0 duplicated; replan p50 <= 50 ms on rotor_press"
    )
    return "\n".join(lines)
