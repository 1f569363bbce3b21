"""Adapters from a scene's :class:`~robots.sim.world.handles.RobotHandle` to the primitives' I/O."""

from __future__ import annotations

from typing import Literal

import mujoco
import numpy as np

from robots.sim.arm.cartesian import WristSensor
from robots.sim.arm.gripper import GripperIO
from robots.sim.arm.tracking import ArmIO
from robots.sim.world.handles import RobotHandle

FreeJoints = Literal["arm", "arm+torso", "arm+base", "arm+base+torso"]


def free_joints(handle: RobotHandle, free: FreeJoints = "arm") -> tuple[str, ...]:
    """Scene names of the joints an IK may move: the arm, plus the base's planar joints (x, y,
    yaw) and / or the torso lift when asked (a robot without a torso just has none)."""
    p = handle.profile
    base = p.base_joints if "base" in free else ()
    torso = tuple(j for j in p.extra_joints if j.startswith("torso")) if "torso" in free else ()
    return tuple(handle.name(j) for j in (*base, *torso, *p.arm_joints))


def arm_io(handle: RobotHandle) -> ArmIO:
    """The arm's joints, position and velocity servos, and joint velocity limits."""
    p = handle.profile
    return ArmIO(
        tuple(handle.name(j) for j in p.arm_joints),
        handle.arm_qpos,
        handle.arm_dof,
        handle.arm_ctrl,
        handle.arm_vel_ctrl,
        np.asarray(p.arm_velocity_limits, dtype=float),
    )


def _finger_geoms(model: mujoco.MjModel, joint: str) -> frozenset[int]:
    """Collidable geoms of the body moved by a finger joint (link and pad)."""
    body = int(model.jnt_bodyid[model.joint(joint).id])
    ids = np.flatnonzero(model.geom_bodyid == body)
    return frozenset(int(g) for g in ids if model.geom_contype[g] or model.geom_conaffinity[g])


def gripper_io(model: mujoco.MjModel, handle: RobotHandle) -> GripperIO:
    """The gripper servo, its gap range, each finger's geoms and the robot's bodies."""
    spec = handle.profile.gripper
    left, right = (handle.name(j) for j in handle.profile.gripper_joints)
    return GripperIO(
        handle.gripper_ctrl,
        spec.min_width,
        spec.max_width,
        _finger_geoms(model, left),
        _finger_geoms(model, right),
        frozenset(int(b) for b in handle.body_ids),
    )


def wrist_sensor(handle: RobotHandle) -> WristSensor:
    return WristSensor(handle.ft_force_adr, handle.ft_site)
