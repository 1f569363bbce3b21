"""Dispatching a plan's steps by its partial order, several robots at once.

A step is dispatched when its robot is free and the steps it waits for are done (a drive
released by another robot leaving its destination: once that one has started, timed as the
schedule says; see :mod:`planner.planning.schedule`), in plan order; in the sim, navigation
waits for robots in the way. A staged drive starts
without waiting for its release: the skill waits near the station for its guard
(:class:`_Release`), which the dispatcher releases as it would have started an unstaged one.
``sequential`` runs one step at a time in plan order. Time is one clock:

- ``sim``: the physics. In parallel every running skill has a thread in lockstep with the
  stepping loop (:mod:`robots.sim.concurrent`): deterministic for a seed. Robot-robot contact
  fails the steps of the robots that touched. Sequential runs skills in this thread, as before.
- ``symbolic``: a simulated clock. A step's skill runs (conditions, declared effects) when it is
  dispatched and ends its estimated duration later (a staged drive: no earlier than its last
  leg after its release).

Each step commits (world + journal + trace) when it ends, in the order steps end. When one
fails, no new step starts; the running ones finish and commit; then the executor observes and
replans for all robots.
"""

from __future__ import annotations

import functools
import itertools
import logging
import math
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any, Literal

from planner.planning import PlanResult
from planner.planning.schedule import Schedule, Scheduled, schedule, stage_s
from robots.profiles import get_profile
from robots.sim.base.routes import route_points
from skills.library import get_skill
from skills.results import Outcome, SkillResult

if TYPE_CHECKING:
    from planner.execution.executor import Executor

log = logging.getLogger(__name__)

Concurrency = Literal["parallel", "sequential"]
CONCURRENCY: tuple[Concurrency, ...] = ("parallel", "sequential")
CONTACT_STEP = "no contact with another robot"
RELEASE_SLACK_S = 60.0  # [s] a staged drive waits this much longer than twice the planned wait
LEAVE_M = 1.0  # [m] from its dock: a robot driving away has left the station


@dataclass
class _Running:
    step: Scheduled
    start_s: float
    began: float  # wall clock [s since the epoch]
    end_s: float = 0.0
    outcome: SkillResult | None = None
    touched: bool = False
    guard: _Release | None = None  # a staged drive's


class _Release:
    """The guard of a staged drive (:class:`skills.context.Guard`): released once every drive it
    waits for has started, the release lag has passed and that robot has left the station;
    never once the run stops (a step failed or a stop was asked) before one of them started,
    or when one of them ended with its robot still there."""

    def __init__(
        self,
        d: Dispatcher,
        s: Scheduled,
        sched: Schedule,
        started: dict[int, float],
        done: set[int],
    ) -> None:
        self.d, self.s, self.sched, self.started, self.done = d, s, sched, started, done
        self.timeout_s = 2 * ((s.entry_s or s.start_s) - s.start_s) + RELEASE_SLACK_S
        self.at: float | None = None  # when it was released [s]

    @functools.cached_property
    def ways_out(self) -> tuple[tuple[tuple[float, float], tuple[float, float]], ...]:
        """The routes (layout alone) the drives it waits for take, as segments; asked by a
        skill that goes to wait somewhere."""
        return tuple(w for i in self.s.released_by for w in self._ways(self.sched.steps[i]))

    def _ways(self, other: Scheduled) -> list[tuple[tuple[float, float], tuple[float, float]]]:
        world, b = self.d.ex.world, other.call.binding
        robot = world.robot(other.robot)
        model = self.d.ex.profiles[robot.model].model
        ends = []
        for key in ("origin", "station"):
            st = world.stations.get(str(b.get(key)))
            ends.append(model.base_at(st.pose) if st is not None else robot.pose)
        points = route_points(world, get_profile(robot.model), ends[0], ends[1])
        return list(itertools.pairwise(points)) or [((ends[0].t[0], ends[0].t[1]),) * 2]

    def released(self) -> bool | None:
        if self.at is not None:
            return True
        for i in self.s.released_by:
            if i not in self.started:
                return None if self.d.stopping else False
            if self.d.now() < self.started[i] + self.s.lag_s(i) - 1e-9:
                return False
            if not self.d._has_left(self.sched.steps[i]):
                return None if i in self.done else False
        self.at = self.d.now()
        self.d.ex.trace.write(
            "released", robot=self.s.robot, plan_step=self.s.index + 1, t=round(self.at, 4)
        )
        return True

    def times(self) -> list[float]:
        """When it may be released next, as far as the clock goes [s]."""
        return [self.started[i] + self.s.lag_s(i) for i in self.s.released_by if i in self.started]


