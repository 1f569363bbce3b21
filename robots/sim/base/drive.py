"""The base controller: pure pursuit along legs, turning in place, settling on a goal.

Commands are body-frame (forward v [m/s], sideways vs [m/s], yaw rate w [rad/s]), rate-limited by
the profile's accelerations and capped by its speeds; a differential base always gets vs = 0.
Every physics step turns the command into the world-frame velocity servo targets using the
current heading, so the base moves exactly along its heading.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property

import mujoco
import numpy as np
from numpy.typing import NDArray

from domain.errors import SkillplanError
from domain.world.pose import Pose
from robots.sim.base.obstacles import crossing, first_in_way, heading_to
from robots.sim.base.speed import (
    ALIGN_TOL,
    END_TOL,
    END_TOL_FINAL,
    END_TOL_STOP,
    SETTLE_YAW_TOL,
    SUBSTEPS,
    TURN_START,
    TURN_STOP,
    forward_speed,
    turn_rate,
)
from robots.sim.world.handles import RobotHandle
from robots.sim.world.scene import Scene

LOOKAHEAD = 0.45  # pure pursuit lookahead [m] while travelling
LOOKAHEAD_FINAL = 0.25  # on the final approach leg [m]
WATCH_EVERY = 10  # control periods between checks of the way ahead
WATCH_AHEAD = 1.5  # [m] of path watched for unmapped things
WATCH_MARGIN = 0.05  # [m]
CROSS_HORIZON_S = 2.5  # [s] ahead in time watched for another robot driving across the way
CROSS_STEP_S = 0.25  # [s]
CROSS_MARGIN = 0.15  # [m]: the prediction is rough (the other's velocity held)
CROSS_SPEED = 0.5  # of the forward cap: the speed assumed for itself when slower (turning, waiting)
STALL_S = 4.0  # no progress for this long [s] means blocked
SHORTCUT_EVERY = 5  # way-ahead checks between looks for a shorter way (see Driver.shortcut)


class Blocked(SkillplanError):
    """Something not on the map is in the way (internal to navigation); ``thing``: its name
    when it was seen ahead (a robot, an object), "" when the robot touched something;
    ``touched``: the robot it touched, by id ("" when none)."""

    def __init__(self, message: str, thing: str = "", touched: str = "") -> None:
        super().__init__(message)
        self.thing = thing
        self.touched = touched
        self.remaining: list[Leg] = []  # set by navigation: the legs still to drive


class TimedOut(SkillplanError):
    """The navigation time budget ran out (internal to navigation)."""


class Interrupted(TimedOut):
    """The caller's ``until`` came true: stop here (internal to navigation)."""


class Shortcut(SkillplanError):
    """A shorter way to the goal is free now (internal to navigation): its ``legs``."""

    def __init__(self, legs: list[Leg]) -> None:
        super().__init__("a shorter way is free now")
        self.legs = legs


