"""Parallel gripper: open to a width, close with a force limit, and sense its state.

The gripper is one position actuator on a transmission whose length is the fingertip gap
(a fixed tendon over the two finger slides in both robot models). Force-limited closing uses
the position servo as a force source: every step the target is set ``force / kp`` inside the
measured gap, so the servo pushes the fingers together with ``force`` [N] until they stop on
the object or at their minimum (then the target stays there, holding with that force).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from robots.sim.tracking import Stepper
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

    @staticmethod
    def from_names(
        model: mujoco.MjModel,
        actuator: str,
        left_geoms: Sequence[str],
        right_geoms: Sequence[str],
        robot_bodies: Sequence[int],
        width_range: tuple[float, float] | None = None,
    ) -> GripperIO:
        """Resolve names; the width range defaults to the actuator's ctrlrange."""
        a = model.actuator(actuator).id
        lo, hi = width_range if width_range else tuple(model.actuator_ctrlrange[a])
        return GripperIO(
            a,
            float(lo),
            float(hi),
            frozenset(model.geom(g).id for g in left_geoms),
            frozenset(model.geom(g).id for g in right_geoms),
            frozenset(int(b) for b in robot_bodies),
        )

    def width(self, data: mujoco.MjData) -> float:
        """Measured fingertip gap [m]."""
        return float(data.actuator_length[self.actuator])

    def kp(self, model: mujoco.MjModel) -> float:
        """Position gain [N/m] of the gripper servo."""
        return float(model.actuator_gainprm[self.actuator, 0])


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
    force: float | None,
    target: float,
) -> None:
    """Step until the fingers stop (still for 0.1 s), reach ``target`` or time out."""
    dt = model.opt.timestep
    t0, still, last = data.time, 0.0, grip.width(data)
    kp = grip.kp(model)
    while data.time - t0 < timeout_s:
        if force is not None:
            data.ctrl[grip.actuator] = max(grip.width(data) - force / kp, grip.min_width)
        step()
        w = grip.width(data)
        still = still + dt if abs(w - last) < 2e-3 * dt else 0.0
        last = w
        if still >= 0.1 or (force is None and abs(w - target) < 5e-4):
            return


def open_gripper(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    grip: GripperIO,
    step: Stepper,
    width: float | None = None,
    timeout_s: float = 3.0,
) -> GripperState:
    """Open to ``width`` [m] (clamped to the range; fully when None)."""
    target = (
        grip.max_width if width is None else float(np.clip(width, grip.min_width, grip.max_width))
    )
    data.ctrl[grip.actuator] = target
    _settle(model, data, grip, step, timeout_s, None, target)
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
    _settle(model, data, grip, step, timeout_s, force, grip.min_width)
    data.ctrl[grip.actuator] = max(grip.width(data) - force / grip.kp(model), grip.min_width)
    return state(model, data, grip)


def finger_positions(data: mujoco.MjData, geoms: Sequence[int]) -> NDArray[np.float64]:
    """World positions (g, 3) of finger geoms (for diagnostics and tests)."""
    return data.geom_xpos[list(geoms)].copy()
