"""Sanity checks of a loaded scenario: layouts that cannot work are refused at load.

The checks read the loaded :class:`~domain.world.model.World` (not the TOML), with the robot models'
reach (:class:`~domain.world.entities.ArmReach`, given by the caller with the models):

- every station, fixed surface, obstacle and robot start lies on the floor (``scenario.floor``);
- every station's surface has a point within the arm's reach of some robot of the scenario
  docked at that station;
- no robot starts inside an obstacle, a table or another robot;
- no two objects on one surface overlap.

:func:`heavy_objects` lists, as load-time warnings, the objects no robot of the scenario can
lift (over every robot model's payload). Each problem names the file, the key (``surfaces[2]``, ``robots[0].start``, ``objects[3].at``)
and what to change.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from domain.world.entities import ArmReach, OnSurface, RobotModel, Surface
from domain.world.model import World
from domain.world.pose import Pose
from scenarios.errors import ScenarioError

GRID = 0.05  # spacing of the points tried on a surface [m]
EDGE = 0.04  # margin from a surface's edges [m]
ABOVE = 0.05  # height of a tool target over the top face (a small object's centre) [m]
PENETRATION = 0.01  # overlap [m] beyond which two footprints count as one inside the other


def check_world(world: World, source: str, models: Mapping[str, RobotModel]) -> None:
    """Raise :class:`ScenarioError` listing every problem of the layout; nothing if it is sane.
    Things off the floor are told alone (the reach of a station off the floor says nothing)."""
    off = _off_floor(world, source)
    if off:
        raise ScenarioError("\n".join(off))
    problems = [
        *_unreachable_surfaces(world, source, models),
        *_robots_inside(world, source, models),
        *_overlapping_objects(world, source),
    ]
    if problems:
        raise ScenarioError("\n".join(problems))


# reach ------------------------------------------------------------------------------------------
def surface_points(surface: Surface, step: float = GRID, edge: float = EDGE) -> np.ndarray:
    """(N, 3) tool targets over a surface's top (world frame, surface at its own origin)."""
    xs = np.arange(min(edge, surface.size[0] / 2), surface.size[0] - edge + 1e-9, step)
    ys = np.arange(min(edge, surface.size[1] / 2), surface.size[1] - edge + 1e-9, step)
    xs = xs if len(xs) else np.array([surface.size[0] / 2])
    ys = ys if len(ys) else np.array([surface.size[1] / 2])
    xy = np.stack(np.meshgrid(xs, ys, indexing="ij"), axis=-1).reshape(-1, 2)
    local = np.column_stack([xy, np.full(len(xy), ABOVE)])
    return local @ surface.origin.rotation.T + surface.origin.t


def reach_gap(reach: ArmReach, base: Pose, points: np.ndarray) -> tuple[float, float]:
    """(how far [m] the best point lies outside the reach shell (0: inside), its distance [m]
    from the shoulder), over ``points`` (N, 3)."""
    d = np.linalg.norm(points - np.array(reach.shoulder(base)), axis=1)
    gap = np.maximum(reach.reach_min - d, 0.0) + np.maximum(d - reach.reach_max, 0.0)
    k = int(np.argmin(gap))
    return float(gap[k]), float(d[k])


def _unreachable_surfaces(world: World, source: str, models: Mapping[str, RobotModel]) -> list[str]:
    robot_models = sorted({r.model for r in world.robots.values()})
    known = {m: models[m].reach for m in robot_models if m in models}
    reaches = {m: r for m, r in known.items() if r is not None}
    out: list[str] = []
    if not reaches or len(reaches) < len(robot_models):
        return out  # a model without reach data: nothing to check against
    fixed = [s for s in world.surfaces.values() if s.carried_by is None]
    for i, s in enumerate(fixed):
        if s.station is None:
            continue
        station = world.station(s.station).pose
        points, best = surface_points(s), None
        for name, reach in reaches.items():
            gap, dist = reach_gap(reach, models[name].base_at(station), points)
            if gap == 0.0:
                break
            if best is None or gap < best[0]:
                best = (gap, dist, name, reach)
        else:
            assert best is not None
            _, dist, name, reach = best
            out.append(
                f"{source}: surfaces[{i}] ({s.id!r}): no point of it is within the arm's reach of "
                f"any robot ({', '.join(robot_models)}) docked at station {s.station!r}: the best "
                f"is {dist:.2f} m from {name}'s shoulder, which reaches {reach.reach_min:.2f} .. "
                f"{reach.reach_max:.2f} m; move the surface's origin toward the station (or the "
                f"station's pose toward the surface)"
            )
    return out


# footprints -------------------------------------------------------------------------------------
def rectangle(center: Pose, size: tuple[float, float]) -> np.ndarray:
    """The corners (4, 2) [m] of a rectangle of ``size`` centred on a floor pose."""
    half = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * np.array(size) / 2
    c, s = math.cos(center.yaw), math.sin(center.yaw)
    return half @ np.array([[c, s], [-s, c]]) + np.array(center.position[:2])


def penetration(a: np.ndarray, b: np.ndarray) -> float:
    """How deep [m] two convex quads (4, 2) overlap (separating axes); <= 0 when apart."""
    depth = math.inf
    for quad in (a, b):
        for i in range(4):
            edge = quad[(i + 1) % 4] - quad[i]
            axis = np.array([-edge[1], edge[0]]) / (np.linalg.norm(edge) + 1e-12)
            pa, pb = a @ axis, b @ axis
            depth = min(depth, min(pa.max(), pb.max()) - max(pa.min(), pb.min()))
    return depth