@dataclass(frozen=True)
class Leg:
    """A polyline ``points`` (k, 2) [m] driven forwards (sign +1) or in reverse (-1).

    final: the precise last leg onto the goal; stop: it ends at a sharp bend, where the base
    stops (within ``END_TOL_STOP``) to turn in place; depart: the leg out of a start pose, which may
    begin in contact with what the base stopped against (it drives away from it)."""

    points: NDArray[np.float64]
    sign: float
    final: bool
    stop: bool = False
    depart: bool = False

    @cached_property
    def lengths(self) -> NDArray[np.float64]:
        """Cumulative arc length [m] at each vertex, (k,)."""
        seg = np.linalg.norm(np.diff(self.points, axis=0), axis=1)
        return np.concatenate([[0.0], np.cumsum(seg)])

    def at(self, s: float) -> NDArray[np.float64]:
        """The point at arc length ``s`` [m]; beyond the end, along the last segment."""
        cum = self.lengths
        i = int(np.clip(np.searchsorted(cum, s) - 1, 0, len(cum) - 2))
        a, b = self.points[i], self.points[i + 1]
        seg = max(float(cum[i + 1] - cum[i]), 1e-9)
        return a + (b - a) * (s - cum[i]) / seg

    def pose(self, s: float) -> Pose:
        """The base pose at arc length ``s`` [m]: there, heading the way the base faces while
        it drives the leg (along it, or against it in reverse), from the 5 cm before ``s``."""
        q, p = self.at(s - 0.05), self.at(s)
        heading = heading_to(q, p) if self.sign > 0 else heading_to(p, q)
        return Pose.from_xyz_yaw(float(p[0]), float(p[1]), 0.0, heading)

    def project(self, p: NDArray[np.float64]) -> tuple[float, float]:
        """(arc length [m], signed cross-track error [m], left positive) of point p."""
        cum = self.lengths
        best = (math.inf, 0.0, 0.0)
        for i in range(len(self.points) - 1):
            a, b = self.points[i], self.points[i + 1]
            d = b - a
            n2 = max(float(d @ d), 1e-12)
            t = float(np.clip((p - a) @ d / n2, 0.0, 1.0))
            q = a + t * d
            dist = float(np.linalg.norm(p - q))
            if dist < best[0]:
                cross = float(d[0] * (p - a)[1] - d[1] * (p - a)[0]) / math.sqrt(n2)
                best = (dist, float(cum[i] + t * math.sqrt(n2)), cross)
        return best[1], best[2]


def timed_way(legs: list[Leg], s: float, speed: float) -> list[tuple[float, Pose]]:
    """(seconds from now, base pose) along ``legs`` from ``s`` [m] into the first one, at
    ``speed`` [m/s], every ``CROSS_STEP_S`` up to ``CROSS_HORIZON_S`` (standing at the end of
    the last leg once there)."""
    out = []
    for k in range(1, round(CROSS_HORIZON_S / CROSS_STEP_S) + 1):
        t = k * CROSS_STEP_S
        a, i = s + speed * t, 0
        while i < len(legs) - 1 and a > float(legs[i].lengths[-1]):
            a -= float(legs[i].lengths[-1])
            i += 1
        leg = legs[i]
        out.append((t, leg.pose(max(min(a, float(leg.lengths[-1])), 0.05))))
    return out


