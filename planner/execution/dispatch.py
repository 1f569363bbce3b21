"""Dispatching a plan's steps by its partial order, several robots at once.

A step is dispatched when its robot is free and the steps it waits for are done (a drive
released by another robot leaving its destination: once that one has started, timed as the
schedule says; see :mod:`planner.planning.schedule`), in plan order; in the sim, navigation
waits for robots in the way. A staged drive starts
without waiting for its release: the skill waits near the station for its guard
(:class:`~planner.execution.release.Release`), which the dispatcher releases as it would have started an unstaged one.
``sequential`` runs one step at a time in plan order. Time is one clock:

- ``sim``: the physics. In parallel every running skill is a greenlet in lockstep with the
  stepping loop (:mod:`robots.sim.concurrent`): deterministic for a seed. Robot-robot contact
  fails the steps of the robots that touched. Sequential runs skills in this thread, as before.
- ``symbolic``: a simulated clock. A step's skill runs (conditions, declared effects) when it is
  dispatched and ends its estimated duration later (a staged drive: no earlier than its last
  leg after its release).

Each step commits (world + journal + trace) when it ends, in the order steps end. When one
fails, no new step starts; the running ones finish and commit; then the executor observes and
replans for all robots. In the sim's lockstep with :attr:`Dispatcher.carry_failures` (the
executor's default there) the running ones instead run on into the replan in the same clock:
:meth:`Dispatcher.run_aside` runs the recovery's scan beside them, the executor plans from the
world as they will leave it (:attr:`Dispatcher.carried`), their robots are busy until they end,
and a step of the new plan that names a station or an object of theirs waits for them.

A stop (an exception from the progress callback before a step starts, or from the ``alarm``
called at the times it asks for, between step starts: a fleet's new order) keeps new steps from
starting; the running ones finish and commit, then it is raised. With ``carry`` (the symbolic
clock only) they are instead kept running into the next plan, their robots busy until they end
(:mod:`planner.orders`).

The dispatcher works through a port, :class:`~planner.execution.port.StepHost` (the executor): it makes the skills'
contexts, commits the steps that end, writes the trace and localises the robots whose departure
a step waits for (the belief updated from sensing); the dispatcher reads the belief only.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any, Literal

from domain.predicates import OFF_STATION
from planner.execution.port import StepHost
from planner.execution.release import Release
from planner.planning import PlanResult, costs
from planner.planning.schedule import Schedule, Scheduled, schedule, stage_s
from skills.failures import DriveFailed, DriveFailure, StepFailed, StepFailure
from skills.library import get_skill
from skills.results import Outcome, SkillCall, SkillResult

log = logging.getLogger(__name__)

Concurrency = Literal["parallel", "sequential"]
CONCURRENCY: tuple[Concurrency, ...] = ("parallel", "sequential")


@dataclass
class _Running:
    step: Scheduled
    start_s: float
    began: float  # wall clock [s since the epoch]
    end_s: float = 0.0
    outcome: SkillResult | None = None
    touched: bool = False
    guard: Release | None = None  # a staged drive's
    carried: int | None = None  # a step of an earlier plan still running: that plan's attempt


@dataclass
class _Run:
    """One plan's dispatch state."""

    sched: Schedule
    attempt: int
    alternative: int
    pending: list[Scheduled]
    started: dict[int, float] = field(default_factory=dict)  # step -> start [s]
    done: set[int] = field(default_factory=set)
    running: dict[str, _Running] = field(default_factory=dict)  # by robot
    failed: SkillResult | None = None


Launch = Callable[[Scheduled, Release | None], _Running]


