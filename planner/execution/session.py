"""The Python API: a scenario + robot choice, opened once, that plans, runs and exports goals.

``from planner import open_session`` is the short form::

    s = open_session("rotor_press")             # a bundled name or a TOML path; robot="pr2"
    p = s.plan("box on press table")            # the plan `plan --json` prints (the run's first)
    r = s.run("box on press table", backend="symbolic", faults="grasp_slip@2")  # RunResult
    s.export_pddl("out/")                       # domain.pddl + problem.pddl of the last goal

The CLI commands ``plan``, ``export-pddl`` and ``run`` call these methods (one code path), so
the same inputs give the same plan from both.

``robot`` either names a robot of the scenario (only it may act) or a robot model that takes the
place and start pose of a single-robot scenario's robot (``rotor_press`` with ``robot="pr2"``).
"""

from __future__ import annotations

import json
import logging
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from domain.errors import BadInputError
from domain.goals.goal import Goal
from domain.goals.parse import parse_goal
from domain.pddl.export import build_problem, write_pddl
from domain.pddl.temporal import write_temporal
from domain.store.world_store import WorldStore
from domain.world.entities import Robot
from domain.world.model import World
from planner.errors import PlannerError
from planner.execution.backends import BackendOptions, check_video, make_backend
from planner.execution.checked_plan import CheckedPlan
from planner.execution.executor import Executor, Progress, RunResult, StepRecord
from planner.execution.feasibility import Feasibility
from planner.execution.geometry import check_for
from planner.execution.options import RunOptions, check_planner
from planner.execution.resume import (
    in_flight,
    lost_disturbances,
    open_run_folder,
    open_store,
    read_trace,
    restore_physics,
    resumed_faults,
)
from planner.execution.run_dir import new_run_dir, run_meta, write_json
from planner.execution.trace import Trace
from planner.planning import plan
from planner.planning.costs import Durations
from planner.planning.temporal import build as build_temporal
from robots.profiles import PROFILES
from robots.sim.base.routes import MapRoutes
from scenarios.loader import Scenario, add_platform, load_scenario, scenario_ref
from skills.context import Backend
from skills.library import planning_schemas
from skills.profile import RobotProfile

log = logging.getLogger(__name__)
SKILL_PROFILES: dict[str, RobotProfile] = {name: p.skill for name, p in PROFILES.items()}
MODELS = {name: p.model for name, p in SKILL_PROFILES.items()}
ROUTES = MapRoutes()
"""The route model planning times drives with: the map navigation drives on."""