class Driver:
    """Drives one robot's base, stepping the scene, until a deadline [s of sim time]."""

    def __init__(
        self,
        scene: Scene,
        handle: RobotHandle,
        deadline: float,
        on_step: Callable[[mujoco.MjModel, mujoco.MjData], None] | None,
        until: Callable[[], bool] | None = None,
    ) -> None:
        self.scene, self.h, self.deadline, self.on_step = scene, handle, deadline, on_step
        self.until = until
        # asked on the way (not on a departure or final leg): the legs of a shorter way, if any
        self.shortcut: Callable[[Driver], list[Leg] | None] | None = None
        self.route: list[Leg] = []  # the legs being driven (set by the navigation)
        self.leg_s = (0, 0.0)  # the leg followed now (index in ``route``) and how far along [m]
        self.limits = handle.profile.base_limits
        self.holonomic = handle.profile.holonomic
        self.cmd = np.zeros(3)
        self.dt = SUBSTEPS * float(scene.model.opt.timestep)
        self.ticks = 0
        self._base_geoms = self._collision_geoms()
        self._own = frozenset(int(g) for g in handle.geom_ids)
        self._touching: frozenset[int] = frozenset()  # contacts tolerated on a departure leg
        self._progress = (scene.time, scene.base_pose(handle.robot_id))

    def pose(self) -> Pose:
        return self.scene.base_pose(self.h.robot_id)

    # low level ------------------------------------------------------------------------------
    def _collision_geoms(self) -> frozenset[int]:
        """The robot's collision geoms that must touch nothing while driving: all but the
        gripper (it may hold an object) and the platform plate (objects rest on it)."""
        m = self.scene.model
        gripper = {int(b) for b in self.h.gripper_body_ids}
        out = set()
        for g in (int(g) for g in self.h.geom_ids):
            if m.geom_contype[g] == 0 or int(m.geom_bodyid[g]) in gripper:
                continue
            if not m.geom(g).name.startswith(self.h.prefix + "platform:"):
                out.add(g)
        return frozenset(out)

    def drive(self, v: float, vs: float, w: float) -> None:
        """One control period with target command (v, vs, w), rate-limited and capped."""
        lim = self.limits
        target = np.array(
            [
                np.clip(v, -lim.forward, lim.forward),
                np.clip(vs, -lim.sideways, lim.sideways) if self.holonomic else 0.0,
                np.clip(w, -lim.yaw_rate, lim.yaw_rate),
            ]
        )
        step = np.array([lim.accel, lim.accel, lim.yaw_accel]) * self.dt
        self.cmd = self.cmd + np.clip(target - self.cmd, -step, step)
        d, m = self.scene.data, self.scene.model
        for _ in range(SUBSTEPS):
            yaw = float(d.qpos[self.h.base_qpos[2]])
            c, s = math.cos(yaw), math.sin(yaw)
            v_f, v_s, w_z = self.cmd
            d.ctrl[self.h.base_ctrl] = [c * v_f - s * v_s, s * v_f + c * v_s, w_z]
            if self.scene.in_lockstep(self.h.robot_id):  # the dispatcher steps the physics
                self.scene.lockstep.tick(self.h.robot_id)  # type: ignore[union-attr]
                continue
            mujoco.mj_step(m, d)
            if self.on_step is not None:
                self.on_step(m, d)
        self.ticks += 1
        if self.scene.time > self.deadline:
            raise TimedOut("navigation time budget used up")
        if self.until is not None and self.until():
            raise Interrupted("stopped on the way: the caller's condition came true")
        self._check_contacts()

    def stop(self) -> None:
        """Brake to standstill within the acceleration limits, then hold zero velocity."""
        for _ in range(200):
            if not np.any(self.cmd):
                break
            try:
                self.drive(0.0, 0.0, 0.0)
            except (TimedOut, Blocked):
                continue
        self.scene.data.ctrl[self.h.base_ctrl] = 0.0

    def _contacts(self) -> list[tuple[int, int]]:
        """(own geom, other geom) of every contact of the base with something else now."""
        d, out = self.scene.data, []
        for i in range(d.ncon):
            g1, g2 = int(d.contact[i].geom1), int(d.contact[i].geom2)
            for mine, other in ((g1, g2), (g2, g1)):
                if mine in self._base_geoms and other not in self._own:
                    out.append((mine, other))
        return out

    def _check_contacts(self) -> None:
        for mine, other in self._contacts():
            if other in self._touching:
                continue
            m = self.scene.model
            name = m.geom(other).name or m.body(int(m.geom_bodyid[other])).name
            part = m.body(int(m.geom_bodyid[mine])).name.removeprefix(self.h.prefix)
            body = int(m.geom_bodyid[other])
            robots = self.scene.robots.values()
            robot = next((r.robot_id for r in robots if body in r.body_ids), "")
            raise Blocked(f"the robot ({part}) touches {name!r}", touched=robot)

    # watching ------------------------------------------------------------------------------
    def _watch(self, leg: Leg, s: float) -> None:
        if self.ticks % WATCH_EVERY:
            return
        now = self.pose()
        poses = [now]
        total = float(leg.lengths[-1])
        for k in range(1, int(WATCH_AHEAD / 0.15) + 1):
            poses.append(leg.pose(min(s + 0.15 * k, total)))
        hit = first_in_way(self.scene, self.h.robot_id, poses, WATCH_MARGIN)
        if hit is not None:
            where = f"({hit[1][0]:.2f}, {hit[1][1]:.2f})"
            raise Blocked(f"{hit[0]!r} is in the way at {where}", thing=hit[0])
        if not leg.depart:
            timed = timed_way([leg], s, self.speed_ahead())
            other = crossing(self.scene, self.h.robot_id, timed, CROSS_MARGIN)
            if other is not None:
                raise Blocked(f"{other!r} is about to cross the way", thing=other)
        t0, p0 = self._progress
        if now.distance(p0) > 0.05 or abs(math.remainder(now.yaw - p0.yaw, 2 * math.pi)) > 0.1:
            self._progress = (self.scene.time, now)
        elif self.scene.time - t0 > STALL_S:
            raise Blocked(f"no progress for {STALL_S:.0f} s")
        if leg.final or leg.depart or self.shortcut is None:
            return
        if self.ticks % (WATCH_EVERY * SHORTCUT_EVERY) == 0:
            self.leg_s = (self.leg_s[0], s)
            legs = self.shortcut(self)
            if legs is not None:
                raise Shortcut(legs)

    def speed_ahead(self) -> float:
        """The forward speed [m/s] its way ahead is timed with: the present one, at least
        ``CROSS_SPEED`` of the cap (it is about to drive on)."""
        return max(abs(float(self.cmd[0])), CROSS_SPEED * self.limits.forward)

    # behaviours ----------------------------------------------------------------------------
    def follow(self, leg: Leg) -> None:
        """Pure pursuit along ``leg`` until its end (within 3 mm on a final leg, ``END_TOL_STOP``
        before a sharp bend, else 5 cm)."""
        self._progress = (self.scene.time, self.pose())
        self._touching = frozenset(o for _, o in self._contacts()) if leg.depart else frozenset()
        try:
            self._pursue(leg)
        finally:
            self._touching = frozenset()

    def _pursue(self, leg: Leg) -> None:
        total = float(leg.lengths[-1])
        lookahead = LOOKAHEAD_FINAL if leg.final else LOOKAHEAD
        end_tol = END_TOL_FINAL if leg.final else END_TOL_STOP if leg.stop else END_TOL
        turning = False
        if leg.final and not self.holonomic:
            self._align(leg)
        while True:
            pose = self.pose()
            s, cross = leg.project(pose.t[:2])
            remaining = total - s
            if remaining < end_tol:
                return
            self._watch(leg, s)
            target = leg.at(s + lookahead)
            local = pose.inverse().apply((float(target[0]), float(target[1]), 0.0))
            lx, ly = leg.sign * local[0], leg.sign * local[1]
            bearing = math.atan2(ly, lx)
            turning = abs(bearing) > (TURN_STOP if turning else TURN_START)
            if turning:
                self.drive(0.0, 0.0, self._turn_rate(bearing))
                continue
            v = self._speed(remaining, bearing, leg.final)
            w = v * 2.0 * math.sin(bearing) / max(math.hypot(lx, ly), 1e-3)
            vs = -1.5 * cross if self.holonomic and leg.final else 0.0
            self.drive(leg.sign * v, vs, w)

    def _align(self, leg: Leg, tol: float = ALIGN_TOL) -> None:
        """Turn in place to face along a straight final leg before driving it (a differential
        base that enters a docking leg at an angle would sweep its corners into the table)."""
        end = leg.points[-1]
        while True:
            pose = self.pose()
            local = pose.inverse().apply((float(end[0]), float(end[1]), 0.0))
            if math.hypot(local[0], local[1]) < 0.02:
                return
            bearing = math.atan2(leg.sign * local[1], leg.sign * local[0])
            if abs(bearing) < tol:
                return
            self._watch(leg, 0.0)
            self.drive(0.0, 0.0, self._turn_rate(bearing))

    def _speed(self, remaining: float, bearing: float, final: bool) -> float:
        return forward_speed(remaining, bearing, final, self.limits)

    def _turn_rate(self, err: float) -> float:
        return turn_rate(err, self.limits)

    def settle(self, goal: Pose, pos_tol: float, max_s: float = 10.0) -> None:
        """Fine alignment on ``goal``: turn in place (differential) or planar P control."""
        t_end = self.scene.time + max_s
        while self.scene.time < t_end:
            pose = self.pose()
            local = pose.inverse().apply(goal.t)
            eyaw = math.remainder(goal.yaw - pose.yaw, 2 * math.pi)
            close = math.hypot(local[0], local[1]) < pos_tol or not self.holonomic
            if close and abs(eyaw) < SETTLE_YAW_TOL:
                return
            if self.holonomic:
                self.drive(1.5 * local[0], 1.5 * local[1], 2.0 * eyaw)
            else:
                self.drive(0.0, 0.0, self._turn_rate(eyaw))
