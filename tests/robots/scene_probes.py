"""Test-only reads and writes of a Scene's MuJoCo state (set-up and measurements no primitive needs)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from robots.sim.world.scene import Scene, apply_posture


def base_velocity(scene: Scene, robot_id: str) -> NDArray[np.float64]:
    """(forward, sideways, yaw rate) of the base in its own frame [m/s, m/s, rad/s]."""
    h = scene.robot(robot_id)
    vx, vy, w = scene.data.qvel[h.base_dof]
    yaw = float(scene.data.qpos[h.base_qpos[2]])
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([c * vx + s * vy, -s * vx + c * vy, w])


def wrist_force(scene: Scene, robot_id: str) -> NDArray[np.float64]:
    """Force [N] measured at the wrist F/T site, in the site frame."""
    h = scene.robot(robot_id)
    return np.array(scene.data.sensordata[h.ft_force_adr : h.ft_force_adr + 3])


def gripper_width(scene: Scene, robot_id: str) -> float:
    """Fingertip gap [m] from the finger joints."""
    h = scene.robot(robot_id)
    ql, qr = scene.data.qpos[h.gripper_qpos]
    return h.profile.gripper.width_from_joints(float(ql), float(qr))


def set_arm_joints(scene: Scene, robot_id: str, q: NDArray[np.float64] | tuple[float, ...]) -> None:
    """Set arm joints [rad] and hold them there (position ctrl = q, velocities zero)."""
    h = scene.robot(robot_id)
    scene.data.qpos[h.arm_qpos] = q
    scene.data.qvel[h.arm_dof] = 0.0
    scene.data.ctrl[h.arm_ctrl] = q
    scene.data.ctrl[h.arm_vel_ctrl] = 0.0
    scene.forward()


def set_posture(scene: Scene, robot_id: str, name: str) -> None:
    """Put the robot in a named posture of its profile (arm, torso, head), instantly."""
    apply_posture(scene.model, scene.data, scene.robot(robot_id), name)
    scene.forward()