@dataclass
class Session:
    """An opened scenario: its world model (updated in place by :meth:`run`), the robots that
    may act, and the goal last planned, run or exported."""

    scenario: Scenario
    world: World
    robots: tuple[str, ...] | None  # the robots that may act (None: all)
    source: str = ""  # the scenario as given (bundled name or path)
    robot: str | None = None  # the robot choice as given
    last_goal: str | None = field(default=None, compare=False)
    _checks: dict[bool, Feasibility] = field(default_factory=dict, compare=False, repr=False)

    @property
    def profiles(self) -> Mapping[str, RobotProfile]:
        """The skill-level robot profiles by model name."""
        return SKILL_PROFILES

    def goal(self, goal_text: str) -> Goal:
        """``goal_text`` parsed against this session's world (the acting robot, when there is
        exactly one, stands in for an implied robot). Raises GoalError on bad text."""
        robot = self.robots[0] if self.robots and len(self.robots) == 1 else None
        return parse_goal(goal_text, self.world, robot)

    @property
    def acting(self) -> list[str]:
        """The robots that may act (all of the world's when none was chosen)."""
        return list(self.robots) if self.robots is not None else sorted(self.world.robots)

    def check(self, geometry: bool = True) -> Feasibility:
        """The feasibility check every plan of this session is made after, :meth:`plan`'s and
        every plan of :meth:`run` (:mod:`planner.execution.geometry`); ``geometry``: ask the
        robots' geometry (IK, sight, floor) when they have simulation models, else only the
        models' numbers (payload, gripper opening, reach shell)."""
        if geometry not in self._checks:
            self._checks[geometry] = check_for(self.world, self.profiles, geometry=geometry)
        return self._checks[geometry]

    def with_robot(self, robot: str | None) -> Session:
        """This session, or (``robot`` given) the same scenario opened fresh with that robot."""
        if robot is None:
            return self
        return _open(self.scenario, self.source, robot)

    def plan(
        self,
        goal_text: str,
        *,
        planner: str = "auto",
        robot: str | None = None,
        timeout_s: float = 60.0,
        seed: int = 0,
        geometry: bool = True,
    ) -> CheckedPlan:
        """Plan ``goal_text`` from the current world; no execution.

        planner: one of :data:`planner.planning.PLANNERS`; robot: a robot choice for this plan
        only (see the module doc); timeout_s: planning time limit [s]; seed: placement sampling;
        geometry: check reach by IK, sight and the floor on the robots' models first, as every
        plan of :meth:`run` is (False: the models' numbers only, for symbolic studies).
        Returns the plan that ``skillplan plan --json`` prints (``.to_json()``): the run's first
        plan, with what the check ruled out.
        """
        check_planner(planner)
        if timeout_s <= 0:
            raise PlannerError(f"the planning time limit must be > 0 s, found {timeout_s:g}")
        s = self.with_robot(robot)
        goal = s.goal(goal_text)
        self.last_goal = goal_text
        check = s.check(geometry)
        world = s.world.copy()  # the check's facts go on the copy planned from
        told = check.apply(world, s.acting, goal)
        result = plan(
            world,
            goal,
            s.profiles,
            routes=ROUTES,
            planner=planner,
            robots=s.robots,
            timeout_s=timeout_s,
            seed=seed,
        )
        return CheckedPlan.of(result, world, check, told)

    def export_pddl(
        self,
        out: str | Path,
        goal_text: str | None = None,
        *,
        temporal: bool = False,
        geometry: bool = True,
    ) -> tuple[Path, Path]:
        """Write ``out``/domain.pddl and ``out``/problem.pddl for ``goal_text`` (default: the
        goal last planned or run in this session); ``temporal``: PDDL 2.1 with durative actions
        whose durations are the skills' (:mod:`domain.pddl.temporal`). The problem holds the
        feasibility check's facts (``may_reach``, ``may_place``) that :meth:`plan` plans with
        (``geometry`` as there), so an outside planner solves the problem ``plan`` solves.
        Returns the two paths."""
        text = goal_text if goal_text is not None else self.last_goal
        if text is None:
            raise BadInputError("export_pddl needs a goal: pass goal_text or plan a goal first")
        goal = self.goal(text)
        self.last_goal = text
        world = self.world.copy()  # the check's facts go on the copy exported
        self.check(geometry).apply(world, self.acting, goal)
        export = build_problem(world, goal, planning_schemas(), self.robots)
        if temporal:
            timed = build_temporal(export, Durations(world, ROUTES, self.profiles))
            return write_temporal(timed, Path(out))
        return write_pddl(export, Path(out))

    def run(
        self,
        goal_text: str,
        options: RunOptions | None = None,
        *,
        progress: Progress | None = None,
        **changes: Any,
    ) -> RunResult:
        """Plan ``goal_text`` and execute it, checking every condition and replanning on failure.

        options: the :class:`RunOptions` (default ``RunOptions()``); ``changes``: fields of it
        by name, e.g. ``backend="symbolic", faults="grasp_slip@2"``; progress: called as
        ``progress(k, n, call, elapsed_s)`` before each step. The world model of this session
        is updated in place; the run folder holds run.json, world.sqlite, trace.jsonl and
        result.json (``RunResult.to_json()``).
        """
        return self.prepare_run(goal_text, options, progress=progress, **changes).execute()

    def prepare_run(
        self,
        goal_text: str,
        options: RunOptions | None = None,
        *,
        progress: Progress | None = None,
        trace: Callable[[Path], Trace] | None = None,
        **changes: Any,
    ) -> PreparedRun:
        """:meth:`run` in two halves: check the options, make the run folder (run.json,
        world.sqlite) and the backend now; ``.execute()`` runs it. trace: makes the trace
        from the path of trace.jsonl, for a caller that watches it live (the console), which
        then closes it; default a plain :class:`Trace`. Bad options raise before any file is
        written."""
        opts = (options or RunOptions()).changed(**changes)
        goal = self.goal(goal_text)
        self.last_goal = goal_text
        check_video(opts.backend, opts.video)
        folder = new_run_dir(opts.run_dir, self.source)
        backend_opts = BackendOptions(
            opts.fault_plan(), opts.seed, folder, opts.video, opts.perception
        )
        truth = make_backend(opts.backend, self.world.copy(), self.profiles, backend_opts)
        meta = run_meta(
            scenario=scenario_ref(self.source), robot=self.robot, goal=goal_text, **opts.to_json()
        )
        write_json(folder / "run.json", meta)
        store = WorldStore.create(folder / "world.sqlite", self.world, meta)
        return PreparedRun(self, goal, truth, store, folder, opts, progress=progress, trace=trace)


def resume_run(
    run_dir: str | Path, *, video: str | Path | None = None, progress: Progress | None = None
) -> RunResult:
    """Continue a crashed or interrupted run from its last committed step (same goal, backend
    and faults, read from the run folder): the belief from the world store, the truth from the
    checkpoint of that step, with the lasting faults written to the trace after it made again
    (see :mod:`planner.execution.resume`) before anything is planned."""
    folder = open_run_folder(Path(run_dir))
    meta = folder.meta
    session = open_session(meta["scenario"], meta.get("robot"))
    opts = replace(RunOptions.from_json(meta), video=Path(video) if video is not None else None)
    check_video(opts.backend, opts.video)
    store = open_store(folder)
    session.world = store.world()
    goal = session.goal(meta["goal"])
    first = store.last_step()
    backend_opts = BackendOptions(
        resumed_faults(folder), opts.seed + first, folder.path, opts.video, opts.perception
    )
    truth = make_backend(opts.backend, session.world.copy(), session.profiles, backend_opts)
    if restore_physics(truth, folder, first):
        log.info("resuming %s after step %d: truth restored", folder.path, first)
    truth.step = first  # KIND@STEP counts the run's steps, not the resumed run's
    lost = lost_disturbances(read_trace(folder.path / "trace.jsonl"), first)
    job = PreparedRun(session, goal, truth, store, folder.path, opts, first, progress)
    for d in lost:  # the world as it was at the crash
        truth.reapply(d)
        job.trace.write("reapplied", after_step=first, **d.to_json())
        log.info("resuming %s: %s made again", folder.path, d.what)
    return job.execute()


