"""World -> MjSpec: floor, lights, station markers, tables, obstacles and objects.

Contact bits: static world geoms and objects have ``contype = 1`` and a ``conaffinity`` with every
robot's bit set (see :mod:`robots.sim.world.mjcf_robots`), so they touch each other and every robot.
Geom and body names are the world ids (surfaces, obstacles, objects); station markers are
visual geoms named ``station:<id>``.

Seeded variation (documented): each object's friction coefficient is drawn uniformly in
``OBJECT_FRICTION * (1 +- FRICTION_SPREAD)``; masses and sizes are exactly the world's.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from domain.world.model import World
from domain.world.pose import Pose
from robots.sim.world import offscreen

WORLD_CONTYPE = 1
OBJECT_FRICTION = 0.6  # cardboard / plastic box on wood [-]
FRICTION_SPREAD = 0.1  # +-10 % uniform, seeded
TABLE_FRICTION = 0.6
TIMESTEP = 0.002  # [s]

_GEOM = mujoco.mjtGeom


def configure(spec: mujoco.MjSpec, name: str) -> None:
    """Options, visual settings and assets of a scene."""
    spec.modelname = name
    spec.option.timestep = TIMESTEP
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = 10.0
    spec.compiler.degree = False
    render = offscreen.current()
    spec.visual.global_.offwidth, spec.visual.global_.offheight = render.buffer
    spec.visual.quality.shadowsize = render.still.shadowsize
    spec.visual.quality.offsamples = render.still.samples
    spec.stat.extent = 6.0
    spec.visual.headlight.ambient = [0.25, 0.25, 0.25]
    spec.visual.headlight.diffuse = [0.3, 0.3, 0.3]
    sky, grid = mujoco.mjtTexture.mjTEXTURE_SKYBOX, mujoco.mjtTexture.mjTEXTURE_2D
    gradient, checker = mujoco.mjtBuiltin.mjBUILTIN_GRADIENT, mujoco.mjtBuiltin.mjBUILTIN_CHECKER
    for name, kind, builtin, rgb1, rgb2 in (
        ("sky", sky, gradient, [0.75, 0.8, 0.88], [0.35, 0.38, 0.45]),
        ("floor_grid", grid, checker, [0.82, 0.82, 0.80], [0.74, 0.74, 0.72]),
    ):
        tex = spec.add_texture(
            name=name, type=kind, builtin=builtin, rgb1=rgb1, rgb2=rgb2, width=256, height=256
        )
    mat = spec.add_material(name="floor", texrepeat=[1, 1], reflectance=0.0)
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = tex.name


def add_floor(spec: mujoco.MjSpec, world: World, affinity: int) -> None:
    """A plane over ``world.floor`` (origin at a corner), with a checker of 1 m cells."""
    fx, fy = world.floor
    g = spec.worldbody.add_geom(
        name="floor",
        type=_GEOM.mjGEOM_PLANE,
        size=[fx / 2, fy / 2, 0.05],
        pos=[fx / 2, fy / 2, 0.0],
        material="floor",
    )
    g.contype, g.conaffinity = WORLD_CONTYPE, affinity
    spec.material("floor").texrepeat = [fx / 2, fy / 2]
    key = spec.worldbody.add_light(
        name="key", pos=[fx * 0.3, fy * 0.2, 12.0], dir=[0.15, 0.2, -1.0], castshadow=True
    )
    key.diffuse, key.specular, key.cutoff, key.exponent = [0.55, 0.55, 0.55], [0.1] * 3, 50.0, 1.0
    fill = spec.worldbody.add_light(name="fill", pos=[fx / 2, fy / 2, 8.0], dir=[-0.5, -0.3, -1.0])
    fill.type = mujoco.mjtLightType.mjLIGHT_DIRECTIONAL
    fill.diffuse, fill.specular, fill.castshadow = [0.3, 0.3, 0.3], [0.0] * 3, False


def _box_at(
    pose: Pose, centre_local: tuple[float, float, float]
) -> tuple[list[float], list[float]]:
    """World position and quat of a box whose centre is ``centre_local`` in frame ``pose``."""
    c = pose @ Pose(centre_local)
    return list(c.position), list(c.quat)


def _flat(pose: Pose) -> Pose:
    """The pose projected on the floor (z = 0, yaw only)."""
    return Pose.from_xyz_yaw(pose.position[0], pose.position[1], 0.0, pose.yaw)


def add_stations(spec: mujoco.MjSpec, world: World) -> None:
    """Visual markers: a thin disc at each station point and an arrow along its heading."""
    for st in world.stations.values():
        p = _flat(st.pose)
        for name, size, local, rgba in (
            (f"station:{st.id}", [0.06, 0.002, 0.0], (0.0, 0.0, 0.002), [0.1, 0.5, 0.9, 0.8]),
            (f"station_dir:{st.id}", [0.1, 0.01, 0.002], (0.1, 0.0, 0.002), [0.1, 0.5, 0.9, 0.8]),
        ):
            pos, quat = _box_at(p, local)
            kind = _GEOM.mjGEOM_CYLINDER if name.startswith("station:") else _GEOM.mjGEOM_BOX
            g = spec.worldbody.add_geom(
                name=name, type=kind, size=size, pos=pos, quat=quat, rgba=rgba, group=1
            )
            g.contype, g.conaffinity, g.density = 0, 0, 0.0


def add_tables(spec: mujoco.MjSpec, world: World, affinity: int) -> None:
    """Every surface not carried by a robot, as a static box from the floor to its top face."""
    for s in world.surfaces.values():
        if s.carried_by is not None:
            continue
        top = world.surface_pose(s.id)
        h = top.position[2]
        length, width = s.size
        pos, quat = _box_at(top, (length / 2, width / 2, -h / 2))
        g = spec.worldbody.add_geom(
            name=s.id,
            type=_GEOM.mjGEOM_BOX,
            size=[length / 2, width / 2, h / 2],
            pos=pos,
            quat=quat,
            rgba=[0.62, 0.45, 0.3, 1.0],
            friction=[TABLE_FRICTION, 0.005, 0.0001],
        )
        g.contype, g.conaffinity = WORLD_CONTYPE, affinity


def add_obstacles(spec: mujoco.MjSpec, world: World, affinity: int) -> None:
    """Every obstacle as a static box standing on the floor (its pose is its bottom centre)."""
    for ob in world.obstacles.values():
        sx, sy, sz = ob.size
        pos, quat = _box_at(_flat(ob.pose), (0.0, 0.0, sz / 2))
        g = spec.worldbody.add_geom(
            name=ob.id,
            type=_GEOM.mjGEOM_BOX,
            size=[sx / 2, sy / 2, sz / 2],
            pos=pos,
            quat=quat,
            rgba=[0.35, 0.4, 0.5, 1.0],
        )
        g.contype, g.conaffinity = WORLD_CONTYPE, affinity


def object_friction(seed: int, index: int) -> float:
    """The seeded friction coefficient [-] of the ``index``-th object (sorted by id)."""
    rng = np.random.default_rng([seed, index])
    return OBJECT_FRICTION * (1.0 + FRICTION_SPREAD * (2.0 * rng.random() - 1.0))


def add_objects(
    spec: mujoco.MjSpec, world: World, affinity: int, seed: int, poses: dict[str, Pose]
) -> None:
    """Objects as boxes with free joints at ``poses`` (world, centre frame), exact mass."""
    for i, oid in enumerate(sorted(world.objects)):
        obj = world.objects[oid]
        pose = poses[oid]
        body = spec.worldbody.add_body(name=oid, pos=list(pose.position), quat=list(pose.quat))
        body.add_freejoint(name=oid)
        g = body.add_geom(
            name=oid,
            type=_GEOM.mjGEOM_BOX,
            size=[v / 2 for v in obj.size],
            mass=obj.mass,
            friction=[object_friction(seed, i), 0.005, 0.0001],
            rgba=colour_of(obj.label, i),
        )
        g.contype, g.conaffinity = WORLD_CONTYPE, affinity


NAMED_COLOURS: dict[str, tuple[float, float, float]] = {
    "red": (0.85, 0.15, 0.12),
    "orange": (0.95, 0.55, 0.1),
    "yellow": (0.92, 0.82, 0.15),
    "green": (0.2, 0.68, 0.25),
    "blue": (0.15, 0.32, 0.85),
    "purple": (0.55, 0.25, 0.7),
    "pink": (0.95, 0.5, 0.7),
    "brown": (0.5, 0.32, 0.15),
    "black": (0.1, 0.1, 0.1),
    "white": (0.92, 0.92, 0.92),
    "grey": (0.5, 0.5, 0.5),
    "gray": (0.5, 0.5, 0.5),
}
"""Colour words an object's label may hold ("blue box"): it is drawn in that colour."""


def colour_of(label: str, i: int) -> list[float]:
    """An object's colour: the first colour word of its label (:data:`NAMED_COLOURS`), else the
    ``i``-th of a hue cycle (so that neighbours differ)."""
    for word in label.lower().replace("-", " ").replace("_", " ").split():
        if word in NAMED_COLOURS:
            return [*NAMED_COLOURS[word], 1.0]
    return _colour(i)


def _colour(i: int) -> list[float]:
    hue = (0.08 + 0.29 * i) % 1.0
    r = 0.5 + 0.45 * math.cos(2 * math.pi * hue)
    gr = 0.5 + 0.45 * math.cos(2 * math.pi * (hue - 1 / 3))
    b = 0.5 + 0.45 * math.cos(2 * math.pi * (hue - 2 / 3))
    return [r, gr, b, 1.0]
