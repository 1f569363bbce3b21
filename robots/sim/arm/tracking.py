"""Joint trajectories tracked by an arm's position actuators while the physics steps.

An arm is addressed by :class:`ArmIO`: index arrays into qpos, qvel and ctrl. Position
actuators get the joint reference; optional velocity actuators (ctrl = desired joint velocity)
get its derivative as feed-forward. Nothing is teleported: the joints move only under the
actuator forces that :func:`track` commands, one ``step()`` at a time.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import Enum

import mujoco
import numpy as np
from numpy.typing import NDArray

from robots.sim.arm.ik import IKSetupError, joint_dofs
from robots.sim.arm.planner import Trajectory

Stepper = Callable[[], None]  # advance the simulation by one physics step (and its hooks)


@dataclass(frozen=True)
class ArmIO:
    """Where an arm lives in MjData: qpos addresses (k,), dof addresses (k,), position actuator
    ids (k,), velocity actuator ids (k,) or None, and joint velocity limits vmax (k,) [rad/s]."""

    joints: tuple[str, ...]
    qadr: NDArray[np.int64]
    dofs: NDArray[np.int64]
    pos_act: NDArray[np.int64]
    vel_act: NDArray[np.int64] | None
    vmax: NDArray[np.float64]

    @staticmethod
    def from_names(
        model: mujoco.MjModel,
        joints: Sequence[str],
        position_actuators: Sequence[str],
        velocity_actuators: Sequence[str] | None = None,
        vmax: Sequence[float] | None = None,
    ) -> ArmIO:
        """Resolve names; vmax defaults to the velocity actuators' ctrlrange, else 1 rad/s."""
        dofs, qadr = joint_dofs(model, joints)
        pos = _actuator_ids(model, position_actuators)
        vel = _actuator_ids(model, velocity_actuators) if velocity_actuators else None
        if vmax is not None:
            vm = np.asarray(vmax, dtype=float)
        elif vel is not None:
            vm = np.abs(model.actuator_ctrlrange[vel, 1])
        else:
            vm = np.ones(len(joints))
        return ArmIO(tuple(joints), np.array(qadr), np.array(dofs), pos, vel, vm)

    def q(self, data: mujoco.MjData) -> NDArray[np.float64]:
        """Measured joint positions (k,) [rad or m]."""
        return data.qpos[self.qadr].copy()

    def command(
        self, data: mujoco.MjData, q: NDArray[np.float64], qd: NDArray[np.float64] | None = None
    ) -> None:
        """Send a joint reference (k,) and optional velocity feed-forward (k,)."""
        data.ctrl[self.pos_act] = q
        if self.vel_act is not None:
            data.ctrl[self.vel_act] = 0.0 if qd is None else qd


def _actuator_ids(model: mujoco.MjModel, names: Sequence[str]) -> NDArray[np.int64]:
    out = []
    for n in names:
        a = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, n)
        if a < 0:
            raise IKSetupError(f"actuator {n!r} is not in the model")
        out.append(a)
    return np.array(out, dtype=np.int64)


class TrackEnd(Enum):
    """How a tracked motion ended."""

    SETTLED = "settled"  # at the end (within the settle tolerance, or the accept one in time)
    LAGGED = "lagged"  # a joint lagged its reference by more than the abort error
    UNSETTLED = "unsettled"  # did not settle on the end in time
    TIMEOUT = "timeout"  # the time budget ran out
    STOPPED = "stopped"  # the monitor (on_step) stopped it


@dataclass(frozen=True)
class TrackResult:
    """ok: reached the end within ``settle_tol``; max_error: largest joint error along the way
    [rad]; final_error [rad]; duration_s: simulated time used [s]; detail: why it stopped;
    end: how it ended."""

    ok: bool
    max_error: float
    final_error: float
    duration_s: float
    detail: str = ""
    end: TrackEnd = TrackEnd.SETTLED


def track(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    arm: ArmIO,
    traj: Trajectory,
    step: Stepper,
    *,
    timeout_s: float = 10.0,
    abort_error: float = 0.2,
    settle_tol: float = 5e-4,
    accept_tol: float = 0.02,
    settle_s: float = 1.5,
    slow_band: tuple[float, float] = (0.005, 0.02),
    on_step: Callable[[], bool] | None = None,
) -> TrackResult:
    """Follow ``traj`` (from now), then settle on its end: until every joint is within
    ``settle_tol`` [rad] of it, or for at most ``settle_s`` [s], after which an error up to
    ``accept_tol`` [rad] still counts as arrived.

    Error-aware time scaling keeps the arm on the checked path: the trajectory clock runs at
    full rate while the largest joint error is under ``slow_band[0]`` [rad], slows linearly
    and stops at ``slow_band[1]``, so the servos catch up before the reference moves on.

    Aborts when a joint lags its reference by more than ``abort_error`` [rad], when the
    simulated time exceeds ``timeout_s`` [s], or when ``on_step`` returns False; on abort the
    arm holds where it is."""
    t0, dt = data.time, model.opt.timestep
    tau, err, worst, done_at = 0.0, 0.0, 0.0, None
    lo, hi = slow_band
    while True:
        rate = float(np.clip((hi - err) / (hi - lo), 0.0, 1.0))
        ref, nxt = traj.sample(tau), traj.sample(tau + rate * dt)
        arm.command(data, nxt, (nxt - ref) / dt)
        tau += rate * dt
        step()
        err = float(np.max(np.abs(arm.q(data) - nxt)))
        if tau < traj.duration:
            worst = max(worst, err)
        elif done_at is None:
            done_at = data.time - t0
        t = data.time - t0
        end = np.inf if done_at is None else done_at + settle_s
        tols = (settle_tol, accept_tol)
        why = _stop_reason(err, t, done_at is not None, end, timeout_s, abort_error, tols)
        if why is None and on_step is not None and not on_step():
            why = TrackEnd.STOPPED, "stopped by monitor"
        if why is not None:
            break
    final = float(np.max(np.abs(arm.q(data) - traj.waypoints[-1])))
    ok = why[0] is TrackEnd.SETTLED
    if not ok:
        arm.command(data, arm.q(data))
    return TrackResult(ok, worst, final, data.time - t0, why[1], why[0])


def _stop_reason(
    err: float,
    t: float,
    at_end: bool,
    end: float,
    timeout: float,
    abort: float,
    tols: tuple[float, float],
) -> tuple[TrackEnd, str] | None:
    """How tracking ends now, and why in words (None: it goes on)."""
    if err > abort:
        return TrackEnd.LAGGED, f"tracking error {err:.3f} rad over {abort} rad"
    if at_end and err <= tols[0]:
        return TrackEnd.SETTLED, "settled"
    if t >= end:
        if err <= tols[1]:
            return TrackEnd.SETTLED, "settled"
        return TrackEnd.UNSETTLED, f"did not settle: error {err:.3f} rad"
    if t >= timeout:
        return TrackEnd.TIMEOUT, "timeout"
    return None
