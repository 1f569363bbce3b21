"""Benchmark of the simulated primitives, per robot model: physics speed, IK, OMPL, collisions.

Measured (wall clock, this machine):

* physics real-time factor of a given scene (the CLI: ``rotor_press`` with the robot in it);
* IK time per QP iteration, p50 / p95, with clarabel and daqp (7 arm joints, whole scene);
* OMPL planning time p50 / p95 and success within 1 s over tabletop queries: top-down tool
  poses above a table with a wall and boxes on it, from one pose to the next (planning only,
  start and goal collision free by IK);
* the time of one MuJoCo collision check of an arm configuration.
"""

from __future__ import annotations

import itertools
import logging
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from domain.world.entities import Obstacle, OnSurface, Robot, Station, Surface, WorldObject
from domain.world.model import World
from domain.world.pose import Pose
from robots.profiles import MODELS, PROFILES, get_profile
from robots.sim.arm.cartesian import tool_pose
from robots.sim.arm.ik import IKSolver, QPSolver
from robots.sim.primitives import SimPrimitives
from robots.sim.world.scene import build_scene

log = logging.getLogger(__name__)
Progress = Callable[[str], None]
DOWN = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])


@dataclass(frozen=True)
class PrimitivesBench:
    """One robot's figures: times in seconds, success as a fraction."""

    robot: str
    realtime_factor: float
    ik_clarabel: tuple[float, float]  # p50, p95 per iteration
    ik_daqp: tuple[float, float]
    plan: tuple[float, float]  # p50, p95
    plan_success: float
    plan_queries: int
    collision_check: float


def _pct(values: list[float]) -> tuple[float, float]:
    return float(np.percentile(values, 50)), float(np.percentile(values, 95))


def realtime_factor(world: World, sim_seconds: float = 4.0) -> float:
    """Simulated time over wall time of the scene of ``world`` (robots holding still)."""
    scene = build_scene(world, seed=0)
    n = round(sim_seconds / scene.model.opt.timestep)
    t = time.perf_counter()
    scene.step(n)
    return sim_seconds / (time.perf_counter() - t)


def tabletop_world(model: str) -> World:
    """A robot docked at a table (top 0.75 m) with a 20 cm wall and three boxes on it."""
    world = World("bench_tabletop")
    world.floor = (4.0, 3.0)
    station = Pose.from_xyz_yaw(1.0, 1.0)
    world.add_station(Station("st", "station", station))
    origin = Pose.from_xyz_yaw(1.1, 1.4, 0.75, -np.pi / 2)
    world.add_surface(Surface("table", "table", "table", (0.8, 0.6), 0.75, origin, station="st"))
    m = MODELS[model]
    world.add_robot(Robot("r1", "robot", model, m.capabilities, m.base_at(station), "st"))
    sy = get_profile(model).skill.shoulder(m.base_at(station))[1]
    world.add_obstacle(Obstacle("wall", "wall", (0.2, 0.04, 0.95), Pose.from_xyz_yaw(1.35, sy)))
    for i, (x, y) in enumerate(((0.15, 0.45), (0.6, 0.2), (0.5, 0.5))):
        size = (0.06, 0.06, 0.12)
        loc = OnSurface("table", Pose((x, y, size[2] / 2)))
        world.add_object(WorldObject(f"box{i}", f"box{i}", "box", size, 0.5, loc))
    return world


def _tool_targets(prim: SimPrimitives, n: int, rng: np.random.Generator) -> list[NDArray]:
    """``n`` collision-free IK configurations for random top-down poses over the table."""
    sy = prim.handle.profile.skill.shoulder(prim.base_pose())[1]
    out: list[NDArray] = []
    while len(out) < n:
        p = (rng.uniform(1.2, 1.45), sy + rng.uniform(-0.3, 0.3), rng.uniform(0.88, 1.0))
        q = prim._ik_goal(Pose.from_rotation(DOWN, p))
        if not isinstance(q, str):
            out.append(q)
    return out


