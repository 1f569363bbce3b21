"""Index handles into a compiled scene: where each robot's joints, actuators and sensors live.

All index arrays are numpy int arrays into ``model``/``data`` arrays: ``*_qpos`` into
``data.qpos``, ``*_dof`` into ``data.qvel``, ``*_ctrl`` into ``data.ctrl``.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from domain.errors import BadInputError
from robots.profiles import SimProfile
from robots.sim.world.mjcf_robots import prefix

IntArray = NDArray[np.int64]
_OBJ = mujoco.mjtObj


def _id(model: mujoco.MjModel, kind: mujoco.mjtObj, name: str) -> int:
    i = int(mujoco.mj_name2id(model, kind, name))
    if i < 0:
        raise BadInputError(f"the scene has no {kind.name[6:].lower()} named {name!r}")
    return i


def _joints(model: mujoco.MjModel, names: list[str]) -> tuple[IntArray, IntArray, IntArray]:
    ids = [_id(model, _OBJ.mjOBJ_JOINT, n) for n in names]
    qpos = np.array([model.jnt_qposadr[i] for i in ids], dtype=np.int64)
    dof = np.array([model.jnt_dofadr[i] for i in ids], dtype=np.int64)
    return np.array(ids, dtype=np.int64), qpos, dof


def _actuators(model: mujoco.MjModel, names: list[str]) -> IntArray:
    return np.array([_id(model, _OBJ.mjOBJ_ACTUATOR, n) for n in names], dtype=np.int64)


def _subtree(model: mujoco.MjModel, root: int) -> IntArray:
    """Body ids of ``root`` and all its descendants."""
    out = [root]
    for b in range(root + 1, model.nbody):
        if int(model.body_parentid[b]) in out:
            out.append(b)
    return np.array(out, dtype=np.int64)


@dataclass(frozen=True)
class RobotHandle:
    """One robot in a compiled scene. Names in ``profile`` are unprefixed; ``prefix`` maps them.

    body_ids: every body of the robot; arm_body_ids: the arm from its root body down (gripper
    and fingers included); gripper_body_ids: the gripper body and its fingers; geom_ids: every
    geom of the robot (visual ones included).
    """

    robot_id: str
    profile: SimProfile
    prefix: str
    base_joint_ids: IntArray
    base_qpos: IntArray  # (3,) x, y, yaw
    base_dof: IntArray  # (3,)
    base_ctrl: IntArray  # (3,) world-frame vx, vy [m/s], yaw rate [rad/s]
    arm_joint_ids: IntArray
    arm_qpos: IntArray  # (n_arm,)
    arm_dof: IntArray
    arm_ctrl: IntArray  # position servos
    arm_vel_ctrl: IntArray  # velocity servos (feed-forward)
    gripper_qpos: IntArray  # (2,)
    gripper_dof: IntArray
    gripper_ctrl: int  # target gap [m]; its forcerange is the grip force [N]
    extra_qpos: IntArray  # torso / head
    extra_ctrl: IntArray
    tool_site: int
    ft_site: int
    camera: int
    wrist_camera: int
    ft_force_adr: int  # sensordata[adr : adr + 3], force on the gripper side [N] in the site frame
    ft_torque_adr: int
    base_body: int
    body_ids: IntArray
    arm_body_ids: IntArray
    gripper_body_ids: IntArray
    geom_ids: IntArray

    def name(self, local: str) -> str:
        """The scene name of one of the robot's elements."""
        return self.prefix + local


def make_handle(model: mujoco.MjModel, robot_id: str, profile: SimProfile) -> RobotHandle:
    """Look up every index of ``robot_id``'s elements in the compiled ``model``."""
    p = prefix(robot_id)

    def names(local: tuple[str, ...]) -> list[str]:
        return [p + n for n in local]

    base_ids, base_qpos, base_dof = _joints(model, names(profile.base_joints))
    arm_ids, arm_qpos, arm_dof = _joints(model, names(profile.arm_joints))
    _, grip_qpos, grip_dof = _joints(model, names(profile.gripper_joints))
    _, extra_qpos, _ = _joints(model, names(profile.extra_joints))
    base_body = _id(model, _OBJ.mjOBJ_BODY, p + profile.base_body)
    bodies = _subtree(model, base_body)
    sensor_force = _id(model, _OBJ.mjOBJ_SENSOR, p + profile.ft_force_sensor)
    sensor_torque = _id(model, _OBJ.mjOBJ_SENSOR, p + profile.ft_torque_sensor)
    return RobotHandle(
        robot_id=robot_id,
        profile=profile,
        prefix=p,
        base_joint_ids=base_ids,
        base_qpos=base_qpos,
        base_dof=base_dof,
        base_ctrl=_actuators(model, names(profile.base_actuators)),
        arm_joint_ids=arm_ids,
        arm_qpos=arm_qpos,
        arm_dof=arm_dof,
        arm_ctrl=_actuators(model, names(profile.arm_actuators)),
        arm_vel_ctrl=_actuators(model, names(profile.arm_velocity_actuators)),
        gripper_qpos=grip_qpos,
        gripper_dof=grip_dof,
        gripper_ctrl=int(_actuators(model, [p + profile.gripper_actuator])[0]),
        extra_qpos=extra_qpos,
        extra_ctrl=_actuators(model, names(profile.extra_actuators)),
        tool_site=_id(model, _OBJ.mjOBJ_SITE, p + profile.tool_site),
        ft_site=_id(model, _OBJ.mjOBJ_SITE, p + profile.ft_site),
        camera=_id(model, _OBJ.mjOBJ_CAMERA, p + profile.camera),
        wrist_camera=_id(model, _OBJ.mjOBJ_CAMERA, p + profile.wrist_camera),
        ft_force_adr=int(model.sensor_adr[sensor_force]),
        ft_torque_adr=int(model.sensor_adr[sensor_torque]),
        base_body=base_body,
        body_ids=bodies,
        arm_body_ids=_subtree(model, _id(model, _OBJ.mjOBJ_BODY, p + profile.arm_root_body)),
        gripper_body_ids=_subtree(model, _id(model, _OBJ.mjOBJ_BODY, p + profile.gripper_body)),
        geom_ids=np.array(
            [g for g in range(model.ngeom) if int(model.geom_bodyid[g]) in set(bodies.tolist())],
            dtype=np.int64,
        ),
    )
