"""`skillplan bench perception`: image perception against the truth, on both robots.

Each robot stands at a station before a 1.4 x 1.6 m table (top 0.75 m). Per view, a box (one of
three known sizes) is put at a random spot on the table in the main camera's field of view with
a random heading; in every other view a screen (also a known object) stands between it and the
camera, shifted sideways at random, hiding part or all of it. The PR2 turns its head to the box
(the Little Helper's mast camera is fixed). The robot then detects (every perception camera,
depth noise from the seed), and its estimate of the box is compared with the simulation's pose.

Truth measured per view: the distance from the camera that made the estimate (the main camera
when missed) to the box; the occluded fraction, 1 - the box's labelled pixels in the main
camera's true image / the area of its whole silhouette there (the hull of its projected corners):
hidden by the screen or outside the image. Errors: position (3-D distance [mm]) and heading
(modulo the box's symmetry [deg]). Missed: the box at least half visible but not detected on the
table; false: a detection more than ``FALSE_M`` from the truth, or of a box not visible at all.
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np

from domain.world.entities import OnSurface, Robot, Station, Surface, WorldObject
from domain.world.model import World
from domain.world.pose import Pose
from robots.profiles import MODELS
from robots.sim.primitives import SimPrimitives
from robots.sim.sensing import gaze
from robots.sim.sensing.depth_renderer import depth_renderer
from robots.sim.sensing.perception import Camera, in_view
from robots.sim.world.scene import Scene, build_scene

ROBOTS = ("pr2", "little_helper")
SIZES = ((0.06, 0.06, 0.12), (0.12, 0.08, 0.08), (0.2, 0.15, 0.1))  # [m] the boxes
SCREEN = (0.03, 0.3, 0.25)  # [m]
TABLE = (1.6, 1.4)  # [m] along world y, x
FALSE_M = 0.05  # [m]
DISTANCE_BINS = ((0.0, 0.6), (0.6, 0.9), (0.9, 1.2), (1.2, 1.5), (1.5, 9.0))  # [m]
OCCLUSION_BINS = ((0.0, 0.1), (0.1, 0.3), (0.3, 0.6), (0.6, 1.01))


@dataclass(frozen=True)
class View:
    """One view's outcome: robot, box size, truth (distance [m], occluded fraction), whether
    detected on the table, errors (position [m], heading [rad]; nan if not), the detect's wall
    time and CPU time (of every thread of the process: the render thread's too) [s]."""

    robot: str
    size: tuple[float, float, float]
    distance: float
    occluded: float
    detected: bool
    position_error: float
    yaw_error: float
    wall_s: float
    cpu_s: float = math.nan

    @property
    def missed(self) -> bool:
        return not self.detected and self.occluded <= 0.5

    @property
    def false(self) -> bool:
        return self.detected and (self.position_error > FALSE_M or self.occluded >= 0.999)


def world_for(model: str) -> World:
    """A robot docked at a station facing +x, the big table before it, the box and the
    screen on it (moved per view)."""
    w = World(f"bench_perception_{model}")
    w.floor = (4.0, 4.0)
    station = Pose.from_xyz_yaw(1.0, 2.0)
    w.add_station(Station("st", "station", station))
    origin = Pose.from_xyz_yaw(1.05, 2.0 + TABLE[0] / 2, 0.75, -math.pi / 2)
    w.add_surface(Surface("table", "table", "table", TABLE, 0.75, origin, station="st"))
    m = MODELS[model]
    w.add_robot(Robot("r1", "robot", model, m.capabilities, m.base_at(station), "st"))
    for k, size in enumerate(SIZES):
        loc = OnSurface("table", Pose((0.2 + 0.3 * k, 0.1, size[2] / 2)))
        w.add_object(WorldObject(f"box{k}", f"box{k}", "box", size, 0.5, loc))
    loc = OnSurface("table", Pose((1.4, 1.3, SCREEN[2] / 2)))
    w.add_object(WorldObject("screen", "screen", "box", SCREEN, 0.5, loc))
    return w


def _put(scene: Scene, oid: str, x: float, y: float, z: float, yaw: float) -> None:
    body = scene.object_body(oid)
    adr = int(scene.model.jnt_qposadr[scene.model.body_jntadr[body]])
    scene.data.qpos[adr : adr + 7] = (x, y, z, math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))


