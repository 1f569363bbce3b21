"""The base controller: pure pursuit along legs, turning in place, settling on a goal, one
control period per call; what stops the base is a value (:class:`Halt`), never an exception.

Commands are body-frame (forward v [m/s], sideways vs [m/s], yaw rate w [rad/s]), rate-limited by
the profile's accelerations and capped by its speeds; a differential base always gets vs = 0.
Every physics step turns the command into the world-frame velocity servo targets using the
current heading, so the base moves exactly along its heading.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from enum import Enum

import mujoco
import numpy as np

from domain.world.pose import Pose
from robots.sim.base.legs import Leg
from robots.sim.base.obstacles import crossing, first_in_way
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
SHORTCUT_EVERY = 5  # way-ahead checks between looks for a shorter way (see Driver.follow)
BRAKE_PERIODS = 200  # control periods of braking at most


class HaltKind(Enum):
    """Why the base must stop, found in one control period."""

    TOUCH = "touch"  # the base touches something
    IN_WAY = "in_way"  # something not on the map is in the way ahead (a robot, an object)
    CROSSING = "crossing"  # another robot is about to drive across the way ahead
    STALLED = "stalled"  # no progress for STALL_S
    TIMEOUT = "timeout"  # the navigation time budget ran out
    INTERRUPTED = "interrupted"  # the caller's ``until`` came true


@dataclass(frozen=True)
class Halt:
    """A reason to stop: its ``kind``, the message, and ``thing``, the name of what is in the
    way (IN_WAY, CROSSING), "" otherwise; ``touched``: the robot touched (TOUCH), by id, ""
    when none."""

    kind: HaltKind
    message: str
    thing: str = ""
    touched: str = ""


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


class TickKind(Enum):
    """What one step of the driver did."""

    DROVE = "drove"  # drove one control period
    DONE = "done"  # at the end of the leg, or settled on the goal (no period driven)
    HALT = "halt"  # found a reason to stop (see ``halt``)
    LOOK = "look"  # a look for a shorter way is due before this period (no period driven)


@dataclass(frozen=True)
class Tick:
    """One step of the driver: its ``kind``, the ``halt`` (HALT) and the arc length ``s`` [m]
    reached along the leg."""

    kind: TickKind
    halt: Halt | None = None
    s: float = 0.0


DROVE = Tick(TickKind.DROVE)
DONE = Tick(TickKind.DONE)


def _tick(halt: Halt | None) -> Tick:
    return DROVE if halt is None else Tick(TickKind.HALT, halt)


class Driver:
    """Drives one robot's base, stepping the scene, until a deadline [s of sim time], one
    control period per call (:meth:`follow`, :meth:`settle`, :meth:`brake`, :meth:`drive`)."""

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
        self.limits = handle.profile.base_limits
        self.holonomic = handle.profile.holonomic
        self.cmd = np.zeros(3)
        self.dt = SUBSTEPS * float(scene.model.opt.timestep)
        self.ticks = 0
        self._base_geoms = self._collision_geoms()
        self._own = frozenset(int(g) for g in handle.geom_ids)
        self._touching: frozenset[int] = frozenset()  # contacts tolerated on a departure leg
        self._progress = (scene.time, scene.base_pose(handle.robot_id))
        self._turning = False  # turning in place towards the lookahead point
        self._aligning = False  # turning to face along a final leg before driving it
        self._settle_end = math.inf  # [s] sim time the settling gives up
        self._braked = 0  # control periods braked so far
        self.round_way = ""  # a robot whose way the legs go round: its crossings are not given way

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

    def drive(self, v: float, vs: float, w: float) -> Halt | None:
        """One control period with target command (v, vs, w), rate-limited and capped; what
        stops the base after it (time up, the caller's condition, a touch), if anything."""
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
            return Halt(HaltKind.TIMEOUT, "navigation time budget used up")
        if self.until is not None and self.until():
            return Halt(
                HaltKind.INTERRUPTED, "stopped on the way: the caller's condition came true"
            )
        return self._touch()

    def brake(self) -> bool:
        """One control period of braking to standstill within the acceleration limits (what
        the period finds is ignored: the base stops anyway); True, with zero velocity held,
        once it stands (or braked for ``BRAKE_PERIODS``), without driving."""
        if np.any(self.cmd) and self._braked < BRAKE_PERIODS:
            self.drive(0.0, 0.0, 0.0)
            self._braked += 1
            return False
        self.scene.data.ctrl[self.h.base_ctrl] = 0.0
        self._braked = 0
        return True

    def _contacts(self) -> list[tuple[int, int]]:
        """(own geom, other geom) of every contact of the base with something else now."""
        d, out = self.scene.data, []
        for i in range(d.ncon):
            g1, g2 = int(d.contact[i].geom1), int(d.contact[i].geom2)
            for mine, other in ((g1, g2), (g2, g1)):
                if mine in self._base_geoms and other not in self._own:
                    out.append((mine, other))
        return out

    def _touch(self) -> Halt | None:
        for mine, other in self._contacts():
            if other in self._touching:
                continue
            m = self.scene.model
            name = m.geom(other).name or m.body(int(m.geom_bodyid[other])).name
            part = m.body(int(m.geom_bodyid[mine])).name.removeprefix(self.h.prefix)
            body = int(m.geom_bodyid[other])
            robots = self.scene.robots.values()
            robot = next((r.robot_id for r in robots if body in r.body_ids), "")
            return Halt(HaltKind.TOUCH, f"the robot ({part}) touches {name!r}", touched=robot)
        return None

    # watching ------------------------------------------------------------------------------
    def _watch(self, leg: Leg, s: float) -> Halt | None:
        """Every ``WATCH_EVERY`` control periods: something in the way ahead, a robot about to
        cross it, or no progress."""
        if self.ticks % WATCH_EVERY:
            return None
        now = self.pose()
        poses = [now]
        total = leg.length
        for k in range(1, int(WATCH_AHEAD / 0.15) + 1):
            poses.append(leg.pose(min(s + 0.15 * k, total)))
        hit = first_in_way(self.scene, self.h.robot_id, poses, WATCH_MARGIN, departing=leg.depart)
        if hit is not None:
            where = f"({hit[1][0]:.2f}, {hit[1][1]:.2f})"
            return Halt(HaltKind.IN_WAY, f"{hit[0]!r} is in the way at {where}", thing=hit[0])
        if not leg.depart:
            timed = timed_way([leg], s, self.speed_ahead())
            other = crossing(self.scene, self.h.robot_id, timed, CROSS_MARGIN, self.round_way)
            if other is not None:
                return Halt(HaltKind.CROSSING, f"{other!r} is about to cross the way", other)
        t0, p0 = self._progress
        if now.distance(p0) > 0.05 or abs(math.remainder(now.yaw - p0.yaw, 2 * math.pi)) > 0.1:
            self._progress = (self.scene.time, now)
        elif self.scene.time - t0 > STALL_S:
            return Halt(HaltKind.STALLED, f"no progress for {STALL_S:.0f} s")
        return None

    def _look_due(self, leg: Leg) -> bool:
        """Whether a look for a shorter way is due now (every ``SHORTCUT_EVERY`` watches, on
        the way: not on a departure or final leg)."""
        due = self.ticks % (WATCH_EVERY * SHORTCUT_EVERY) == 0
        return due and not (leg.final or leg.depart)

    def speed_ahead(self) -> float:
        """The forward speed [m/s] its way ahead is timed with: the present one, at least
        ``CROSS_SPEED`` of the cap (it is about to drive on)."""
        return max(abs(float(self.cmd[0])), CROSS_SPEED * self.limits.forward)

    # behaviours ----------------------------------------------------------------------------
    def begin(self, leg: Leg) -> None:
        """Set out along ``leg``: the progress watch starts here; on a departure leg the
        contacts of now are tolerated; a differential base faces along a final leg first."""
        self._progress = (self.scene.time, self.pose())
        self._touching = frozenset(o for _, o in self._contacts()) if leg.depart else frozenset()
        self._turning = False
        self._aligning = leg.final and not self.holonomic

    def end_leg(self) -> None:
        """Done with the leg (at its end or not): contacts are no longer tolerated."""
        self._touching = frozenset()

    def follow(self, leg: Leg, *, look: bool = False) -> Tick:
        """One step of pure pursuit along ``leg`` (after :meth:`begin`) until its end (within
        3 mm on a final leg, ``END_TOL_STOP`` before a sharp bend, else 5 cm). ``look``: stop
        short of the period with LOOK when a look for a shorter way is due (then call again
        without ``look`` to drive it)."""
        if self._aligning:
            tick = self._align(leg)
            if tick is not DONE:
                return tick
            self._aligning = False
        pose = self.pose()
        s, cross = leg.project(pose.t[:2])
        end_tol = END_TOL_FINAL if leg.final else END_TOL_STOP if leg.stop else END_TOL
        remaining = leg.length - s
        if remaining < end_tol:
            return DONE
        halt = self._watch(leg, s)
        if halt is not None:
            return Tick(TickKind.HALT, halt, s)
        if look and self._look_due(leg):
            return Tick(TickKind.LOOK, s=s)
        lookahead = LOOKAHEAD_FINAL if leg.final else LOOKAHEAD
        target = leg.at(s + lookahead)
        local = pose.inverse().apply((float(target[0]), float(target[1]), 0.0))
        lx, ly = leg.sign * local[0], leg.sign * local[1]
        bearing = math.atan2(ly, lx)
        self._turning = abs(bearing) > (TURN_STOP if self._turning else TURN_START)
        if self._turning:
            return _tick(self.drive(0.0, 0.0, turn_rate(bearing, self.limits)))
        v = forward_speed(remaining, bearing, leg.final, self.limits)
        w = v * 2.0 * math.sin(bearing) / max(math.hypot(lx, ly), 1e-3)
        vs = -1.5 * cross if self.holonomic and leg.final else 0.0
        return _tick(self.drive(leg.sign * v, vs, w))

    def _align(self, leg: Leg, tol: float = ALIGN_TOL) -> Tick:
        """One period of turning in place to face along a straight final leg before driving it
        (a differential base that enters a docking leg at an angle would sweep its corners into
        the table); DONE once it faces along it."""
        end = leg.points[-1]
        local = self.pose().inverse().apply((float(end[0]), float(end[1]), 0.0))
        if math.hypot(local[0], local[1]) < 0.02:
            return DONE
        bearing = math.atan2(leg.sign * local[1], leg.sign * local[0])
        if abs(bearing) < tol:
            return DONE
        halt = self._watch(leg, 0.0)
        if halt is not None:
            return Tick(TickKind.HALT, halt)
        return _tick(self.drive(0.0, 0.0, turn_rate(bearing, self.limits)))

    def begin_settle(self, max_s: float = 10.0) -> None:
        """Start the fine alignment on the goal, giving up after ``max_s`` [s]."""
        self._settle_end = self.scene.time + max_s

    def settle(self, goal: Pose, pos_tol: float) -> Tick:
        """One period of fine alignment on ``goal`` (after :meth:`begin_settle`): turn in place
        (differential) or planar P control (holonomic, within ``pos_tol`` [m]); DONE once on it
        or out of time."""
        if self.scene.time >= self._settle_end:
            return DONE
        pose = self.pose()
        local = pose.inverse().apply(goal.t)
        eyaw = math.remainder(goal.yaw - pose.yaw, 2 * math.pi)
        close = math.hypot(local[0], local[1]) < pos_tol or not self.holonomic
        if close and abs(eyaw) < SETTLE_YAW_TOL:
            return DONE
        if self.holonomic:
            return _tick(self.drive(1.5 * local[0], 1.5 * local[1], 2.0 * eyaw))
        return _tick(self.drive(0.0, 0.0, turn_rate(eyaw, self.limits)))
