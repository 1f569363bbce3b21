"""What a fleet runs on: the session, backend (the truth), world store, trace and executor of
its run folder, made new or restored after a crash (:func:`open_runtime`), and its clock.

The run folder is a run's (:mod:`planner.execution.run_dir`): run.json (``fleet: true``, the
scenario, robot choice and run options), world.sqlite (world, journal and the order log),
trace.jsonl, physics/ (the truth's checkpoint per committed step). A resume takes the belief
from the store, the truth from the checkpoint of its last step, the orders from the order log
and the clock from the last time recorded (order log or trace).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field, replace
from pathlib import Path

from domain.errors import BadInputError
from domain.store.world_store import WorldStore
from planner.execution.backends import BackendOptions, make_backend
from planner.execution.executor import Executor
from planner.execution.options import RunOptions
from planner.execution.resume import open_run_folder, read_trace, restore_physics, resumed_faults
from planner.execution.run_dir import new_run_dir, run_meta, write_json
from planner.execution.session import ROUTES, Session, open_session
from planner.execution.trace import Trace
from planner.orders.model import Order, OrderEvent, OrderState
from scenarios.loader import scenario_ref
from skills.context import Backend

log = logging.getLogger(__name__)


@dataclass
class Runtime:
    session: Session
    backend: Backend
    store: WorldStore
    trace: Trace
    executor: Executor
    folder: Path
    offset_s: float = 0.0  # the fleet's clock minus the backend's (sim: idle time jumped)
    closed: bool = field(default=False)

    @property
    def acting(self) -> list[str]:
        return self.session.acting

    def now(self) -> float:
        """The fleet's clock [s]."""
        return self.executor.dispatcher.now() + self.offset_s

    def advance_to(self, t: float) -> None:
        """Move the clock on to ``t`` [s] while no step runs (never back)."""
        gap = t - self.now()
        if gap <= 0:
            return
        if self.backend.name == "sim":
            self.offset_s += gap
        else:
            self.executor.dispatcher.t += gap

    def close(self) -> None:
        if not self.closed:
            self.closed = True
            self.backend.close()
            self.store.close()
            self.trace.close()


def open_runtime(
    source: str | Path,
    robot: str | None,
    backend: str,
    folder: Path,
    options: RunOptions | None,
    resume: bool,
) -> tuple[Runtime, list[Order], list[OrderEvent]]:
    """The runtime of a new fleet in ``folder``, or (``resume``) of the one it holds."""
    if resume:
        return _resume(folder)
    opts = (options or RunOptions()).changed(backend=backend, run_dir=folder)
    session = open_session(source, robot)
    path = new_run_dir(folder, str(source))
    meta = run_meta(
        scenario=scenario_ref(str(source)), robot=robot, goal="", fleet=True, **opts.to_json()
    )
    write_json(path / "run.json", meta)
    store = WorldStore.create(path / "world.sqlite", session.world, meta)
    return (
        _runtime(
            session,
            opts,
            store,
            path,
            0,
            BackendOptions(opts.fault_plan(), opts.seed, path, None, opts.perception),
        ),
        [],
        [],
    )


def _resume(folder: Path) -> tuple[Runtime, list[Order], list[OrderEvent]]:
    run = open_run_folder(folder)
    if not run.meta.get("fleet"):
        raise BadInputError(
            f"{folder} is the folder of a single run, not of a fleet; resume it with `skillplan run --resume {folder}`"
        )
    session = open_session(run.meta["scenario"], run.meta.get("robot"))
    opts = replace(RunOptions.from_json(run.meta), run_dir=folder)
    store = WorldStore.open(folder / "world.sqlite")
    session.world = store.world()
    first = store.last_step()
    backend_opts = BackendOptions(
        resumed_faults(run), opts.seed + first, folder, None, opts.perception
    )
    rt = _runtime(session, opts, store, folder, first, backend_opts)
    if restore_physics(rt.backend, run, first):
        log.info("fleet %s resumed after step %d: truth restored", folder, first)
    rt.backend.step = first
    rt.trace.write("resume", after_step=first)
    orders: dict[str, Order] = {}
    events: list[OrderEvent] = []
    clock = 0.0
    for _, record, t in store.order_log():
        order = Order.from_json(record)
        old = orders.get(order.id)
        if old is None or old.state is not order.state:
            events.append(OrderEvent(len(events), order.id, order.state, t, "(before the restart)"))
        orders[order.id] = order
        clock = max(clock, t)
    for e in read_trace(folder / "trace.jsonl"):
        if e.get("event") == "step_end" and isinstance(e.get("t"), int | float):
            clock = max(clock, float(e["t"]))
    rt.advance_to(clock)
    for o in orders.values():  # in flight at the crash: planned again
        if o.state in (OrderState.PLANNED, OrderState.RUNNING):
            orders[o.id] = o.changed(eta_s=None)
    return rt, list(orders.values()), events


def _runtime(
    session: Session,
    opts: RunOptions,
    store: WorldStore,
    folder: Path,
    first: int,
    backend_opts: BackendOptions,
) -> Runtime:
    truth = make_backend(opts.backend, session.world.copy(), session.profiles, backend_opts)
    trace = Trace(folder / "trace.jsonl")
    executor = Executor(
        session.world,
        truth,
        session.profiles,
        session.robots,
        opts.planner,
        opts.max_replans,
        store,
        trace,
        None,
        opts.seed,
        first_step=first,
        concurrency=opts.concurrency,
        routes=ROUTES,
        geometry=session.check(),
    )
    return Runtime(session, truth, store, trace, executor, folder)
