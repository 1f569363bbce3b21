"""Robots into a scene MjSpec: each robot's MJCF attached under the prefix ``<robot id>/``.

Contact bits: robot ``k`` (in sorted id order) owns bit ``1 << (k + 1)``. Its collision geoms get
``contype = own bit`` and ``conaffinity = 1 | other robots' bits``: a robot touches the world,
the objects and the other robots, but not itself (arm self-collision is the motion planner's
job, not the physics'). Visual geoms (contype = conaffinity = 0) stay visual.

The robots are attached at the world origin: their base joints (x, y slides, yaw hinge) then hold
the base pose in the world directly.
"""

from __future__ import annotations

import mujoco

from domain.world.entities import Surface
from domain.world.model import World
from robots.profiles import SimProfile, get_profile
from robots.sim.world.mjcf_world import WORLD_CONTYPE

PLATFORM_THICKNESS = 0.01  # [m], the plate's top face is the platform surface


def robot_bits(world: World) -> dict[str, int]:
    """The contact bit of each robot id."""
    return {rid: 1 << (k + 1) for k, rid in enumerate(sorted(world.robots))}


def world_affinity(world: World) -> int:
    """The conaffinity of world geoms: the world bit and every robot's bit."""
    out = WORLD_CONTYPE
    for bit in robot_bits(world).values():
        out |= bit
    return out


def prefix(robot_id: str) -> str:
    """The name prefix of a robot's elements in a scene."""
    return f"{robot_id}/"


def _set_bits(child: mujoco.MjSpec, own: int, affinity: int) -> None:
    for g in child.geoms:
        if g.contype == 0 and g.conaffinity == 0:
            continue
        g.contype, g.conaffinity = own, affinity


def _add_platform(child: mujoco.MjSpec, profile: SimProfile, platform: Surface) -> None:
    """The carrying platform as a plate on the deck, its top face at the platform frame
    (``platform.origin``, in the base frame), of the platform surface's size."""
    length, width = platform.size
    centre = platform.origin.apply((length / 2, width / 2, -PLATFORM_THICKNESS / 2))
    child.body(profile.base_body).add_geom(
        name=f"platform:{platform.id}",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[length / 2, width / 2, PLATFORM_THICKNESS / 2],
        pos=list(centre),
        quat=list(platform.origin.quat),
        rgba=[0.2, 0.45, 0.3, 1.0],
        friction=[0.8, 0.005, 0.0001],
        density=0.0,
    )


def add_robots(spec: mujoco.MjSpec, world: World) -> dict[str, SimProfile]:
    """Attach every robot of ``world``; returns the profile of each robot id."""
    bits = robot_bits(world)
    profiles: dict[str, SimProfile] = {}
    for rid in sorted(world.robots):
        profile = get_profile(world.robots[rid].model)
        child = mujoco.MjSpec.from_file(str(profile.mjcf_path))
        others = WORLD_CONTYPE
        for other, bit in bits.items():
            if other != rid:
                others |= bit
        platform = world.platform_of(rid)
        if platform is not None:
            _add_platform(child, profile, platform)
        _set_bits(child, bits[rid], others)
        spec.attach(child, prefix=prefix(rid), frame=spec.worldbody.add_frame())
        profiles[rid] = profile
    return profiles