class Dispatcher:
    """Runs plans for a :class:`~planner.execution.port.StepHost` (the executor) on one clock."""

    def __init__(self, port: StepHost, mode: Concurrency) -> None:
        if mode not in CONCURRENCY:
            raise ValueError(f"concurrency must be one of {CONCURRENCY}, not {mode!r}")
        self.port, self.mode = port, mode
        self.sim = port.backend.name == "sim"
        self.t = 0.0  # the symbolic clock [s]
        self.first: float | None = None
        self.last = 0.0
        self.contacts = 0
        self._wall0 = time.perf_counter()
        self._halt: BaseException | None = None  # raised by the progress callback (a stop)
        # called as the clock reaches the time it last returned (first: at once), with the
        # time; may raise, as the progress callback may, to stop the run between step starts
        self.alarm: Callable[[float], float | None] | None = None
        self._alarm_s: float | None = None
        self.failed = False  # a step of this plan failed: no new step starts
        # symbolic clock: a stop leaves the running steps running into the next plan (their
        # robots busy until they end) instead of waiting for them (see carry)
        self.carry = False
        self._carried: list[_Running] = []
        # sim in parallel: a failure leaves the other robots' running steps running into the
        # replan (their robots busy until they end) instead of waiting for them (see
        # carry_failures)
        self.carry_failures = False
        self._clock: Any = None  # the lockstep clock the carried steps run in (sim)

    @property
    def makespan_s(self) -> float:
        """From the first step's start to the last step's end [s of simulated time]."""
        return 0.0 if self.first is None else self.last - self.first

    def now(self) -> float:
        """The run's clock [s]: the physics' time (sim) or the symbolic clock."""
        return self.port.backend.sim_time() if self.sim else self.t

    @property
    def stopping(self) -> bool:
        """No new step starts: one failed, or a stop was asked."""
        return self.failed or self._halt is not None

    def record(self, event: str, **fields: object) -> None:
        """Write a trace event through the port."""
        self.port.record(event, **fields)

    def run_plan(self, result: PlanResult, attempt: int, alternative: int) -> SkillResult | None:
        """Run the plan's steps; the first failed SkillResult, or None when all succeeded."""
        self.failed = False
        with costs.using(self.port.routes):
            sched = result.schedule or schedule(self.port.world, result.calls)
        run = _Run(sched, attempt, alternative, list(sched.steps))
        run.running.update((r.step.robot, r) for r in self._carried)
        self._carried = []
        self._alarm_s = None if self.alarm is None else self.now()
        # one robot in lockstep too when an alarm is set: it rings between physics ticks, not
        # only between steps (a paced fleet keeps its pace within a step)
        many = len({s.robot for s in sched.steps}) > 1 or self.alarm is not None
        many = many or self._clock is not None  # carried steps run in the lockstep clock
        if self.sim and self.mode == "parallel" and many:
            self._run_lockstep(run)
        else:  # symbolic, sequential or one robot without an alarm: no threads
            self._run_events(run)
        self._halted()
        return run.failed

    # readiness: the belief and the clock only -----------------------------------------------
    def _ready(self, s: Scheduled, run: _Run) -> bool:
        if s.robot in run.running:
            return False
        if self.sim and any(
            r.carried is not None and _shares(r.step, s) for r in run.running.values()
        ):
            return False  # planned as if that carried step had ended (sim): it has to, first
        if self.mode == "sequential":
            return not run.running and all(i in run.done for i in range(s.index))
        now = self.now()
        for i in s.after:
            if i in run.done or (i in s.released_by and s.staged):
                continue  # a staged drive's skill waits for the release (Release)
            if i not in s.released_by or i not in run.started:
                return False
            if now < run.started[i] + s.lag_s(i) - 1e-9 or not self.has_left(run.sched.steps[i]):
                return False
        return True

    def has_left(self, step: Scheduled) -> bool:
        """Whether the belief has a drive's robot away from the station it leaves (the symbolic
        backend moved it as the skill ran; the sim: see :meth:`_localise`)."""
        origin = str(step.call.binding.get("origin"))
        world = self.port.world
        return origin not in world.stations or world.robot(step.robot).station != origin

    def _localise(self, run: _Run) -> None:
        """Sim: the robots of the running drives a step or a guard waits to see leave (their
        release lag passed) are localised by the port, before readiness is read."""
        if not self.sim or self.mode == "sequential":
            return
        now, awaited = self.now(), set()
        for s in run.pending:
            if not s.staged:
                awaited |= {
                    i
                    for i in s.released_by
                    if i in run.started and now >= run.started[i] + s.lag_s(i) - 1e-9
                }
        for r in run.running.values():
            if r.guard is not None and r.outcome is None:
                awaited |= set(r.guard.awaited())
        for i in sorted(awaited - run.done):
            step = run.sched.steps[i]
            origin = str(step.call.binding.get("origin"))
            if origin in self.port.world.stations:
                self.port.localise(step.robot, origin)

    def _release_times(self, run: _Run, guards: bool = False) -> list[float]:
        out: list[float] = []
        if self.mode == "sequential":
            return out
        for s in run.pending:
            out += [run.started[i] + s.lag_s(i) for i in s.released_by if i in run.started]
        for r in run.running.values() if guards else ():
            if r.guard is not None and r.outcome is None:
                out += r.guard.times()
        return [t for t in out if t > self.now() + 1e-9]

    # the one step-start path ----------------------------------------------------------------
    def _start_ready(self, run: _Run, launch: Launch) -> None:
        """Start every pending step that is ready, in plan order, until a stop."""
        if self.stopping:
            return
        self._localise(run)
        n = len(run.sched.steps)
        for s in list(run.pending):
            if not self._ready(s, run):
                continue
            if not self._announce(s, n):
                break
            run.pending.remove(s)
            start = run.started[s.index] = self.now()
            guard = None
            if s.staged and self.mode == "parallel":
                guard = Release(self, self.port.world, s, run.sched, run.started, run.done)
            if self.first is None:
                self.first = start
            self.record("step_start", robot=s.robot, plan_step=s.index + 1, t=round(start, 4))
            run.running[s.robot] = launch(s, guard)

    def _announce(self, s: Scheduled, n: int) -> bool:
        """Tell the port that ``s`` is about to start. An exception from it (a stop request)
        keeps ``s`` and every later step from starting; the running steps finish and commit,
        then it is raised (see :meth:`_halted`)."""
        try:
            self.port.announce(s.index + 1, n, s.call, time.perf_counter() - self._wall0)
        except Exception as e:  # re-raised once nothing runs
            self._halt = e
            return False
        return True

    def _ring(self) -> None:
        """Call the alarm once the clock has reached its time; an exception from it stops the
        run as one from the progress callback does."""
        if self.alarm is None or self._alarm_s is None or self.stopping:
            return
        if self.now() < self._alarm_s - 1e-9:
            return
        try:
            self._alarm_s = self.alarm(self.now())
        except Exception as e:  # re-raised once nothing runs
            self._halt = e

    def _alarm_wait(self) -> list[float]:
        """The alarm's time, when the symbolic clock should stop there (not while stopping)."""
        t = self._alarm_s
        return [] if t is None or self.stopping or t <= self.now() + 1e-9 else [t]

    def _carry_on(self, run: _Run) -> bool:
        """On a stop with :attr:`carry` set (the symbolic clock), keep the running steps for
        the next plan and return at once; not a staged drive still waiting for its release
        (its guard watches this plan) nor after a failure: those runs finish first."""
        if not self.carry or self.sim or self._halt is None or self.failed or not run.running:
            return False
        if any(r.guard is not None and r.outcome is None for r in run.running.values()):
            return False
        self._keep_running(run)
        return True

    def _carry_failure(self, run: _Run) -> bool:
        """After a failure in the sim's lockstep with :attr:`carry_failures` set, keep the
        other robots' running steps running into the replan (in the clock, which stays) and
        return at once; not while a staged drive waits for a drive of this plan that has not
        started (it never will), nor after a stop: then the running steps finish first."""
        if not self.carry_failures or run.failed is None or self._halt is not None:
            return False
        for r in run.running.values():
            g = r.guard
            if g is not None and g.at is None and not set(g.s.released_by) <= set(run.started):
                return False
        self._keep_running(run)
        return bool(self._carried)

    def _keep_running(self, run: _Run) -> None:
        """Keep ``run``'s running steps running into the next plan (carried, their plan's
        attempt kept)."""
        for r in run.running.values():
            if r.carried is None:
                r.carried = run.attempt
            self._carried.append(r)
        run.running.clear()

    @property
    def carried(self) -> tuple[SkillCall, ...]:
        """The calls of the steps still running from an earlier plan."""
        return tuple(r.step.call for r in self._carried)

    def run_aside(self, robot: str, body: Callable[[], SkillResult]) -> SkillResult | None:
        """Sim, steps carried in the lockstep clock: run ``body`` (a skill of ``robot``: the
        recovery's scan) in the clock beside them, committing those that end meanwhile, and
        return its result; None when nothing is carried there (run it directly)."""
        clock = self._clock
        if clock is None or not self._carried:
            return None
        if any(r.step.robot == robot for r in self._carried):  # its own step first
            self.finish_carried()
            return None
        run = self._take_carried()
        clock.start(robot, body)
        got: SkillResult | None = None
        try:
            while got is None:
                got = self._tick_carried(run, robot)
        finally:
            self._carried = list(run.running.values())
            self._settle_clock()
        return got

    def _take_carried(self) -> _Run:
        """The carried steps as a run of their own (no plan), to tick them outside a plan's."""
        run = _Run(Schedule(()), 0, 0, [])
        run.running.update((r.step.robot, r) for r in self._carried)
        self._carried = []
        return run

    def _tick_carried(self, run: _Run, aside: str | None = None) -> SkillResult | None:
        """One tick of the lockstep clock for the carried steps of ``run`` (committed as they
        end; a failure among them is committed, not this run's) and the skill of ``aside`` run
        beside them: its result once it ends."""
        got = None
        for who, value, error in self._clock.advance():
            if error is not None:
                raise error
            if who == aside and who not in run.running:
                got = value
                continue
            r = run.running[who]
            r.outcome, r.end_s = value, self.now()
            self._end(run, r, failing=False)
        for who in self._clock.touching & set(run.running):
            run.running[who].touched = True
        return got

    def _settle_clock(self) -> None:
        """Close the lockstep clock once nothing carried runs in it."""
        if self._clock is not None and not self._carried:
            self.contacts += self._clock.contacts
            self._clock.close()
            self._clock = None

    def finish_carried(self) -> None:
        """Run the steps kept running from an earlier plan to their ends and commit them
        (nothing more will be planned now)."""
        if self._clock is not None:  # sim: in the lockstep clock
            run = self._take_carried()
            try:
                while run.running:
                    self._tick_carried(run)
            finally:
                self._carried = list(run.running.values())
                self._settle_clock()
            return
        while self._carried:
            r = min(self._carried, key=lambda x: (x.end_s, x.step.robot))
            self._carried.remove(r)
            self.t = max(self.t, r.end_s)
            run = _Run(Schedule(()), r.carried or 0, 0, [])
            run.running[r.step.robot] = r
            self._end(run, r)

    def _halted(self) -> None:
        if self._halt is not None:
            halt, self._halt = self._halt, None
            raise halt

    def _end(self, run: _Run, r: _Running, failing: bool = True) -> None:
        """Commit a step that ended; the first failure stops new steps (``failing``: a plan's
        run, not the carried steps finished outside one)."""
        del run.running[r.step.robot]
        if r.carried is None:
            run.done.add(r.step.index)
        outcome = r.outcome
        assert outcome is not None
        if r.touched and outcome.ok:
            touched = StepFailed(StepFailure.TOUCHED_ROBOT, outcome.call.skill, r.step.robot)
            outcome = replace(outcome, outcome=Outcome.EXECUTION_FAILED, failure=touched)
        self.last = max(self.last, r.end_s)
        attempt = run.attempt if r.carried is None else r.carried
        self.port.commit_step(outcome, attempt, r.began, r.start_s, r.end_s)
        self.record("step_end", robot=r.step.robot, plan_step=r.step.index + 1, t=round(r.end_s, 4))
        if not outcome.ok and run.failed is None and failing:
            run.failed, self.failed = outcome, True

    # the symbolic clock, and sequential sim -------------------------------------------------
    def _run_events(self, run: _Run) -> None:
        launch: Launch = lambda s, guard: self._run_now(s, run.alternative, guard)  # noqa: E731
        while run.pending or run.running:
            self._ring()
            self._start_ready(run, launch)
            if self._carry_on(run):
                break
            if not run.running:
                waits = [] if self.stopping else self._release_times(run)
                if not waits:
                    break  # nothing can start: the goal check finds what is missing
                self.t = min(waits + self._alarm_wait())
                continue
            self._localise(run)
            for r in run.running.values():
                self._released(r, run.alternative)
            t_next = min(r.end_s for r in run.running.values())
            if not self.sim:
                waits = self._release_times(run, guards=True)
                if t_next == math.inf and not waits:  # a guard nothing can release any more
                    for r in run.running.values():
                        self._released(r, run.alternative, never=True)
                    t_next = self.now()
                self.t = min([t_next, *waits, *self._alarm_wait()])
            for _, r in sorted(run.running.items(), key=lambda kv: (kv[1].end_s, kv[0])):
                if r.end_s <= self.now() + 1e-9:
                    self._end(run, r)

    def _released(self, r: _Running, alternative: int, never: bool = False) -> None:
        """On the symbolic clock, a staged drive: at its release its skill runs (its robot has
        waited near the station) and ends its last leg later; when nothing will release it, it
        fails now and the robot stays where it was."""
        if r.guard is None or r.outcome is not None:
            return
        state = None if never else r.guard.released()
        if state is True:
            ctx = self.port.context(r.step.robot, alternative)
            r.outcome = get_skill(r.step.call.skill).run(ctx, r.step.call)
            leg = stage_s(r.step.estimate_s)
            r.end_s = max(r.start_s + r.step.estimate_s, self.now() + leg)
            if not r.outcome.ok:
                r.end_s = self.now()
        elif state is None:
            r.end_s = self.now()
            station = str(r.step.call.binding["station"])
            stayed = DriveFailed(DriveFailure.HOLDER_STAYED, r.step.robot, station)
            r.outcome = SkillResult(r.step.call, Outcome.EXECUTION_FAILED, failure=stayed)

    def _run_now(self, s: Scheduled, alternative: int, guard: Release | None) -> _Running:
        start, began = self.now(), time.time()
        if guard is not None:  # staged: waits for its release (see _released)
            return _Running(s, start, began, math.inf, None, guard=guard)
        ctx = self.port.context(s.robot, alternative)
        outcome = get_skill(s.call.skill).run(ctx, s.call)
        end = self.now() if self.sim else start + s.estimate_s
        return _Running(s, start, began, end, outcome)

    # sim in parallel: lockstep threads ------------------------------------------------------
    def _run_lockstep(self, run: _Run) -> None:
        from robots.sim.concurrent import SimClock  # the sim backend only

        if self._clock is None:
            self._clock = SimClock(self.port.backend)  # type: ignore[arg-type]
        clock = self._clock
        launch: Launch = lambda s, guard: self._spawn(clock, s, run.alternative, guard)  # noqa: E731
        try:
            while run.pending or run.running:
                self._start_ready(run, launch)
                if not run.running and (self.stopping or not self._release_times(run)):
                    break
                self._localise(run)  # the guards read the belief in this tick
                for robot, value, error in clock.advance():
                    if error is not None:
                        raise error
                    r = run.running[robot]
                    r.outcome, r.end_s = value, self.now()
                    self._end(run, r)
                for robot in clock.touching & set(run.running):
                    run.running[robot].touched = True
                self._ring()
                if self._carry_failure(run):
                    break
        finally:
            if run.running:  # an error: nothing is carried
                self._carried = []
            self._settle_clock()

    def _spawn(self, clock: Any, s: Scheduled, alternative: int, guard: Release | None) -> _Running:
        start, began = self.now(), time.time()
        ctx = self.port.context(s.robot, alternative, guard)
        skill = get_skill(s.call.skill)
        body: Callable[[], SkillResult] = lambda: skill.run(ctx, s.call)  # noqa: E731
        clock.start(s.robot, body)
        return _Running(s, start, began, guard=guard)


def _places(step: Scheduled) -> set[str]:
    b = step.call.binding
    return {str(b[k]) for k in ("station", "origin", "object") if b.get(k) is not None}


def _shares(carried: Scheduled, s: Scheduled) -> bool:
    """Whether ``s`` names a station or an object that the carried step ``carried`` does (a
    plan made as if that step had ended: ``s`` waits for it to end)."""
    return bool(_places(carried) & _places(s) - {OFF_STATION})
