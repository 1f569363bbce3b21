"""A long-lived fleet that takes orders while its robots work.

One :class:`~planner.execution.executor.Executor` (one world, dispatcher, clock and world store)
runs the conjunction of the orders in hand (:func:`planner.orders.goals.conjunction`). When an
order arrives or is cancelled, the executor's progress hook raises :class:`OrdersChanged` as the
next step is about to start: no new step starts, the running ones finish and commit (the
dispatcher's stop), then the fleet plans the new conjunction, warm-started from what was left of
the plan (not a replan of the budget). What is planned first: the orders in hand by priority
(higher first), then deadline (earliest due first), then submission, at most
:data:`MERGE_PER_ROBOT` per acting robot in one plan; the rest wait, queued.

An order is done when its clauses hold after a step serving it commits; running once such a
step starts; failed (the executor's reason) when it cannot be reached: a plan of several orders
that fails is followed by each of its unfinished orders planned alone, so one bad order fails
alone. Cancel takes an order's clauses out of the goal; an object a robot holds for it is put
down on the station surface nearest to the robot (``put_down``).

Every change of an order is a row of the world store's order log (on disk when the change is
made), so :func:`open_fleet` with ``resume=True`` continues after a crash, ``kill -9``
included: the world from the store, the truth from the physics checkpoint of the last step.
"""

from __future__ import annotations

import bisect
import logging
import threading
import time
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path

from domain.errors import SkillplanError
from domain.goals.goal import Goal
from domain.world.model import World
from planner.execution.executor import Executor, StepRecord
from planner.execution.options import RunOptions
from planner.orders.admission import check_order, parse_order, robot_id
from planner.orders.book import OrderBook, Subscriber
from planner.orders.errors import OrderError, OrderRefused
from planner.orders.goals import conjunction, serving, things
from planner.orders.model import Order, OrderEvent, OrderState
from planner.orders.putdown import PutDowns
from planner.orders.runtime import Runtime, open_runtime
from planner.orders.steps import Arrival, RunningPlan, StepRow
from planner.planning import PlanResult
from skills.results import SkillCall

log = logging.getLogger(__name__)
MERGE_PER_ROBOT = 1  # orders planned together per acting robot (the rest wait, queued): more
# lets the makespan objective put an old order last again at every merge (seed 0, 40 orders: p95
# latency 324 s with 2 a robot, 217 s with 1)
TICK_S = 0.5  # [s of wall time] how often a paced fleet looks for new orders between steps


class OrdersChanged(Exception):
    """The orders in hand changed: the running steps finish, then the fleet plans again."""


class _Closing(OrdersChanged):
    """The fleet is closing: the running steps finish, nothing more starts."""