def ik_iteration_times(
    prim: SimPrimitives, solver: QPSolver, n: int, rng: np.random.Generator
) -> list[float]:
    """Wall time [s] of ``n`` single IK QP iterations toward random reachable targets."""
    ik = IKSolver(prim.model, prim.ik.site, prim.arm.joints, solver=solver)
    times: list[float] = []
    q0 = prim.data.qpos.copy()
    while len(times) < n:
        q = q0.copy()
        q[ik.qadr] = rng.uniform(ik.bounds[:, 0], ik.bounds[:, 1])
        ik.config.update(q)
        target = tool_pose(ik.config.data, prim.handle.tool_site)
        ik.config.update(q0)
        ik.set_target(target)
        for _ in range(10):
            t = time.perf_counter()
            ik.step()
            times.append(time.perf_counter() - t)
    return times


def bench_robot(
    model: str, physics_world: World, queries: int, progress: Progress
) -> PrimitivesBench:
    """All figures for robot ``model``; the real-time factor is measured on ``physics_world``."""
    rng = np.random.default_rng(0)
    progress(f"{model}: physics real-time factor ({physics_world.name})")
    rtf = realtime_factor(physics_world)
    prim = SimPrimitives(build_scene(tabletop_world(model), seed=0), "r1", seed=0)
    progress(f"{model}: IK iterations (clarabel, daqp)")
    ik_c = _pct(ik_iteration_times(prim, "clarabel", 200, rng))
    ik_d = _pct(ik_iteration_times(prim, "daqp", 200, rng))
    progress(f"{model}: {queries} OMPL queries")
    targets = _tool_targets(prim, queries + 1, rng)
    prim.checker.sync(prim.data.qpos)
    times, ok = [], 0
    for a, b in itertools.pairwise(targets):
        res = prim.planner.plan(a, b, timeout_s=1.0)
        times.append(res.planning_time_s)
        ok += res.ok and res.planning_time_s <= 1.0
    progress(f"{model}: collision checks")
    qs = [rng.uniform(prim.checker.bounds[:, 0], prim.checker.bounds[:, 1]) for _ in range(2000)]
    t = time.perf_counter()
    for q in qs:
        prim.checker.is_valid(q)
    check = (time.perf_counter() - t) / len(qs)
    return PrimitivesBench(model, rtf, ik_c, ik_d, _pct(times), ok / queries, queries, check)


def run_bench(
    physics_world: Callable[[str], World],
    robots: list[str] | None = None,
    queries: int = 20,
    progress: Progress | None = None,
) -> list[PrimitivesBench]:
    """Benchmark each robot model (default: all profiles). ``physics_world(model)`` gives the
    world whose scene speed is measured (the CLI passes the rotor_press scenario with that
    robot; robots/ does not read scenarios)."""
    say = progress or log.info
    models = robots or sorted(PROFILES)
    return [bench_robot(r, physics_world(r), queries, say) for r in models]


def format_table(rows: list[PrimitivesBench]) -> str:
    """A plain-text table of the results, with the targets in the header."""
    head = (
        f"{'robot':<14} {'physics RTF':>11} {'IK clarabel p50/p95':>20} {'IK daqp p50/p95':>16}"
        f" {'OMPL p50/p95':>15} {'success':>9} {'coll. check':>11}"
    )
    target = (
        f"{'target':<14} {'>= 20x':>11} {'':>20} {'p95 <= 1 ms':>16}"
        f" {'<=50/<=500 ms':>15} {'>= 99%':>9} {'':>11}"
    )
    lines = [head, target, "-" * len(head)]
    for r in rows:
        lines.append(
            f"{r.robot:<14} {r.realtime_factor:>10.0f}x"
            f" {_ms(r.ik_clarabel):>20} {_ms(r.ik_daqp):>16} {_ms(r.plan):>15}"
            f" {100 * r.plan_success:>5.0f}% {r.plan_queries:>2}"
            f" {r.collision_check * 1e6:>8.1f} us"
        )
    return "\n".join(lines)


def _ms(p: tuple[float, float]) -> str:
    return f"{p[0] * 1e3:.2f}/{p[1] * 1e3:.2f} ms"