def _park_all(scene: Scene) -> None:
    """Every box off the table (on the floor far behind the robot)."""
    for k, oid in enumerate(scene.object_bodies):
        _put(scene, oid, 0.2 + 0.5 * k, 0.2, 0.2, 0.0)


def run_views(model: str, views: int, seed: int) -> list[View]:
    """``views`` seeded views of robot ``model`` (see the module docstring)."""
    scene = build_scene(world_for(model), seed=seed)
    prims = SimPrimitives(scene, "r1", seed=seed, perception="images")
    rng = np.random.default_rng(seed)
    out: list[View] = []
    while len(out) < views:
        view = _view(scene, prims, rng, occlude=len(out) % 2 == 1, model=model)
        if view is not None:
            out.append(view)
    return out


def _view(
    scene: Scene, prims: SimPrimitives, rng: np.random.Generator, occlude: bool, model: str
) -> View | None:
    import mujoco

    k = int(rng.integers(len(SIZES)))
    size, oid = SIZES[k], f"box{k}"
    _park_all(scene)
    x, y, yaw = rng.uniform(1.15, 2.35), rng.uniform(1.3, 2.7), rng.uniform(-math.pi, math.pi)
    _put(scene, oid, x, y, 0.75 + size[2] / 2, yaw)
    mujoco.mj_forward(scene.model, scene.data)
    target = np.array([x, y, 0.75 + size[2] / 2])
    if not prims.gaze.fixed:
        q = gaze.aim(scene.model, prims._scratch(), prims.gaze, target)
        scene.data.qpos[prims.gaze.qadr] = q
        mujoco.mj_forward(scene.model, scene.data)
    cam = prims.handle.camera
    if not in_view(scene.model, scene.data, Camera(cam), target):
        return None
    if occlude:
        _screen(scene, target, cam, rng)
    free = _silhouette(scene, prims, cam, oid)
    if free < 20:
        return None
    occluded = max(0.0, 1.0 - _pixels(scene, prims, cam, oid) / free)
    t0, c0 = time.perf_counter(), time.process_time()
    found = {d.object_id: d for d in prims.detect("table")}
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    truth = scene.object_pose(oid)
    est = next((e for e in prims.eyes.last if e.object_id == oid), None) if prims.eyes else None
    dist = est.distance if est is not None and est.pose is not None else _dist(scene, cam, target)
    if oid not in found:
        return View(model, size, dist, occluded, False, math.nan, math.nan, wall, cpu)
    d = found[oid]
    period = math.pi / 2 if abs(size[0] - size[1]) < 0.01 else math.pi
    dyaw = (d.pose.yaw - truth.yaw + period / 2) % period - period / 2
    err = float(np.linalg.norm(d.pose.t - truth.t))
    return View(model, size, dist, occluded, True, err, abs(dyaw), wall, cpu)


def _dist(scene: Scene, cam: int, p: np.ndarray) -> float:
    return float(np.linalg.norm(scene.data.cam_xpos[cam] - p))


def _screen(scene: Scene, target: np.ndarray, cam: int, rng: np.random.Generator) -> None:
    """The screen upright between the camera and the box, 0.12-0.22 m before it, shifted."""
    import mujoco

    eye = scene.data.cam_xpos[cam][:2]
    u = (eye - target[:2]) / np.linalg.norm(eye - target[:2])
    side = np.array([-u[1], u[0]])
    at = target[:2] + u * rng.uniform(0.12, 0.22) + side * rng.uniform(-0.25, 0.25)
    _put(scene, "screen", float(at[0]), float(at[1]), 0.75 + SCREEN[2] / 2, math.atan2(u[1], u[0]))
    mujoco.mj_forward(scene.model, scene.data)


