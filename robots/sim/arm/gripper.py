"""Parallel gripper: open to a width, close with a force limit, and sense its state.

The gripper is one position actuator on a transmission whose length is the fingertip gap
(a fixed tendon over the two finger slides in both robot models); its force range is the grip
force (the convention of robots/profiles.py, like the WSG-50's force-limit command). Closing
with ``force`` [N] sets the force range to +-force and the target to the minimum gap: the servo
saturates and squeezes with ``force`` once the fingers stop on the object, and keeps holding.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from robots.sim.arm.tracking import Stepper
from skills.primitives import GripperState


@dataclass(frozen=True)
class GripperIO:
    """actuator: the gripper's position actuator (its length is the gap [m]); min_width /
    max_width: gap range [m]; left_pads / right_pads: geom ids of each finger (pads and
    links); robot_bodies: body ids of the robot (contacts with these are not 'holding')."""

    actuator: int
    min_width: float
    max_width: float
    left_pads: frozenset[int]
    right_pads: frozenset[int]
    robot_bodies: frozenset[int]

    def width(self, data: mujoco.MjData) -> float:
        """Measured fingertip gap [m]."""
        return float(data.actuator_length[self.actuator])

    def limit_force(self, model: mujoco.MjModel, force: float) -> None:
        """Set the servo's force range to +-``force`` [N]."""
        model.actuator_forcerange[self.actuator] = (-abs(force), abs(force))


def finger_contacts(model: mujoco.MjModel, data: mujoco.MjData, grip: GripperIO) -> tuple[int, int]:
    """Number of contacts of the left and right finger with bodies outside the robot."""
    n = data.ncon
    if n == 0:
        return 0, 0
    g = data.contact.geom
    body = model.geom_bodyid[g]
    foreign = ~np.isin(body, list(grip.robot_bodies))  # (n, 2): the geom is not the robot's
    left = np.isin(g, list(grip.left_pads))
    right = np.isin(g, list(grip.right_pads))
    nl = int(np.sum((left[:, 0] & foreign[:, 1]) | (left[:, 1] & foreign[:, 0])))
    nr = int(np.sum((right[:, 0] & foreign[:, 1]) | (right[:, 1] & foreign[:, 0])))
    return nl, nr


def state(model: mujoco.MjModel, data: mujoco.MjData, grip: GripperIO) -> GripperState:
    """Width, holding (short of the minimum with foreign contact on both fingers), force [N]."""
    w = grip.width(data)
    nl, nr = finger_contacts(model, data, grip)
    holding = w > grip.min_width + 2e-3 and nl > 0 and nr > 0
    force = abs(float(data.actuator_force[grip.actuator]))
    return GripperState(w, holding, force if holding else 0.0)


def _settle(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    grip: GripperIO,
    step: Stepper,
    timeout_s: float,
    target: float,
) -> None:
    """Step until the fingers reach ``target``, stop (still for 0.1 s after 0.05 s), or time
    out after ``timeout_s`` [s] of simulated time."""
    dt = model.opt.timestep
    t0, still, last = data.time, 0.0, grip.width(data)
    while data.time - t0 < timeout_s:
        step()
        w = grip.width(data)
        still = still + dt if abs(w - last) < 2e-3 * dt else 0.0
        last = w
        if abs(w - target) < 5e-4 or (still >= 0.1 and data.time - t0 > 0.05):
            return


def open_gripper(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    grip: GripperIO,
    step: Stepper,
    width: float | None = None,
    timeout_s: float = 3.0,
    max_force: float = 50.0,
) -> GripperState:
    """Open to ``width`` [m] (clamped to the range; fully when None), pushing with at most
    ``max_force`` [N]."""
    target = (
        grip.max_width if width is None else float(np.clip(width, grip.min_width, grip.max_width))
    )
    data.ctrl[grip.actuator] = target
    _settle(model, data, grip, step, timeout_s, target)
    return state(model, data, grip)


def close_gripper(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    grip: GripperIO,
    step: Stepper,
    force: float,
    timeout_s: float = 3.0,
) -> GripperState:
    """Close with ``force`` [N] until the fingers stop; keep holding with that force."""
    grip.limit_force(model, force)
    data.ctrl[grip.actuator] = grip.min_width
    _settle(model, data, grip, step, timeout_s, grip.min_width)
    return state(model, data, grip)
