"""The navigation state machine: one object per drive, one control period per :meth:`step`.

Each phase of :mod:`robots.sim.base.phases` has a handler here that runs it for one step and
names the event it found; :func:`phases.transition` gives the next phase. The phases that begin
at rest (WAIT, REROUTE, DONE, FAILED) first brake the base to standstill, a period per step.
What stops the base is a value (:class:`drive.Halt`), and so is the result.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import ClassVar

import mujoco

from domain.world.pose import Pose
from robots.sim.base import ahead, routes
from robots.sim.base.drive import WATCH_EVERY, WATCH_MARGIN, Driver, Halt, HaltKind, TickKind
from robots.sim.base.legs import Leg, LegPlan, LegStatus, length
from robots.sim.base.obstacles import (
    drives_round,
    first_in_way,
    going_along,
    stands_in_way,
    wait_for,
    way_of,
    way_rects,
    yields_to,
)
from robots.sim.base.phases import Event, NavStep, Phase, Used, transition
from robots.sim.base.scene_legs import (
    NavConfig,
    floor_pose,
    free_but_for,
    legs_round,
    plan_legs,
    reapproach_legs,
    sweep_radius,
)
from robots.sim.world.scene import Scene
from skills.primitives import NavigationResult, NavStatus

log = logging.getLogger(__name__)
MOVED_M = 0.5  # [m] the others moved this much since the last look for a shorter way
SHORTER_M = 1.5  # [m] a shorter way is taken on the way when it saves this much ...
SHORTER = 0.8  # ... and is at most this fraction of what is left of the route
SOONER_S = 2.0  # [s] or when the route estimate (its turns in place too) saves this much
BEYOND_M = 1.5  # [m] of the way of a robot it gives way to, beyond where this one stands, that a
# sidestep keeps out of
IN_WAY_M = 0.1  # [m] standing this near the footprint of a robot on its way ahead is in its way
SIDESTEP_S = 15.0  # [s] a way round another's way is taken when the route estimate says it
# costs at most this much more than what is left of the route: waiting in its way, this one
# would wait while the other stops, stands still_s and drives round it, a detour much like its
# own round the other's way (the two bases' offsets aside of one line), so its own cost is
# about the same, and the other's is saved; only a way round much of the floor is not taken

StepHook = Callable[[mujoco.MjModel, mujoco.MjData], None]

_STATUS = {  # what a halt makes of the navigation's result
    HaltKind.TOUCH: NavStatus.BLOCKED,
    HaltKind.IN_WAY: NavStatus.BLOCKED,
    HaltKind.CROSSING: NavStatus.BLOCKED,
    HaltKind.STALLED: NavStatus.BLOCKED,
    HaltKind.TIMEOUT: NavStatus.TIMEOUT,
    HaltKind.INTERRUPTED: NavStatus.STOPPED,
}


@dataclass(frozen=True)
class _Wait:
    """A wait for ``robot`` in the way: until ``end`` [s]; it stands ``there`` since ``since``."""

    robot: str
    end: float
    since: float
    there: Pose


class Navigation:
    """Drives ``robot_id``'s base to the pose ``goal`` (on the floor), one control period per
    :meth:`step` (see :mod:`robots.sim.base.navigation` for the phases). timeout_s: simulated
    time budget [s]; on_step: called after every physics step; until: checked every control
    period, the base brakes and stops (STOPPED) once it is true."""

    def __init__(
        self,
        scene: Scene,
        robot_id: str,
        goal: Pose,
        cfg: NavConfig,
        timeout_s: float = 60.0,
        on_step: StepHook | None = None,
        until: Callable[[], bool] | None = None,
    ) -> None:
        self.scene, self.robot_id, self.cfg = scene, robot_id, cfg
        self.goal = floor_pose(goal)
        self.drv = Driver(scene, scene.robot(robot_id), scene.time + timeout_s, on_step, until)
        self.limits = cfg.limits(self.drv.holonomic)
        self.used = Used()
        self.status, self.detail = NavStatus.ARRIVED, ""
        self.in_way: tuple[str, ...] = ()  # the robots the result names (NavigationResult)
        self.boxed_in = False  # NO_PATH for want of room to leave the start pose
        self.result: NavigationResult | None = None
        self.legs: list[Leg] = []  # the legs being driven, and the one driven now
        self.k = 0
        self._next: list[Leg] = []  # the legs DRIVE takes on when it begins
        self._rested = False  # braked on entering a phase that begins at rest
        self._measured = True  # the result carries the errors to the goal
        self._wait: _Wait | None = None
        self._settling = False
        self._retrying = False  # driving a re-approach (no looks for shorter ways)
        self._no_way = LegPlan(LegStatus.FOUND)  # WAIT_FOR_WAY: the last plan without a way
        self._blocker = ""  # WAIT: the robot in the way
        self._seen = ahead.others_at(scene, robot_id)  # the others where shorter ways were looked
        self._until_way = math.inf  # [s] WAIT_FOR_WAY: the end of the wait ...
        self._next_plan = math.nan  # ... and of this second of it (nan: not begun)
        self._waited_way = False  # REROUTE found no way once and waited for one
        self._round_next = ""  # the robot whose way the legs DRIVE takes on next go round
        self.phase = self._start()
        going_along(scene, robot_id, self._way_ahead)

    def _way_ahead(self, ahead_m: float) -> list[Pose]:
        """Its base poses over the next ``ahead_m`` [m] of the route it drives now (none while
        it does not drive one: waiting, settling, done)."""
        if self.phase is not Phase.DRIVE or self.k >= len(self.legs):
            return []
        return ahead.way_ahead(self.drv, self.legs[self.k :], ahead_m)

    def _start(self) -> Phase:
        plan = plan_legs(self.scene, self.robot_id, self.goal, self.cfg)
        if not plan.ok:
            self._no_way, self._until_way = plan, self.scene.time + self.cfg.wait_s
            return Phase.WAIT_FOR_WAY
        self._take(list(plan.legs))
        return Phase.DRIVE

    # the machine ----------------------------------------------------------------------------
    def step(self) -> NavStep:
        """Advance one control period (phases that need none, such as REROUTE, are passed
        through on the way); the phases gone through, and the result once there is one."""
        ticks, phases, braking = self.drv.ticks, [self.phase], False
        while self.result is None and self.drv.ticks == ticks:
            if self.phase.at_rest and not self._rested:
                self._rested = self.drv.brake()
                braking = not self._rested
                continue
            event = self._handlers[self.phase](self)
            self._enter(*transition(self.phase, event, self.used, self.limits))
            if self.phase is not phases[-1]:
                phases.append(self.phase)
        return NavStep(tuple(phases), self.result, braking)

    def run(self) -> NavigationResult:
        """Step until the result."""
        while True:
            result = self.step().result
            if result is not None:
                return result

    def _enter(self, phase: Phase, used: Used) -> None:
        if phase is not self.phase:
            self._rested = False
            if self.phase in (Phase.WAIT, Phase.WAIT_FOR_WAY):
                wait_for(self.scene, self.robot_id, None)
            if phase not in (Phase.DRIVE, Phase.SHORTCUT):  # its way round ends here
                drives_round(self.scene, self.robot_id, None)
            if self.phase is Phase.DRIVE:
                self.drv.end_leg()
            if phase is Phase.DRIVE:
                self._take(self._next)
            self._wait, self._settling = None, False
        self.phase, self.used = phase, used

    def _take(self, legs: list[Leg]) -> None:
        """Set out along ``legs`` (round the way of ``_round_next``, if any: that robot's
        crossings are not given way to on them, and no shorter way is looked for)."""
        self.legs, self.k = legs, 0
        self.drv.round_way, self._round_next = self._round_next, ""
        if legs:
            self.drv.begin(legs[0])

    # the phases -----------------------------------------------------------------------------
    def _wait_for_way(self) -> Event:
        """Stand and plan again each second while another robot moves, at most ``wait_s``."""
        scene, me = self.scene, self.robot_id
        if math.isnan(self._next_plan):
            if scene.time >= self._until_way or not ahead.others_moving(scene, me):
                self._name_plan(self._no_way)
                return self._fail(NavStatus.NO_PATH, self._no_way.detail)
            self._next_plan = scene.time + 1.0
            log.info("navigate %s: no way yet (%s); waiting", me, self._no_way.detail)
        if scene.time < self._next_plan:
            halt = self.drv.drive(0.0, 0.0, 0.0)
            if halt is None:
                return Event.GOING_ON
            if halt.kind is HaltKind.INTERRUPTED:
                return self._fail(NavStatus.STOPPED, halt.message)
            self._name_plan(self._no_way)
            self.in_way = (*self.in_way, *self._robots(halt))
            return self._fail(NavStatus.NO_PATH, f"{self._no_way.detail}; {halt.message}")
        self._next_plan = math.nan
        plan = plan_legs(scene, me, self.goal, self.cfg)
        if not plan.ok:
            self._no_way = plan
            return Event.GOING_ON
        self._next, self._seen = list(plan.legs), ahead.others_at(scene, me)
        return Event.ROUTE_FOUND

    def _fail(self, status: NavStatus, detail: str) -> Event:
        """No way before setting out: the result carries no errors to the goal."""
        self.status, self.detail, self._measured = status, detail, False
        log.info("navigate %s: %s (%s)", self.robot_id, status.value, detail)
        return Event.NO_ROUTE if status is NavStatus.NO_PATH else Event.HALTED

    def _drive(self) -> Event:
        """One period along the leg driven now; on to the next leg at its end."""
        if self.k >= len(self.legs):
            return Event.LEGS_DONE
        leg = self.legs[self.k]
        look = not (self._retrying or self.drv.round_way)
        look = look and self.used.shortcuts < self.limits.shortcuts
        tick = self.drv.follow(leg, look=look)
        if tick.kind is TickKind.LOOK:
            if self._shorter(tick.s):
                return Event.SHORTER_WAY
            tick = self.drv.follow(leg)
        if tick.kind is TickKind.DONE:
            self.drv.end_leg()
            self.k += 1
            if self.k < len(self.legs):
                self.drv.begin(self.legs[self.k])
            return Event.GOING_ON
        if tick.halt is not None:
            if tick.halt.kind is HaltKind.CROSSING and self._sidestep(tick.halt.thing, tick.s):
                return Event.SIDESTEP
            return self._halted(tick.halt, in_way=True)
        return Event.GOING_ON

    def _sidestep(self, other: str, s: float) -> bool:
        """Whether to drive on round the way of ``other``, a robot this one gives way to that
        is about to cross its way (``s`` [m] along the leg driven now): when waiting here would
        stand in ``other``'s way ahead (it comes head on, say: it would stop, stand and drive
        round this one, which waits until it has passed), a route that keeps out of that way
        (but for where this one stands now) costing at most ``SIDESTEP_S`` more is next."""
        scene, me = self.scene, self.robot_id
        if self.used.sidesteps >= self.limits.sidesteps:
            return False
        gap = scene.base_pose(other).distance(scene.base_pose(me))
        way = way_of(scene, other, gap + BEYOND_M)
        if not way or not stands_in_way(scene, me, other, way, IN_WAY_M):
            return False
        clear = sweep_radius(scene, me) + self.cfg.margin + IN_WAY_M
        plan = legs_round(scene, me, self.goal, self.cfg, way_rects(scene, me, other, way, clear))
        if not plan.ok:
            return False
        profile, heading = scene.robot(me).profile, scene.base_pose(me).yaw
        old = routes.legs_time(profile, self.legs[self.k :], heading, self.goal.yaw, s).time_s
        new = routes.legs_time(profile, plan.legs, heading, self.goal.yaw).time_s
        if new > old + SIDESTEP_S:
            return False
        log.info(
            "navigate %s: round the way of %s (%.1f m in %.1f s, not %.1f s and a wait)",
            me,
            other,
            plan.length,
            new,
            old,
        )
        self._next, self._round_next = list(plan.legs), other
        return True

    def _halted(self, halt: Halt, *, in_way: bool = False) -> Event:
        """What stops the base, as the result's status; ``in_way``: a robot in the way ahead
        is waited for or driven round rather than the end."""
        self.status, self.detail = _STATUS[halt.kind], halt.message
        self.in_way = self._robots(halt)
        robot = (
            halt.kind in (HaltKind.IN_WAY, HaltKind.CROSSING) and halt.thing in self.scene.robots
        )
        if in_way and robot:
            self._blocker = halt.thing
            return Event.ROBOT_IN_WAY
        return Event.HALTED

    def _robots(self, halt: Halt) -> tuple[str, ...]:
        """The robots (by id) a halt names: seen in the way, about to cross, or touched."""
        named = dict.fromkeys((halt.thing, halt.touched))
        return tuple(n for n in named if n and n in self.scene.robots)

    def _name_plan(self, plan: LegPlan) -> None:
        """The robots next to where a plan found no way, and whether it was boxed in."""
        near = (plan.near,) if plan.near in self.scene.robots else ()
        self.in_way = (*self.in_way, *near)
        self.boxed_in = plan.status is LegStatus.NO_ROOM_AT_START

    def _shorter(self, s: float) -> bool:
        """Once the other robots moved ``MOVED_M`` since the last look, plan again from here:
        True (the new legs are next) when they are shorter than what is left of the route
        (``s`` [m] along the leg driven now) by ``SHORTER_M`` and by the factor ``SHORTER``, or
        sooner by ``SOONER_S`` by the route estimate's laws (a detour round a robot that has
        left since costs its stops and turns in place more than its length)."""
        now = ahead.others_at(self.scene, self.robot_id)
        if not ahead.moved(self._seen, now, MOVED_M):
            return False
        self._seen = now
        plan = plan_legs(self.scene, self.robot_id, self.goal, self.cfg)
        if not plan.ok:
            return False
        left = length(self.legs[self.k :]) - s
        profile, heading = (
            self.scene.robot(self.robot_id).profile,
            self.scene.base_pose(self.robot_id).yaw,
        )
        old = routes.legs_time(profile, self.legs[self.k :], heading, self.goal.yaw, s).time_s
        new = routes.legs_time(profile, plan.legs, heading, self.goal.yaw).time_s
        shorter = plan.length < min(left - SHORTER_M, SHORTER * left)
        if not shorter and new > old - SOONER_S:
            return False
        log.info(
            "navigate %s: a shorter way is free (%.1f m in %.1f s, not %.1f m in %.1f s)",
            self.robot_id,
            plan.length,
            new,
            left,
            old,
        )
        self._next = list(plan.legs)
        return True

    def _shortcut(self) -> Event:
        return Event.TAKEN

    def _wait_in_way(self) -> Event:
        """Stand while the robot in the way is there, at most ``wait_s`` [s]: WAY_CLEAR once
        the way ahead (``clear_ahead``) is free, STANDS_STILL once it stood ``still_s``."""
        scene, cfg, remaining = self.scene, self.cfg, self.legs[self.k :]
        if self._wait is None:
            there = scene.base_pose(self._blocker)
            self._wait = _Wait(self._blocker, scene.time + cfg.wait_s, scene.time, there)
            wait_for(scene, self.robot_id, self._blocker)
            log.info("navigate %s: waiting for %s", self.robot_id, self._blocker)
        w = self._wait
        if scene.time >= w.end:
            return Event.WAIT_OVER
        halt = self.drv.drive(0.0, 0.0, 0.0)
        if halt is not None:
            return self._halted(halt)
        if self.drv.ticks % WATCH_EVERY:
            return Event.GOING_ON
        now = scene.base_pose(w.robot)
        if not ahead.still(w.there, now):
            self._wait = w = _Wait(w.robot, w.end, scene.time, now)
        way = ahead.way_ahead(self.drv, remaining, cfg.clear_ahead)
        departing = bool(remaining) and remaining[0].depart
        clear = first_in_way(scene, self.robot_id, way, WATCH_MARGIN, departing=departing) is None
        if clear and not ahead.crossed(self.drv, remaining):
            self._next = remaining
            return Event.WAY_CLEAR
        if scene.time - w.since >= cfg.still_s and not yields_to(scene, self.robot_id, w.robot):
            return Event.STANDS_STILL  # (a robot that yields waits on: the other drives round)
        return Event.GOING_ON

    def _reroute(self) -> Event:
        """A new route round the robot that stays in the way, where it stands; none while
        other robots move (the one in the way turning to leave, say): wait for a way, once
        per navigation (NO_ROUTE_YET)."""
        plan = plan_legs(self.scene, self.robot_id, self.goal, self.cfg)
        if not plan.ok and not self._waited_way and ahead.others_moving(self.scene, self.robot_id):
            self._waited_way = True
            self._no_way, self._until_way = plan, self.scene.time + self.cfg.wait_s
            self._next_plan = math.nan
            # it still waits for that robot, which waits on for it to move; unless that robot
            # is what leaves no way (it stands in the way to the goal, say): it may drive round
            # this one then, not wait on (on a generated floor of six robots, seed 25, a PR2 on
            # a Little Helper's way in to its station waited on 10 s, until the Little Helper's
            # wait for a way had run out and its drive failed)
            blocker = self._blocker
            if blocker and not free_but_for(
                self.scene, self.robot_id, self.goal, self.cfg, blocker
            ):
                wait_for(self.scene, self.robot_id, blocker)
            return Event.NO_ROUTE_YET
        if not plan.ok:
            self.status, self.detail = NavStatus.NO_PATH, f"{self.detail}; {plan.detail}"
            self._name_plan(plan)
            return Event.NO_ROUTE
        self._next, self._retrying = list(plan.legs), False
        if self._blocker and self.phase is Phase.REROUTE:  # round the robot that stood in its way
            drives_round(self.scene, self.robot_id, self._blocker)
        return Event.ROUTE_FOUND

    def _settle(self) -> Event:
        """Settle on the goal; a differential base that stopped beside it backs up along the
        goal heading (where that is free) and approaches again (OFF_THE_LINE)."""
        if not self._settling:
            self.drv.begin_settle()
            self._settling = True
        tick = self.drv.settle(self.goal, self.cfg.pos_tol * 0.25)
        if tick.halt is not None:
            return self._halted(tick.halt)
        if tick.kind is TickKind.DROVE:
            return Event.GOING_ON
        again: list[Leg] = []
        if self.used.retries < self.limits.retries:
            again = reapproach_legs(self.scene, self.robot_id, self.goal, self.cfg)
        if not again:
            self.status = NavStatus.ARRIVED
            return Event.SETTLED
        self._next, self._retrying = again, True
        return Event.OFF_THE_LINE

    def _finish(self) -> Event:
        """The result, at rest: the errors to the goal, and TIMEOUT for ARRIVED outside the
        tolerances."""
        if not self._measured:
            self.result = NavigationResult(
                self.status, detail=self.detail, in_way=self.in_way, boxed_in=self.boxed_in
            )
            return Event.FINISHED
        here = self.drv.pose()
        pos_err = math.dist(here.position[:2], self.goal.position[:2])
        yaw_err = abs(math.remainder(here.yaw - self.goal.yaw, 2 * math.pi))
        status, detail, cfg = self.status, self.detail, self.cfg
        in_way, boxed_in = self.in_way, self.boxed_in
        if status is NavStatus.ARRIVED:
            in_way, boxed_in = (), False  # met on the way, not in the way
        if status is NavStatus.ARRIVED and (pos_err > cfg.pos_tol or yaw_err > cfg.yaw_tol):
            status = NavStatus.TIMEOUT
            detail = (
                f"stopped {pos_err * 100:.1f} cm / {math.degrees(yaw_err):.1f} deg off the goal"
            )
        log.info(
            "navigate %s: %s, %.1f mm, %.2f deg %s",
            self.robot_id,
            status.value,
            pos_err * 1000,
            math.degrees(yaw_err),
            detail,
        )
        self.result = NavigationResult(status, pos_err, yaw_err, detail, in_way, boxed_in)
        return Event.FINISHED

    _handlers: ClassVar[dict[Phase, Callable[[Navigation], Event]]] = {
        Phase.WAIT_FOR_WAY: _wait_for_way,
        Phase.DRIVE: _drive,
        Phase.WAIT: _wait_in_way,
        Phase.REROUTE: _reroute,
        Phase.SHORTCUT: _shortcut,
        Phase.SETTLE: _settle,
        Phase.DONE: _finish,
        Phase.FAILED: _finish,
    }