def _silhouette(scene: Scene, prims: SimPrimitives, cam: int, oid: str) -> float:
    """The area [px] the whole box would cover in the main camera's image: the convex hull of
    its projected corners (a box projects to a convex polygon)."""
    from scipy.spatial import ConvexHull

    from robots.sim.sensing.depth import Intrinsics

    s = prims.handle.profile.depth_sensor
    pose = scene.object_pose(oid)
    half = np.asarray(scene.world.objects[oid].size) / 2
    signs = np.array(list(itertools.product((-1, 1), repeat=3)))
    corners = (signs * half) @ pose.rotation.T + pose.t
    rot, pos = scene.data.cam_xmat[cam].reshape(3, 3), scene.data.cam_xpos[cam]
    k = Intrinsics.of(float(scene.model.cam_fovy[cam]), s.width, s.height)
    return float(ConvexHull(k.project((corners - pos) @ rot)).volume)


def _pixels(scene: Scene, prims: SimPrimitives, cam: int, oid: str) -> int:
    """The box's labelled pixels in the main camera's true image."""
    s = prims.handle.profile.depth_sensor
    body = scene.object_body(oid)
    first, count = int(scene.model.body_geomadr[body]), int(scene.model.body_geomnum[body])
    labels = depth_renderer(scene, scene.model).render(scene.data.qpos, [cam], s.width, s.height)
    return int(np.isin(labels[0][1], range(first, first + count)).sum())


def summary(views: Sequence[View]) -> dict[str, object]:
    """The figures by distance and by occlusion, and overall (JSON-ready)."""

    def stats(vs: Sequence[View]) -> dict[str, object]:
        det = [v for v in vs if v.detected]
        pos = np.array([v.position_error for v in det]) * 1000
        yaw = np.degrees([v.yaw_error for v in det])
        out: dict[str, object] = {"views": len(vs), "detected": len(det)}
        if len(det):
            out |= {"pos_median_mm": _r(np.median(pos)), "pos_p95_mm": _r(np.percentile(pos, 95))}
            out |= {"yaw_median_deg": _r(np.median(yaw)), "yaw_p95_deg": _r(np.percentile(yaw, 95))}
        return out

    by_dist = {
        f"{a:.1f}-{b:.1f} m": stats([v for v in views if a <= v.distance < b])
        for a, b in DISTANCE_BINS
    }
    by_occ = {
        f"{a:.0%}-{min(b, 1):.0%}": stats([v for v in views if a <= v.occluded < b])
        for a, b in OCCLUSION_BINS
    }
    walls = [v.wall_s for v in views]
    return {
        "by_distance": by_dist,
        "by_occlusion": by_occ,
        "in_0.6-1.5_m_unoccluded": stats(
            [v for v in views if 0.6 <= v.distance <= 1.5 and v.occluded < 0.1]
        ),
        "missed": sum(v.missed for v in views),
        "false": sum(v.false for v in views),
        "detect_wall_ms_median": _r(np.median(walls) * 1000),
        "detect_cpu_ms_median": _r(np.median([v.cpu_s for v in views]) * 1000),
        "views": [asdict(v) for v in views],
    }


def _r(x: float) -> float:
    return round(float(x), 2)


def format_table(summary_: dict[str, object]) -> str:
    """The figures as a text table."""
    lines = [
        f"{'group':24} {'views':>5} {'det':>4} {'pos med':>8} {'pos p95':>8} {'yaw med':>8} {'yaw p95':>8}"
    ]
    for title in ("by_distance", "by_occlusion"):
        groups = summary_[title]
        assert isinstance(groups, dict)
        lines.append(title.replace("_", " ") + ":")
        for name, s in groups.items():
            lines.append(_row(name, s))
    lines.append(_row("0.6-1.5 m, < 10% hidden", summary_["in_0.6-1.5_m_unoccluded"]))
    lines.append("(position errors in mm, heading errors in deg)")
    lines.append(f"missed: {summary_['missed']}; false detections: {summary_['false']}")
    lines.append(
        f"time per detection (all cameras of the robot): {summary_['detect_wall_ms_median']} ms "
        f"wall, {summary_['detect_cpu_ms_median']} ms CPU (medians)"
    )
    return "\n".join(lines)


def _row(name: str, s: object) -> str:
    assert isinstance(s, dict)

    def g(k: str) -> str:
        return f"{s[k]:8.2f}" if k in s else f"{'-':>8}"

    return f"  {name:22} {s['views']:5d} {s['detected']:4d} {g('pos_median_mm')} {g('pos_p95_mm')} {g('yaw_median_deg')} {g('yaw_p95_deg')}"