class PreparedRun:
    """A run ready in its folder: the backend (the truth), the world store and the executor
    over the session's world model. :meth:`execute` runs it once; :attr:`world` and
    :attr:`steps` can be read while it runs (from another thread)."""

    def __init__(
        self,
        session: Session,
        goal: Goal,
        backend: Backend,
        store: WorldStore,
        run_dir: Path,
        options: RunOptions,
        first_step: int = 0,
        progress: Progress | None = None,
        trace: Callable[[Path], Trace] | None = None,
    ) -> None:
        """first_step: the steps committed before (a resume)."""
        self.goal, self.backend, self.store, self.run_dir = goal, backend, store, run_dir
        path = run_dir / "trace.jsonl"
        before = (
            [json.loads(x) for x in path.read_text().splitlines() if x] if path.exists() else []
        )
        self.trace = trace(path) if trace is not None else Trace(path)
        self._own_trace = trace is None
        if first_step:  # the steps in flight at the crash are re-verified: replanned
            self.trace.write("resume", after_step=first_step, in_flight=in_flight(before))
        self.executor = Executor(
            session.world,
            backend,
            session.profiles,
            session.robots,
            options.planner,
            options.max_replans,
            store,
            self.trace,
            progress,
            options.seed,
            first_step=first_step,
            concurrency=options.concurrency,
            geometry=session.check(),  # the check `plan` makes: the plan shown is the first
        )

    @property
    def world(self) -> World:
        """The robots' world model (belief), updated in place as steps commit."""
        return self.executor.world

    @property
    def steps(self) -> list[StepRecord]:
        """The steps executed so far."""
        return self.executor.steps

    def execute(self) -> RunResult:
        """Run to the end and write result.json. An exception raised by the progress callback
        (a stop) passes through after the last committed step, with the store and backend
        closed (and no result.json: the caller writes what a stop means to it)."""
        try:
            with self.store:
                result = replace(self.executor.run(self.goal), run_dir=self.run_dir)
        finally:
            self.backend.close()
            if self._own_trace:
                self.trace.close()
        write_json(self.run_dir / "result.json", result.to_json())
        return result


def open_session(source: str | Path, robot: str | None = None) -> Session:
    """Open a scenario (a bundled name, see ``skillplan scenarios``, or a .toml path) with an
    optional robot choice (see the module doc). Raises BadInputError on a bad file or name."""
    return _open(load_scenario(source, MODELS), str(source), robot)


def _open(scenario: Scenario, source: str, robot: str | None) -> Session:
    world = scenario.world.copy()
    robots = None if robot is None else choose_robot(world, robot)
    return Session(scenario, world, robots, source, robot)


def load_scenario_world(source: str | Path, robot: str | None = None) -> World:
    """The world of a scenario with the ``--robot`` choice applied."""
    return open_session(source, robot).world


def choose_robot(world: World, name: str) -> tuple[str, ...]:
    """Apply ``--robot NAME`` to ``world`` (in place); returns the acting robots."""
    key = name.strip().lower()
    for r in world.robots.values():
        if key in (r.id.lower(), r.label.lower()):
            return (r.id,)
    if key in PROFILES:
        same = [r for r in world.robots.values() if r.model == key]
        if same:
            return tuple(r.id for r in same)
        if len(world.robots) == 1:
            return (port(world, next(iter(world.robots.values())), key),)
        raise BadInputError(
            f"--robot {name!r}: this scenario has several robots and none is a {key}; "
            f"choose one of {', '.join(sorted(world.robots))}"
        )
    known = sorted({*world.robots, *PROFILES})
    raise BadInputError(
        f"--robot {name!r} is neither a robot of this scenario nor a robot model; choose one of {', '.join(known)}"
    )


def port(world: World, old: Robot, model_name: str) -> str:
    """Replace ``old`` by a robot of another model at the same start pose or station."""
    model = MODELS[model_name]
    platform = world.platform_of(old.id)
    if platform is not None:
        world.remove_surface(platform.id)
    if world.held_by(old.id) is not None:
        raise BadInputError(f"robot {old.id!r} holds an object; it cannot be replaced")
    pose = old.pose
    if old.station is not None:
        pose = model.base_at(world.station(old.station).pose)
    new = Robot(model.name, model.label, model.name, model.capabilities, pose, old.station)
    del world.robots[old.id]
    world.robots[new.id] = new
    if model.platform is not None and platform is not None:
        add_platform(world, new.id, model, platform.id, platform.label)
    return new.id
