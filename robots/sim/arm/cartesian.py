"""TFF-style Cartesian motion of the tool: a velocity along a direction until a stop criterion.

Like the paper's TFF primitive, this is a layer over the joint position controllers, not a
real-time force controller. Every control period the tool reference advances by
``speed * period`` along the direction (orientation held at its start value); one
differential-IK step (mink) turns it into a joint reference for the position actuators; the
physics steps in between. Stop criteria, checked every physics step on the measured state:

* distance: travelled ``max_distance`` [m] along the direction (measured tool position);
* contact: the wrist force along the motion (against it), tared at the start, reaches
  ``stop_force`` [N] (mean of the last ``force_window`` samples);
* stalled: the tool's speed along the direction falls under ``stop_speed`` [m/s] after the
  motion had time to start (``grace_s``);
* timeout; no_ik: the IK step cannot follow the reference (off by more than ``ik_tol`` [m]).

On contact or stall the joint reference is reset to the measured joints, so the arm stops
pushing; on distance the arm holds the last reference.

Force mode (``press_force`` [N] set): the reference advances at an admittance rate,
``admittance * (press_force - force)`` clipped to +-``speed``, so the tool moves until it presses
with ``press_force`` along the direction; it stops with ``contact`` once the force has stayed
within ``press_tol`` (relative) of the target for ``press_hold_s``, and keeps pressing.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

from domain.world.pose import Pose
from robots.sim.arm.ik import IKSolver
from robots.sim.arm.tracking import ArmIO, Stepper
from skills.primitives import CartesianResult, StopReason


@dataclass(frozen=True)
class WristSensor:
    """A wrist F/T sensor: its force sensor's address in sensordata and the site it is
    expressed in (MuJoCo's force sensor reports the force on the child in the site frame)."""

    force_adr: int
    site: int

    @staticmethod
    def from_names(model: mujoco.MjModel, force_sensor: str) -> WristSensor:
        s = model.sensor(force_sensor)
        return WristSensor(int(model.sensor_adr[s.id]), int(model.sensor_objid[s.id]))

    def world_force(self, data: mujoco.MjData) -> NDArray[np.float64]:
        """The reading rotated into the world frame, shape (3,) [N]."""
        f = data.sensordata[self.force_adr : self.force_adr + 3]
        return data.site_xmat[self.site].reshape(3, 3) @ f


@dataclass(frozen=True)
class CartesianLimits:
    """Stop criteria and tuning: see the module docstring. Units: m, N, m/s, s."""

    max_distance: float = 0.1
    stop_force: float | None = None
    stop_speed: float | None = None
    timeout_s: float = 5.0
    period_s: float = 0.01
    grace_s: float = 0.3
    ik_tol: float = 0.01
    force_window: int = 5
    tare_s: float = 0.05
    press_force: float | None = None
    admittance: float = 0.002  # [m/s per N]
    press_tol: float = 0.1
    press_hold_s: float = 0.2


def tool_pose(data: mujoco.MjData, site: int) -> Pose:
    """The pose of site ``site`` in the world."""
    return Pose.from_rotation(data.site_xmat[site].reshape(3, 3), data.site_xpos[site])


def tare(data: mujoco.MjData, sensor: WristSensor, step: Stepper, n: int) -> NDArray:
    """Mean world-frame wrist force (3,) [N] over ``n`` steps holding the current command."""
    acc = np.zeros(3)
    for _ in range(max(n, 1)):
        step()
        acc += sensor.world_force(data)
    return acc / max(n, 1)


def cartesian_move(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    arm: ArmIO,
    ik: IKSolver,
    sensor: WristSensor,
    step: Stepper,
    direction: NDArray[np.float64],
    speed: float,
    limits: CartesianLimits,
) -> CartesianResult:
    """Move the tool along ``direction`` (3,) (world, normalised here) at ``speed`` [m/s]."""
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    dt = model.opt.timestep
    site = model.site(ik.site).id
    arm.command(data, arm.q(data))
    f0 = tare(data, sensor, step, int(limits.tare_s / dt))
    start, t0 = tool_pose(data, site), data.time
    q_ref = data.qpos.copy()
    forces: deque[float] = deque(maxlen=limits.force_window)
    per = max(1, round(limits.period_s / dt))
    n, last_p, speed_now, s_ref, held = 0, start.t, speed, 0.0, 0.0
    while True:
        if n % per == 0:
            s_ref = min(s_ref + _rate(limits, speed, forces) * per * dt, limits.max_distance + 0.02)
            target = Pose(tuple(start.t + d * s_ref), start.quat)
            if not _ik_step(ik, q_ref, target, limits.ik_tol):
                return _stop(data, arm, site, StopReason.NO_IK, start, d, forces)
            arm.command(data, q_ref[arm.qadr])
        step()
        n += 1
        p = data.site_xpos[site].copy()
        forces.append(float((sensor.world_force(data) - f0) @ d))
        speed_now = 0.8 * speed_now + 0.2 * float((p - last_p) @ d) / dt
        last_p = p
        held = held + dt if _pressing(limits, forces) else 0.0
        why = _criterion(limits, float((p - start.t) @ d), forces, speed_now, data.time - t0)
        if why is None and limits.press_force is not None and held >= limits.press_hold_s:
            return _stop(data, arm, site, StopReason.CONTACT, start, d, forces, release=False)
        if why is not None:
            return _stop(data, arm, site, why, start, d, forces)


def _rate(lim: CartesianLimits, speed: float, forces: deque[float]) -> float:
    """Reference speed [m/s] along the direction: constant, or the force-mode admittance."""
    if lim.press_force is None:
        return speed
    f = float(np.mean(forces)) if forces else 0.0
    return float(np.clip(lim.admittance * (lim.press_force - f), -speed, speed))


def _pressing(lim: CartesianLimits, forces: deque[float]) -> bool:
    """Force mode: the mean force is within tolerance of the target."""
    if lim.press_force is None or not forces:
        return False
    return abs(float(np.mean(forces)) - lim.press_force) <= lim.press_tol * lim.press_force


def _ik_step(ik: IKSolver, q_ref: NDArray, target: Pose, tol: float) -> bool:
    """One IK QP from ``q_ref`` (nq,) toward ``target``; updates ``q_ref`` in place."""
    ik.config.update(q_ref)
    ik.set_target(target)
    ik.step(1.0)
    q_ref[:] = ik.config.q
    return ik.errors(target)[0] <= tol


def _criterion(
    lim: CartesianLimits, travelled: float, forces: deque[float], speed: float, t: float
) -> StopReason | None:
    if travelled >= lim.max_distance:
        return StopReason.DISTANCE
    full = len(forces) == forces.maxlen
    if lim.stop_force is not None and full and float(np.mean(forces)) >= lim.stop_force:
        return StopReason.CONTACT
    if lim.stop_speed is not None and t >= lim.grace_s and speed < lim.stop_speed:
        return StopReason.STALLED
    if t >= lim.timeout_s:
        return StopReason.TIMEOUT
    return None


def _stop(
    data: mujoco.MjData,
    arm: ArmIO,
    site: int,
    why: StopReason,
    start: Pose,
    d: NDArray,
    forces: deque[float],
    *,
    release: bool = True,
) -> CartesianResult:
    """Stop (release the push unless the distance was reached or ``release`` is False) and
    report."""
    if release and why is not StopReason.DISTANCE:
        arm.command(data, arm.q(data))
    force = float(np.mean(forces)) if forces else 0.0
    return CartesianResult(why, float((data.site_xpos[site] - start.t) @ d), force)
