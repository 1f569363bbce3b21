"""Aiming a robot's main camera at a point: the hinge joints that carry the camera (a pan/tilt
head), solved so that the point lies on the camera's optical axis.

The joints are found in the model, not named: every hinge between the camera's body and the
robot's base that is one of the robot's extra (non-arm) joints with a position servo. The PR2's
head camera has two (head pan, head tilt); the Little Helper's mast camera is fixed to the base
and has none, so aiming it changes nothing.

The solve is a damped Gauss-Newton iteration on the point's bearing in the camera frame
(horizontal and vertical angle off the optical axis, the camera looking along its -z axis),
with a finite-difference Jacobian and the joint ranges as bounds; it works on a private
``MjData`` and never touches the simulation.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from robots.sim.world.handles import RobotHandle

IntArray = NDArray[np.int64]
TOLERANCE = 1e-3  # [rad] bearing off the optical axis at which the aim counts as done
FD_STEP = 1e-4  # [rad] finite-difference step of the Jacobian


@dataclass(frozen=True)
class Gaze:
    """The joints that turn a camera: qpos addresses (k,), their position actuators (k,) and
    joint ranges (k, 2) [rad]; k = 0 for a fixed camera."""

    camera: int
    qadr: IntArray
    ctrl: IntArray
    ranges: NDArray[np.float64]

    @property
    def fixed(self) -> bool:
        return len(self.qadr) == 0


def camera_gaze(model: mujoco.MjModel, handle: RobotHandle) -> Gaze:
    """The hinges that carry the robot's main camera, base side last."""
    servo = {int(q): int(c) for q, c in zip(handle.extra_qpos, handle.extra_ctrl, strict=True)}
    qadr, ctrl, ranges = [], [], []
    body = int(model.cam_bodyid[handle.camera])
    while body not in (handle.base_body, 0):
        first, count = int(model.body_jntadr[body]), int(model.body_jntnum[body])
        for j in range(first, first + count):
            adr = int(model.jnt_qposadr[j])
            if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE and adr in servo:
                qadr.append(adr)
                ctrl.append(servo[adr])
                ranges.append(model.jnt_range[j].copy())
        body = int(model.body_parentid[body])
    return Gaze(
        handle.camera,
        np.array(qadr, dtype=np.int64),
        np.array(ctrl, dtype=np.int64),
        np.array(ranges, dtype=float).reshape(-1, 2),
    )


def bearing(data: mujoco.MjData, camera: int, point: NDArray[np.float64]) -> NDArray[np.float64]:
    """The point's horizontal and vertical angle (2,) [rad] off the camera's optical axis
    (kinematics of ``data`` must be current)."""
    r = data.cam_xmat[camera].reshape(3, 3)
    x, y, z = r.T @ (np.asarray(point, float) - data.cam_xpos[camera])
    return np.array([np.arctan2(x, -z), np.arctan2(y, -z)])


def aim(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    gaze: Gaze,
    point: NDArray[np.float64],
    iters: int = 12,
) -> NDArray[np.float64]:
    """Joint values (k,) [rad] within their ranges that point the camera at ``point`` (3,)
    (world), as close as the ranges allow. ``data`` is a scratch copy: its qpos holds the
    robot's pose (base, torso) and the start of the search, and is left at the solution with
    its kinematics (and cameras) computed."""
    q = data.qpos[gaze.qadr].copy()
    if gaze.fixed:
        _error(model, data, gaze, q, point)  # the kinematics of data, current
        return q
    lo, hi = gaze.ranges[:, 0], gaze.ranges[:, 1]
    for _ in range(iters):
        e = _error(model, data, gaze, q, point)
        if np.max(np.abs(e)) < TOLERANCE:
            break
        jac = np.empty((2, len(q)))
        for i in range(len(q)):
            dq = q.copy()
            dq[i] += FD_STEP
            jac[:, i] = (_error(model, data, gaze, dq, point) - e) / FD_STEP
        step = np.linalg.lstsq(jac, -e, rcond=None)[0]
        q = np.clip(q + np.clip(step, -1.0, 1.0), lo, hi)  # at most 1 rad per iteration
    _error(model, data, gaze, q, point)  # leave data at the solution
    return q


def _error(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    gaze: Gaze,
    q: NDArray[np.float64],
    point: NDArray[np.float64],
) -> NDArray[np.float64]:
    data.qpos[gaze.qadr] = q
    mujoco.mj_kinematics(model, data)
    mujoco.mj_camlight(model, data)
    return bearing(data, gaze.camera, point)