def _floor_things(world: World) -> list[tuple[str, np.ndarray]]:
    out = [
        (f"obstacle {o.id!r}", rectangle(o.pose, (o.size[0], o.size[1])))
        for o in world.obstacles.values()
    ]
    for s in world.surfaces.values():
        if s.carried_by is None:
            centre = s.origin @ Pose((s.size[0] / 2, s.size[1] / 2, 0.0))
            out.append((f"surface {s.id!r}", rectangle(centre, s.size)))
    return out


def _robots_inside(world: World, source: str, models: Mapping[str, RobotModel]) -> list[str]:
    out = []
    things = _floor_things(world)
    robots = list(world.robots.values())
    feet = []
    for r in robots:
        reach = models[r.model].reach if r.model in models else None
        feet.append(None if reach is None else rectangle(r.pose, reach.footprint))
    for i, (r, foot) in enumerate(zip(robots, feet, strict=True)):
        if foot is None:
            continue
        others = things + [
            (f"robot {o.id!r}", f)
            for o, f in zip(robots[:i], feet[:i], strict=True)
            if f is not None
        ]
        for what, quad in others:
            depth = penetration(foot, quad)
            if depth > PENETRATION:
                key = "station" if r.station is not None else "start"
                x, y = r.pose.position[:2]
                out.append(
                    f"{source}: robots[{i}].{key} ({r.id!r}): its base at ({x:.2f}, {y:.2f}) "
                    f"overlaps {what} by {depth:.2f} m; move 'start' to a free spot of the floor"
                )
    return out


def _overlapping_objects(world: World, source: str) -> list[str]:
    out = []
    placed: list[tuple[str, str, np.ndarray]] = []
    for j, obj in enumerate(world.objects.values()):
        if not isinstance(obj.location, OnSurface):
            continue
        quad = rectangle(obj.location.local, (obj.size[0], obj.size[1]))
        for other, surface, q in placed:
            if surface == obj.location.surface and penetration(quad, q) > 0.0:
                out.append(
                    f"{source}: objects[{j}].at ({obj.id!r}): overlaps {other!r} on {surface!r}; "
                    "move it (its 'at') so that the two footprints do not touch"
                )
        placed.append((obj.id, obj.location.surface, quad))
    return out


# the floor --------------------------------------------------------------------------------------
def _off_floor(world: World, source: str) -> list[str]:
    """Stations, fixed surfaces, obstacles and robot starts not inside the floor's rectangle
    (origin at a corner, ``world.floor`` long and wide)."""
    fx, fy = world.floor
    out = []

    def off(key: str, what: str, points: np.ndarray) -> None:
        outside = (points[:, 0] < -1e-9) | (points[:, 0] > fx + 1e-9)
        outside |= (points[:, 1] < -1e-9) | (points[:, 1] > fy + 1e-9)
        if outside.any():
            x, y = points[int(np.argmax(outside))]
            out.append(
                f"{source}: {key} ({what}): ({x:.2f}, {y:.2f}) is off the {fx:g} x {fy:g} m floor "
                f"(x 0 .. {fx:g}, y 0 .. {fy:g}); move it onto the floor or make "
                "'scenario.floor' larger"
            )

    for i, st in enumerate(world.stations.values()):
        off(f"stations[{i}].pose", repr(st.id), np.array([st.pose.position[:2]]))
    fixed = [t for t in world.surfaces.values() if t.carried_by is None]
    for i, t in enumerate(fixed):
        centre = t.origin @ Pose((t.size[0] / 2, t.size[1] / 2, 0.0))
        off(f"surfaces[{i}]", repr(t.id), rectangle(centre, t.size))
    for i, o in enumerate(world.obstacles.values()):
        off(f"obstacles[{i}]", repr(o.id), rectangle(o.pose, (o.size[0], o.size[1])))
    for i, r in enumerate(world.robots.values()):
        if r.station is None:
            off(f"robots[{i}].start", repr(r.id), np.array([r.pose.position[:2]]))
    return out


# payload ----------------------------------------------------------------------------------------
def heavy_objects(world: World, source: str, models: Mapping[str, RobotModel]) -> list[str]:
    """The objects heavier than what any robot of the scenario lifts (its model's payload), one
    message each: they load (a fixture may be heavy), but no goal can move them."""
    payloads = {
        r.model: models[r.model].payload for r in world.robots.values() if r.model in models
    }
    if not payloads or any(p is None for p in payloads.values()):
        return []  # a model without a payload: nothing to check against
    out = []
    for j, obj in enumerate(world.objects.values()):
        if all(not models[m].lifts(obj.mass) for m in payloads):
            limits = ", ".join(
                f"{m} {p.limit_kg:.1f} kg" for m, p in sorted(payloads.items()) if p is not None
            )
            out.append(
                f"{source}: objects[{j}] ({obj.id!r}): {obj.mass:g} kg is more than any robot "
                f"of the scenario lifts ({limits}); no goal can move it: lower its 'mass' or "
                "add a robot that lifts it"
            )
    return out