class Dispatcher:
    """Runs plans for an :class:`~planner.execution.executor.Executor` on one clock."""

    def __init__(self, ex: Executor, mode: Concurrency) -> None:
        if mode not in CONCURRENCY:
            raise ValueError(f"concurrency must be one of {CONCURRENCY}, not {mode!r}")
        self.ex, self.mode = ex, mode
        self.sim = ex.backend.name == "sim"
        self.t = 0.0  # the symbolic clock [s]
        self.first: float | None = None
        self.last = 0.0
        self.contacts = 0
        self._wall0 = time.perf_counter()
        self._halt: BaseException | None = None  # raised by the progress callback (a stop)
        self.failed = False  # a step of this plan failed: no new step starts

    @property
    def makespan_s(self) -> float:
        """From the first step's start to the last step's end [s of simulated time]."""
        return 0.0 if self.first is None else self.last - self.first

    def now(self) -> float:
        return self.ex.backend.sim_time() if self.sim else self.t

    @property
    def stopping(self) -> bool:
        """No new step starts: one failed, or a stop was asked."""
        return self.failed or self._halt is not None

    def run_plan(self, result: PlanResult, attempt: int, alternative: int) -> SkillResult | None:
        """Run the plan's steps; the first failed SkillResult, or None when all succeeded."""
        self.failed = False
        sched = result.schedule or schedule(self.ex.world, result.calls)
        if self.sim and self.mode == "parallel" and len({s.robot for s in sched.steps}) > 1:
            failed = self._run_lockstep(sched, attempt, alternative)
        else:  # symbolic, sequential or one robot: no threads
            failed = self._run_events(sched, attempt, alternative)
        self._halted()
        return failed

    # readiness ------------------------------------------------------------------------------
    def _ready(
        self,
        s: Scheduled,
        sched: Schedule,
        started: dict[int, float],
        done: set[int],
        busy: set[str],
    ) -> bool:
        if s.robot in busy:
            return False
        if self.mode == "sequential":
            return not busy and all(i in done for i in range(s.index))
        for i in s.after:
            if i in done:
                continue
            if i in s.released_by and s.staged:
                continue  # its skill waits for the release (_Release)
            if i not in s.released_by or i not in started:
                return False
            lag = s.lag_s(i)
            if self.now() < started[i] + lag - 1e-9 or not self._has_left(sched.steps[i]):
                return False
        return True

    def _has_left(self, s: Scheduled) -> bool:
        """Whether a drive's robot is away from the station it leaves (localisation; the
        robot's belief then has it at no station). The symbolic backend moved it already,
        unless the drive failed."""
        origin = str(s.call.binding.get("origin"))
        world = self.ex.world
        if origin not in world.stations:
            return True
        if not self.sim:
            return world.robot(s.robot).station != origin
        robot = world.robot(s.robot)
        here = self.ex.backend.primitives(s.robot).base_pose()
        dock = self.ex.profiles[robot.model].model.base_at(world.stations[origin].pose)
        if here.distance(dock) < LEAVE_M:
            return False
        world.move_robot(s.robot, here, None)
        return True

    def _release_times(
        self,
        pending: list[Scheduled],
        sched: Schedule,
        started: dict[int, float],
        running: Iterable[_Running] = (),
    ) -> list[float]:
        out: list[float] = []
        if self.mode == "sequential":
            return out
        for s in pending:
            for i in s.released_by:
                if i in started:
                    out.append(started[i] + s.lag_s(i))
        for r in running:
            if r.guard is not None and r.outcome is None:
                out += r.guard.times()
        return [t for t in out if t > self.now() + 1e-9]

    # bookkeeping ----------------------------------------------------------------------------
    def _announce(self, s: Scheduled, n: int) -> bool:
        """Tell the progress callback that ``s`` is about to start. An exception from it (a
        stop request) keeps ``s`` and every later step from starting; the running steps
        finish and commit, then it is raised (see :meth:`_halted`)."""
        if self.ex.progress is None:
            return True
        try:
            self.ex.progress(s.index + 1, n, s.call, time.perf_counter() - self._wall0)
        except Exception as e:  # re-raised once nothing runs
            self._halt = e
            return False
        return True

    def _halted(self) -> None:
        if self._halt is not None:
            halt, self._halt = self._halt, None
            raise halt

    def _begin(self, s: Scheduled, n: int, start: float) -> None:
        if self.first is None:
            self.first = start
        self.ex.trace.write("step_start", robot=s.robot, plan_step=s.index + 1, t=round(start, 4))

    def _end(self, run: _Running, attempt: int) -> SkillResult:
        outcome = run.outcome
        assert outcome is not None
        if run.touched and outcome.ok:
            reason = f"{run.step.robot} touched another robot"
            outcome = replace(
                outcome, outcome=Outcome.EXECUTION_FAILED, failed_step=CONTACT_STEP, reason=reason
            )
        self.last = max(self.last, run.end_s)
        self.ex.commit_step(outcome, attempt, run.began, run.start_s, run.end_s)
        self.ex.trace.write(
            "step_end", robot=run.step.robot, plan_step=run.step.index + 1, t=round(run.end_s, 4)
        )
        return outcome

    # the symbolic clock, and sequential sim -------------------------------------------------
    def _run_events(self, sched: Schedule, attempt: int, alternative: int) -> SkillResult | None:
        pending = list(sched.steps)
        started: dict[int, float] = {}
        done: set[int] = set()
        running: dict[str, _Running] = {}
        failed: SkillResult | None = None
        while pending or running:
            if not self.stopping:
                for s in list(pending):
                    if self._ready(s, sched, started, done, set(running)):
                        if not self._announce(s, len(sched.steps)):
                            break
                        pending.remove(s)
                        started[s.index] = self.now()
                        guard = None
                        if s.staged and self.mode == "parallel":
                            guard = _Release(self, s, sched, started, done)
                        running[s.robot] = self._run_now(s, len(sched.steps), alternative, guard)
            if not running:
                waits = [] if self.stopping else self._release_times(pending, sched, started)
                if not waits:
                    break  # nothing can start: the goal check finds what is missing
                self.t = min(waits)
                continue
            for r in running.values():
                self._released(r, alternative)
            t_next = min(r.end_s for r in running.values())
            if not self.sim:
                waits = self._release_times(pending, sched, started, running.values())
                if t_next == math.inf and not waits:  # a guard nothing can release any more
                    for r in running.values():
                        self._released(r, alternative, never=True)
                    t_next = self.now()
                self.t = min([t_next, *waits])
            for robot, r in sorted(running.items(), key=lambda kv: (kv[1].end_s, kv[0])):
                if r.end_s <= self.now() + 1e-9:
                    del running[robot]
                    done.add(r.step.index)
                    outcome = self._end(r, attempt)
                    if not outcome.ok and failed is None:
                        failed, self.failed = outcome, True
        return failed

    def _released(self, r: _Running, alternative: int, never: bool = False) -> None:
        """On the symbolic clock, a staged drive: at its release its skill runs (its robot has
        waited near the station) and ends its last leg later; when nothing will release it, it
        fails now and the robot stays where it was."""
        if r.guard is None or r.outcome is not None:
            return
        state = None if never else r.guard.released()
        if state is True:
            ctx = self.ex.context(r.step.robot, alternative)
            r.outcome = get_skill(r.step.call.skill).run(ctx, r.step.call)
            leg = stage_s(r.step.estimate_s)
            r.end_s = max(r.start_s + r.step.estimate_s, self.now() + leg)
            if not r.outcome.ok:
                r.end_s = self.now()
        elif state is None:
            r.end_s = self.now()
            r.outcome = SkillResult(
                r.step.call,
                Outcome.EXECUTION_FAILED,
                failed_step="wait for the station",
                reason="the robot there did not leave",
            )

    def _run_now(
        self, s: Scheduled, n: int, alternative: int, guard: _Release | None = None
    ) -> _Running:
        start, began = self.now(), time.time()
        self._begin(s, n, start)
        if guard is not None:  # staged: waits for its release (see _released)
            return _Running(s, start, began, math.inf, None, guard=guard)
        ctx = self.ex.context(s.robot, alternative)
        outcome = get_skill(s.call.skill).run(ctx, s.call)
        end = self.now() if self.sim else start + s.estimate_s
        return _Running(s, start, began, end, outcome)

    # sim in parallel: lockstep threads ------------------------------------------------------
    def _run_lockstep(self, sched: Schedule, attempt: int, alternative: int) -> SkillResult | None:
        from robots.sim.concurrent import SimClock  # the sim backend only

        clock = SimClock(self.ex.backend)  # type: ignore[arg-type]
        pending = list(sched.steps)
        started: dict[int, float] = {}
        done: set[int] = set()
        running: dict[str, _Running] = {}
        failed: SkillResult | None = None
        try:
            while pending or running:
                if not self.stopping:
                    for s in list(pending):
                        if self._ready(s, sched, started, done, set(running)):
                            if not self._announce(s, len(sched.steps)):
                                break
                            pending.remove(s)
                            started[s.index] = self.now()
                            guard = _Release(self, s, sched, started, done) if s.staged else None
                            running[s.robot] = self._spawn(
                                clock, s, len(sched.steps), alternative, guard
                            )
                if not running and (
                    self.stopping or not self._release_times(pending, sched, started)
                ):
                    break
                for robot, value, error in clock.advance():
                    if error is not None:
                        raise error
                    r = running.pop(robot)
                    r.outcome, r.end_s = value, self.now()
                    done.add(r.step.index)
                    outcome = self._end(r, attempt)
                    if not outcome.ok and failed is None:
                        failed, self.failed = outcome, True
                for robot in clock.touching & set(running):
                    running[robot].touched = True
        finally:
            self.contacts += clock.contacts
            clock.close()
        return failed

    def _spawn(
        self, clock: Any, s: Scheduled, n: int, alternative: int, guard: _Release | None = None
    ) -> _Running:
        start, began = self.now(), time.time()
        self._begin(s, n, start)
        ctx = self.ex.context(s.robot, alternative, guard)
        skill = get_skill(s.call.skill)
        body: Callable[[], SkillResult] = lambda: skill.run(ctx, s.call)  # noqa: E731
        clock.start(s.robot, body)
        return _Running(s, start, began, guard=guard)


def in_flight(trace: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The steps a trace shows started and never ended (in flight at a crash), per robot."""
    open_: dict[str, dict[str, Any]] = {}
    for e in trace:
        if e.get("event") == "step_start":
            open_[str(e["robot"])] = e
        elif e.get("event") == "step_end":
            open_.pop(str(e["robot"]), None)
        elif e.get("event") == "resume":
            open_.clear()
    return [
        {"robot": r, "plan_step": e["plan_step"], "t": e["t"]} for r, e in sorted(open_.items())
    ]
