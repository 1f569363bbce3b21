"""The base controller's speed laws, and how long they take: one law for the driver
(:mod:`robots.sim.base.drive`) and the route estimates (:mod:`robots.sim.base.routes`).

Commands are rate-limited by the profile's accelerations every control period of
:data:`CONTROL_DT` [s]. Forward: the forward cap, a braking curve at 80 % of the acceleration
limit and a proportional tail (2 /s) near the end of a leg. In place: a proportional yaw rate
(2 /s) within the yaw cap, never slower than :data:`MIN_TURN_RATE`. No MuJoCo here (the
planner imports it); the base servos track their commands within a few milliseconds, so the
times below integrate the commands.
"""

from __future__ import annotations

import math

from robots.profiles import BaseLimits

SUBSTEPS = 10  # physics steps per control period
CONTROL_DT = 0.02  # [s] SUBSTEPS x the scene's 2 ms timestep (tests check it)
BRAKE = 0.8  # share of the acceleration limit used to brake towards a leg's end
TAIL_GAIN = 2.0  # [1/s] proportional speed near a leg's end
TURN_GAIN = 2.0  # [1/s] proportional yaw rate in place
MIN_TURN_RATE = 0.02  # [rad/s]
TURN_START, TURN_STOP = 0.6, 0.12  # |bearing| [rad] at which to start / stop turning in place
END_TOL, END_TOL_STOP, END_TOL_FINAL = 0.05, 0.02, 0.003  # [m] a leg ends this near its end:
# through a mild bend, stopping to turn at a sharp one, docking on the final leg
ALIGN_TOL = 0.03  # [rad] a differential base faces along the final leg before driving it
SETTLE_YAW_TOL = 0.003  # [rad] heading tolerance of the settling on the goal
MAX_STEPS = 100_000  # integration guard (2000 s of control periods)


def forward_speed(remaining: float, bearing: float, final: bool, lim: BaseLimits) -> float:
    """Target forward speed [m/s] with ``remaining`` [m] of a leg to go and the lookahead point
    at ``bearing`` [rad]; on a ``final`` leg it may creep slower (1 cm/s, else 3 cm/s)."""
    v = min(
        lim.forward, math.sqrt(2.0 * BRAKE * lim.accel * remaining), TAIL_GAIN * remaining + 0.01
    )
    v *= max(0.3, math.cos(bearing))
    return max(v, 0.01 if final else 0.03)


def turn_rate(err: float, lim: BaseLimits) -> float:
    """Target yaw rate [rad/s] to turn in place through the heading error ``err`` [rad]."""
    w = min(max(TURN_GAIN * err, -lim.yaw_rate), lim.yaw_rate)
    return math.copysign(max(abs(w), MIN_TURN_RATE), err)


def leg_time(length: float, end_tol: float, final: bool, lim: BaseLimits) -> float:
    """Seconds [s] the driver takes along a straight leg of ``length`` [m] from rest until
    ``end_tol`` [m] before its end (the forward law, rate-limited each control period)."""
    s, v, t, dv = 0.0, 0.0, 0.0, lim.accel * CONTROL_DT
    for _ in range(MAX_STEPS):
        remaining = length - s
        if remaining < end_tol:
            break
        target = forward_speed(remaining, 0.0, final, lim)
        v += min(max(target - v, -dv), dv)
        s += v * CONTROL_DT
        t += CONTROL_DT
    return t


def turn_time(angle: float, tol: float, lim: BaseLimits) -> float:
    """Seconds [s] the driver takes to turn in place through ``angle`` [rad] until within
    ``tol`` [rad] (the yaw law, rate-limited each control period)."""
    err, w, t, dw = abs(angle), 0.0, 0.0, lim.yaw_accel * CONTROL_DT
    for _ in range(MAX_STEPS):
        if err < tol:
            break
        target = turn_rate(err, lim)
        w += min(max(target - w, -dw), dw)
        err -= w * CONTROL_DT
        t += CONTROL_DT
    return t