class Fleet:
    """Orders in, robots at work: see the module doc. Thread-safe: :meth:`submit` and
    :meth:`cancel` may be called from any thread while :meth:`start`'s worker runs."""

    def __init__(
        self,
        rt: Runtime,
        orders: Iterable[Order] = (),
        events: Iterable[OrderEvent] = (),
        merge: bool = True,
    ) -> None:
        """merge: plan new orders into the running plan (False: each order waits until the
        fleet is idle and runs alone, in submission order: the batch baseline of the bench)."""
        self.rt = rt
        self.merge = merge
        self.executor: Executor = rt.executor
        self.executor.progress = self._on_step
        self.executor.committed = self._on_commit
        self.executor.dispatcher.alarm = self._on_alarm
        self.executor.dispatcher.carry = True  # symbolic: no drain at a merge (sim: drains)
        self.executor.planned = self._on_plan
        self._lock = threading.RLock()
        self._wake = threading.Condition(self._lock)
        self.book = OrderBook(rt, orders, events)
        self._changed = False
        self._closed = False
        self._busy = False
        self._suspects: list[str] = []  # unfinished orders of a failed merge: planned alone
        self._putdowns = PutDowns()
        self._serving_ids: list[str] = []
        self._plan: RunningPlan | None = None
        self._hint: tuple[SkillCall, ...] = ()
        self._history: list[StepRow] = []  # the steps committed, for the Gantt
        # by robot: the step running, the orders it serves, its start and estimated end [s]
        self._running: dict[str, tuple[SkillCall, tuple[str, ...], float, float]] = {}
        self._arrivals: list[Arrival] = []
        self.refusals: list[tuple[Arrival, str]] = []  # arrivals refused (run_until_idle)
        self.drain_idle_s = 0.0  # [robot s] robots idle while running steps finished for a merge
        self._halt_s = 0.0
        self._snapshot = self.executor.world.copy()
        self._pace: float | None = None
        self._anchor = (time.monotonic(), self.now_s())
        self._thread: threading.Thread | None = None
        self.error: BaseException | None = None  # what stopped the worker (a bug)
        for o in self.book.orders.values():
            if not o.state.final:
                self.book.goals[o.id] = parse_order(o.goal, o.robot, self._snapshot, rt.acting)

    # reading ------------------------------------------------------------------------------------
    @property
    def folder(self) -> Path:
        """The fleet's run folder (run.json, world.sqlite, trace.jsonl, physics/)."""
        return self.rt.folder

    @property
    def world(self) -> World:
        """A copy of the robots' world model (belief) as of the last step start or commit."""
        with self._lock:
            return self._snapshot.copy()

    def now_s(self) -> float:
        """The fleet's clock [s]: simulated time (symbolic clock or physics)."""
        with self._lock:
            if self._pace is not None and not self._busy:
                wall0, sim0 = self._anchor
                self.rt.advance_to(sim0 + (time.monotonic() - wall0) * self._pace)
            return self.rt.now()

    def orders(self) -> list[Order]:
        """Every order, in submission order."""
        with self._lock:
            return self.book.all()

    def order(self, order_id: str) -> Order:
        """The order ``order_id``; OrderError naming the known ids when there is none."""
        with self._lock:
            return self.book.get(order_id)

    def events_since(self, index: int) -> list[OrderEvent]:
        """The order events from ``index`` on (0: all)."""
        with self._lock:
            return self.book.events[max(index, 0) :]

    def subscribe(self, callback: Subscriber) -> Callable[[], None]:
        """Call ``callback(event)`` for every later order event (from the thread that made it,
        under the fleet's lock: keep it short). Returns a function that unsubscribes."""
        with self._lock:
            self.book.subscribers.append(callback)

        def unsubscribe() -> None:
            with self._lock:
                if callback in self.book.subscribers:
                    self.book.subscribers.remove(callback)

        return unsubscribe

    def schedule(self) -> list[dict[str, object]]:
        """Per step, for a Gantt: robot, skill, orders (the ids it serves), start_s, end_s [s on
        the fleet's clock] and state: ``done`` / ``failed`` (committed), ``running`` (end: its
        estimate) or ``planned`` (the plan's estimate)."""
        with self._lock:
            rows = [r.to_json() for r in self._history]
            for call, serves, start, end in self._running.values():
                rows.append(StepRow.of(call, serves, start, end, "running").to_json())
            if self._plan is not None:
                rows.extend(self._plan.rows())
            return rows

    def to_json(self) -> dict[str, object]:
        """The fleet at a glance: its clock, orders, Gantt rows and the index of the next
        event (for ``events_since``)."""
        with self._lock:
            return {
                "now_s": round(self.now_s(), 3),
                "running": self._thread is not None and not self._closed,
                "orders": [o.to_json() for o in self.orders()],
                "schedule": self.schedule(),
                "next_event": len(self.book.events),
            }

    # orders in ----------------------------------------------------------------------------------
    def submit(
        self,
        goal: str,
        priority: int = 0,
        robot: str | None = None,
        deadline_s: float | None = None,
        *,
        at_s: float | None = None,
    ) -> Order:
        """Take an order: ``goal`` (goal text), ``priority`` (higher first), ``robot`` (only it
        acts for the order), ``deadline_s`` (finish within this long [s]). Refused with
        :class:`OrderRefused` (a bad goal, a contradiction with an order in hand, out of every
        acting robot's reach) before anything is recorded. at_s: the arrival time on the
        fleet's clock (default now)."""
        if deadline_s is not None and not deadline_s > 0:
            raise OrderRefused(
                f"deadline_s must be > 0 s, found {deadline_s!r}; leave it out for no deadline"
            )
        with self._lock:
            if self._closed:
                raise OrderError(
                    "the fleet is closed; open it again (open_fleet(..., resume=True))"
                )
            world, acting = self._snapshot, self.rt.acting
            rid = None if robot is None else robot_id(robot, world, acting)
            parsed = parse_order(goal, rid, world, acting)
            check_order(parsed, world, acting, self.executor.geometry, self.book.in_hand())
            now = self.now_s() if at_s is None else at_s
            order = Order(
                self.book.next_id(), goal, int(priority), rid, deadline_s, submitted_s=now
            )
            if parsed.holds(world):
                order = order.changed(state=OrderState.DONE, finished_s=now, started_s=now)
                self.book.emit(order, "already true when submitted")
            else:
                self.book.goals[order.id] = parsed
                self.book.emit(order, f"priority {priority}")
                self._changed = self._changed or self.merge
            self._wake.notify_all()
            return order

    def cancel(self, order_id: str) -> Order:
        """Cancel an order not finished: its clauses leave the goal; a robot holding its object
        puts it down once its running step ends (``put_down``, an event). OrderError for an
        unknown or finished order."""
        with self._lock:
            order = self.book.get(order_id)
            if order.state.final:
                raise OrderError(
                    f"order {order_id} is already {order.state.value} and cannot be cancelled"
                )
            goal = self.book.goals.pop(order_id)
            was = order.state
            order = order.changed(
                state=OrderState.CANCELLED,
                finished_s=self.now_s(),
                reason="cancelled by the operator",
                eta_s=None,
            )
            self.book.emit(order, f"cancelled while {was.value}")
            if was is OrderState.RUNNING:
                self._putdowns.later(order_id, goal)
            self._changed = True
            self._wake.notify_all()
            return order

    # running ------------------------------------------------------------------------------------
    def start(self, pace: float | None = 1.0) -> None:
        """Run the fleet in a worker thread until :meth:`close`. pace: simulated seconds per
        wall second the clock keeps to at most (None: as fast as it computes)."""
        with self._lock:
            if self._thread is not None:
                raise OrderError("the fleet is already running")
            self._pace = pace
            self._anchor = (time.monotonic(), self.rt.now())
            self._thread = threading.Thread(target=self._loop, name="fleet", daemon=True)
            self._thread.start()

    def close(self) -> None:
        """Stop: the running steps finish and commit, then the store and backend close."""
        with self._lock:
            self._closed = self._changed = True
            self._wake.notify_all()
            thread = self._thread
        if thread is not None:
            thread.join()
        if not self.rt.closed:
            self.executor.dispatcher.finish_carried()  # the steps still running end, committed
        self.rt.close()

    def __enter__(self) -> Fleet:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def run_until_idle(
        self, arrivals: Sequence[Arrival] = (), cancels: Sequence[tuple[float, str]] = ()
    ) -> list[Order]:
        """Without a thread: take ``arrivals`` as the clock passes their times (a refused one
        goes to :attr:`refusals`) and make the ``cancels`` ((time [s], order id)) at theirs
        (one of an order finished by then is left out), jump the clock to the next arrival
        when nothing is in hand, and return every order once all are finished and no arrival
        is left."""
        with self._lock:
            for a in arrivals:
                bisect.insort(self._arrivals, a, key=lambda x: x.at_s)
            for at, oid in cancels:
                bisect.insort(self._arrivals, Arrival(at, "", cancel=oid), key=lambda x: x.at_s)
        while True:
            with self._lock:
                self._deliver_due()
                if not self._in_hand():
                    self.executor.dispatcher.finish_carried()
                    if not self._in_hand() and not self._arrivals:
                        break
                    if self._in_hand():
                        continue
                    self.rt.advance_to(self._arrivals[0].at_s)
                    continue
            self._cycle()
        return self.orders()

    def _loop(self) -> None:
        try:
            while True:
                with self._lock:
                    if self._closed:
                        return
                    if not self._in_hand():
                        self.executor.dispatcher.finish_carried()
                        self._wake.wait(0.5)
                        continue
                self._cycle()
        except BaseException as e:  # a bug: said, and kept for the caller
            log.exception("the fleet's worker stopped")
            self.error = e

    def _cycle(self) -> None:
        """Plan and run the orders in hand once: until they are reached, fail, or change."""
        with self._lock:
            ids = self._plan_set()
            goals = [self.book.goals[i] for i in ids] + self._putdowns.goals()
            if not goals:
                self.executor.dispatcher.finish_carried()
                return
            goal = conjunction(
                [g if isinstance(g, Goal) else Goal((g,)) for g in goals], " and ".join(ids)
            )
            self._changed, self._busy = False, True
            self._serving_ids = ids
            hint, self._hint = self._hint, ()
        failure: str | None = None  # why the orders ``ids`` were not reached (None: reached, cut)
        try:
            result = self.executor.run(goal, hint)
            self.executor.dispatcher.finish_carried()  # a plan not made leaves some running
            failure = None if result.ok else result.message
        except _Closing:
            pass
        except OrdersChanged:
            with self._lock:
                self._count_drain()
        except SkillplanError as e:  # bad input found while planning: the orders' fault
            log.warning("orders %s: %s", ", ".join(ids), e)
            failure = str(e)
        finally:
            with self._lock:
                self._busy = False
                self._anchor_idle()
                self._hint = self._plan.rest() if self._plan is not None else ()
                self._plan = None
                self._settle(ids, failure)

    # hooks (the worker's thread, inside executor.run) -------------------------------------------
    def _on_step(self, k: int, n: int, call: SkillCall, elapsed_s: float) -> None:
        self._keep_pace()
        with self._lock:
            self._snapshot = self.executor.world.copy()
            if self._closed:
                raise _Closing()
            if self._plan is None:
                self._new_plan()
            self._deliver_due()
            if self._changed:
                raise self._stop()
            p = self._plan
            assert p is not None
            now = self.rt.now()
            p.started.add(k - 1)
            serves = p.serves[k - 1] if k - 1 < len(p.serves) else ()
            for oid in serves:
                o = self.book.orders.get(oid)
                if o is not None and o.state in (OrderState.QUEUED, OrderState.PLANNED):
                    self.book.emit(
                        o.changed(state=OrderState.RUNNING, started_s=now),
                        f"{call.skill} by {call.binding.get('robot')}",
                    )
            start, end, robot = p.times[k - 1]
            self._running[robot] = (call, tuple(serves), now, now + (end - start))

    def _on_plan(self, plan: PlanResult) -> None:
        """The executor made a plan (the first, or a replan after a failure)."""
        with self._lock:
            if plan.solved:
                self._new_plan()

    def _on_alarm(self, now: float) -> float | None:
        """The dispatcher's clock reached the time asked for: the next arrival (without a
        thread), or the next tick of a paced clock. A change of the orders stops the run."""
        self._keep_pace()
        with self._lock:
            self._deliver_due()
            if self._closed:
                raise _Closing()
            if self._changed:
                raise self._stop()
            if self._pace is not None:
                return now + TICK_S * self._pace
            if not self._arrivals:
                return None
            return self._arrivals[0].at_s - self.rt.offset_s  # on the dispatcher's clock

    def _on_commit(self, record: StepRecord) -> None:
        self._keep_pace()
        with self._lock:
            self._snapshot = world = self.executor.world.copy()
            robot = str(record.result.call.binding.get("robot"))
            now = self.rt.now()
            _, serves, start, _ = self._running.pop(robot, (None, (), now, now))
            state = "done" if record.result.ok else "failed"
            self._history.append(StepRow.of(record.result.call, serves, start, now, state))
            for oid in serves:
                self._check_done(oid, world, now)
            self._putdowns.prune(world)
            self._deliver_due()

    # internals (under the lock) -----------------------------------------------------------------
    def _stop(self) -> OrdersChanged:
        """The stop for a change of the orders; the robots' wait while the running steps
        finish is counted from now (:attr:`drain_idle_s`)."""
        self._halt_s = self.rt.now()
        return OrdersChanged()

    def _count_drain(self) -> None:
        """Add the robot time idle between the last stop and the end of its drain: each acting
        robot from the stop, or the end of its step running then, to the last such end."""
        end, t0 = self.rt.now(), self._halt_s
        for robot in self.rt.acting:
            ends = [r.end_s for r in self._history if r.robot == robot and r.end_s > t0]
            self.drain_idle_s += end - max([t0, *ends])

    def _new_plan(self) -> None:
        """The executor made a plan: what each step serves, and each order's ETA."""
        plan = self.executor.last_plan
        assert plan is not None
        goals = self.book.goals
        about = {i: things(goals[i]) for i in self._serving_ids if i in goals}
        serves = serving(plan.calls, about)
        steps = plan.schedule.steps if plan.schedule is not None else ()
        times = [(s.start_s, s.end_s, s.robot) for s in steps]
        if len(times) != len(plan.calls):
            times = [(0.0, 0.0, str(c.binding.get("robot"))) for c in plan.calls]
        base = self.rt.now()
        self._plan = RunningPlan(plan.calls, serves, base, times)
        ends = {
            oid: max((base + times[i][1] for i, s in enumerate(serves) if oid in s), default=None)
            for oid in about
        }
        self.book.planned(list(about), ends)

    def _settle(self, ids: Sequence[str], failure: str | None) -> None:
        """After a run of the orders ``ids``: done what holds; put-downs of cancelled orders;
        a ``failure`` (alone: the order failed; in a merge: each planned alone next)."""
        world = self._snapshot = self.executor.world.copy()
        now = self.rt.now()
        under_way = {o for _, serves, _, _ in self._running.values() for o in serves}
        for oid in ids:  # one a step still runs for is done when that step commits
            if oid not in under_way:
                self._check_done(oid, world, now)
        self._putdowns.prune(world)
        for oid in self._putdowns.due():
            needed = set().union(*(things(g) for g in self.book.goals.values()))
            said = self._putdowns.now(oid, world, needed)
            if said:
                where = ", ".join(said)
                self.book.emit(self.book.orders[oid].changed(put_down=where), f"put down: {where}")
                self._changed = True
        if failure is None:
            return
        left = [i for i in ids if i in self.book.goals]
        if not left and self._putdowns.clauses:  # only put-downs failed: leave the objects held
            log.warning("put-down failed: %s", failure)
            self._putdowns.clear()
        if len(left) == 1 or (left and left[0] in self._suspects):
            oid = left[0]
            self.book.fail(oid, failure, now)
            if oid in self._suspects:
                self._suspects.remove(oid)
        elif left:
            self._suspects = left + [s for s in self._suspects if s not in left]

    def _check_done(self, oid: str, world: World, now: float) -> None:
        if not self.book.finish_if_done(oid, world, now):
            return
        if oid in self._suspects:
            self._suspects.remove(oid)
        if self.merge and any(i not in self._serving_ids for i in self.book.goals):
            self._changed = True  # room in the plan: the next order queued joins it

    def _plan_set(self) -> list[str]:
        """The orders planned next: one suspect alone, else the first by priority, deadline and
        submission, at most :data:`MERGE_PER_ROBOT` per acting robot."""
        if self._suspects:
            return self._suspects[:1]
        return self.book.next_set(self.merge, MERGE_PER_ROBOT * max(1, len(self.rt.acting)))

    def _in_hand(self) -> bool:
        return bool(self.book.goals or self._putdowns)

    def _deliver_due(self) -> None:
        now = self.rt.now()
        while self._arrivals and self._arrivals[0].at_s <= now + 1e-9:
            a = self._arrivals.pop(0)
            if a.cancel is not None:
                if not self.book.get(a.cancel).state.final:
                    self.cancel(a.cancel)
                continue
            try:
                self.submit(a.goal, a.priority, a.robot, a.deadline_s, at_s=a.at_s)
            except OrderRefused as e:
                self.refusals.append((a, str(e)))

    def _keep_pace(self) -> None:
        """In the worker with a pace: wait until the wall clock catches the simulated one (an
        order or a cancel cuts the wait short)."""
        if self._pace is None:
            return
        with self._lock:
            wall0, sim0 = self._anchor
            while not (self._changed or self._closed):
                ahead = (self.rt.now() - sim0) / self._pace - (time.monotonic() - wall0)
                if ahead <= 0:
                    break
                self._wake.wait(min(ahead, 0.5))

    def _anchor_idle(self) -> None:
        """Paced: the clock may lag the wall after computing; idle time counts from now."""
        if self._pace is not None:
            self._anchor = (time.monotonic(), self.rt.now())


def open_fleet(
    source: str | Path,
    *,
    robot: str | None = None,
    backend: str = "symbolic",
    folder: Path,
    options: RunOptions | None = None,
    resume: bool = False,
    merge: bool = True,
) -> Fleet:
    """A fleet over scenario ``source`` (a bundled name or a .toml path) with the ``robot``
    choice of :func:`planner.open_session`, on ``backend`` (``symbolic`` or ``sim``), keeping
    its run folder in ``folder`` (empty or absent; ``resume=True``: the folder of a fleet that
    stopped or crashed, continued with its orders). options: how steps run (seed, faults,
    planner, replanning budget); its backend is ``backend``. merge: see :class:`Fleet`."""
    rt, orders, events = open_runtime(source, robot, backend, Path(folder), options, resume)
    fleet = Fleet(rt, orders, events, merge)
    return fleet
