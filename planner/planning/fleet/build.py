"""World + transports -> the fleet model's input (:class:`Fleet`), and its solution -> steps."""

from __future__ import annotations

import logging
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from domain.goals.goal import Goal
from domain.pddl.export import Facts, PlannedAction, problem_facts
from domain.pddl.export import allowed as allowed_by
from domain.predicates import OFF_STATION, Atom
from domain.world.model import World
from planner.planning.costs import leave_s
from planner.planning.fleet.chains import Chain, allowed, chain_for, values
from planner.planning.fleet.durations import Durations
from planner.planning.fleet.problem import Fleet, Option, Solution
from planner.planning.fleet.tasks import Task
from skills.profile import RobotProfile
from skills.results import SkillCall

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Built:
    """The model's input and, per option, its chain and the body's planned actions."""

    fleet: Fleet
    chains: tuple[Chain, ...]  # per option
    bodies: tuple[tuple[PlannedAction, ...], ...]  # per option
    durations: tuple[tuple[float, ...], ...]  # per option, per body step [s]
    facts: Facts  # :func:`~domain.pddl.export.problem_facts` of the world and the robots


def build(
    world: World,
    profiles: Mapping[str, RobotProfile],
    robots: Sequence[str],
    goal: Goal,
    todo: Sequence[Task],
    dur: Durations,
    seed: int = 0,
) -> Built | None:
    """The fleet of ``robots`` for ``todo`` (the transports of ``goal``); None when a transport
    has no robot to do it. The goal's constraints hold as in its PDDL problem
    (:func:`domain.pddl.export.allowed`): an object addressed to a robot is picked by that
    robot only, nothing is put on a cleared surface on the way."""
    entities, facts = problem_facts(world, robots)
    known = frozenset(f for f in facts if allowed_by(f, goal))
    start = {r: world.robot(r).station or OFF_STATION for r in robots}
    options: list[Option] = []
    chains: list[Chain] = []
    bodies: list[tuple[PlannedAction, ...]] = []
    times: list[tuple[float, ...]] = []
    for r in robots:
        chain = chain_for(world, profiles, r, todo, seed)
        for k, t in enumerate(todo) if chain is not None else ():
            assert chain is not None
            if t.holder not in (None, r):
                continue
            got = _option(world, dur, chain, r, k, t, known)
            if got is not None:
                options.append(got[0])
                chains.append(chain)
                bodies.append(got[1])
                times.append(got[2])
    missing = sorted({k for k in range(len(todo))} - {o.task for o in options})
    if missing:
        log.info("no robot's chain does %s", [todo[k].obj for k in missing])
        return None
    travel = _travel(world, dur, robots, start, todo, options, chains)
    held = tuple(sorted({s.station for s in world.robots.values() if s.id not in robots and s.station}))  # fmt: skip
    park = _park_s(world, dur, robots, chains, options, todo)
    leave = {r: leave_s(world, r) for r in robots}
    fleet = Fleet(len(todo), tuple(robots), start, tuple(options), travel, held, park, leave)
    return Built(fleet, tuple(chains), tuple(bodies), tuple(times), (entities, facts))


def _option(
    world: World,
    dur: Durations,
    chain: Chain,
    robot: str,
    k: int,
    task: Task,
    facts: frozenset[Atom],
) -> tuple[Option, tuple[PlannedAction, ...], tuple[float, ...]] | None:
    vals = values(world, robot, task, world.robot(robot).station or OFF_STATION)
    body = tuple(s.bind(vals) for s in chain.body)
    if task.holder is not None:
        body = _resumed(body, facts, robot, task.obj)
    elif not allowed([chain.approach.bind(vals), *body], facts):
        return None
    if not body or not allowed(body, facts):
        return None
    times = tuple(dur.action(a) for a in body)
    drives = [i for i, a in enumerate(body) if a.schema.chain is not None]
    there_already = task.holder is not None and task.src == task.dst and not drives
    if len(drives) != 1 and not there_already:
        log.info("chain of %s drives %d times in its body; one expected", robot, len(drives))
        return None
    there = 0.0 if there_already else sum(times[: drives[0] + 1])
    drive = 0.0 if there_already else times[drives[0]]
    first = task.holder is not None
    return Option(k, robot, task.src, task.dst, sum(times), there, first, drive), body, times


def _resumed(
    body: tuple[PlannedAction, ...], facts: frozenset[Atom], robot: str, obj: str
) -> tuple[PlannedAction, ...]:
    """The rest of a transport under way (``obj`` held by ``robot``, where it stands): the
    shortest tail of ``body`` that runs from ``facts`` by the steps' declared conditions on
    the robot or the object and their effects (the stations' state is the model's to
    schedule); () when none does."""
    for i in range(len(body) - 1, -1, -1):
        if _runs(body[i:], facts, {robot, obj}):
            return body[i:]
    return ()


def _runs(steps: Sequence[PlannedAction], facts: frozenset[Atom], about: set[str]) -> bool:
    now = set(facts)
    for a in steps:
        for p in a.schema.preconditions(a.binding):
            if about & set(p.args) and (Atom(p.predicate, p.args) in now) != p.positive:
                return False
        for e in a.schema.postconditions(a.binding):
            (now.add if e.positive else now.discard)(Atom(e.predicate, e.args))
    return True


def _park_s(
    world: World,
    dur: Durations,
    robots: Sequence[str],
    chains: Sequence[Chain],
    options: Sequence[Option],
    todo: Sequence[Task],
) -> dict[str, float]:
    out: dict[str, float] = {}
    for o, chain in zip(options, chains, strict=True):
        if chain.park is not None and o.robot not in out:
            vals = values(world, o.robot, todo[o.task], o.dst)
            out[o.robot] = dur.action(chain.park.bind(vals))
    return out


def _travel(
    world: World,
    dur: Durations,
    robots: Sequence[str],
    start: Mapping[str, str],
    todo: Sequence[Task],
    options: Sequence[Option],
    chains: Sequence[Chain],
) -> dict[tuple[str, str, str], float]:
    out: dict[tuple[str, str, str], float] = {}
    same: dict[tuple[str, str, str], float] = {}  # (model, station, station): robots alike
    for o, chain in zip(options, chains, strict=True):
        model = world.robot(o.robot).model
        # a transport under way is its robot's first: it drives to it from nowhere else
        for here in {start[o.robot]} if o.first else {start[o.robot], *(t.dst for t in todo)}:
            key, alike = (o.robot, here, o.src), (model, here, o.src)
            if key in out:
                continue
            if alike not in same or here == start[o.robot]:
                vals = values(world, o.robot, todo[o.task], here)
                d = 0.0 if here == o.src else dur.action(chain.approach.bind(vals))
                if here in world.stations:
                    same[alike] = d
                out[key] = d
            else:
                out[key] = same[alike]
    return out


def steps(world: World, built: Built, todo: Sequence[Task], sol: Solution) -> list[PlannedAction]:
    """The solution's planned actions in the order of their places in the plan (drives:
    :attr:`~planner.planning.fleet.problem.Visit.at_s`) and starts (the other steps): a
    sequential plan (see :mod:`planner.planning.fleet.model`)."""
    timed: list[tuple[float, str, int, PlannedAction]] = []
    for r, visits in sol.order.items():
        here, seq = built.fleet.start[r], 0
        for v in visits:
            o = built.fleet.options[v.option]
            t_in, t_body, t_park = v.at_s or (v.start_s, v.start_s + o.arrive_s, math.inf)
            if here != o.src:
                vals = values(world, r, todo[o.task], here)
                timed.append((t_in, r, seq, built.chains[v.option].approach.bind(vals)))
                seq += 1
            t = v.start_s
            for a, d in zip(built.bodies[v.option], built.durations[v.option], strict=True):
                # a step that is no drive never before its robot's step before it (the
                # model's times are rounded to its unit); a drive where the model put it
                key = t_body if a.schema.chain else max(t, timed[-1][0] if seq else 0.0)
                timed.append((key, r, seq, a))
                t, seq = t + d + (v.wait_s if a.schema.chain else 0.0), seq + 1
            here = o.dst
            park = built.chains[v.option].park
            if v.park and park is not None:
                vals = values(world, r, todo[o.task], here)
                at = t_park if v.at_s is not None else t + built.fleet.park_s[r]
                timed.append((at, r, seq, park.bind(vals)))
                here, seq = OFF_STATION, seq + 1
    timed.sort(key=lambda x: (round(x[0], 6), x[1], x[2]))
    return [a for *_, a in timed]


def hint_of(built: Built, todo: Sequence[Task], calls: Sequence[SkillCall]) -> dict[str, list[int]]:
    """A plan's allocation and order as the model's options: per robot, the transports whose
    object it handles, in plan order (the first option of each)."""
    of_obj = {t.obj: k for k, t in enumerate(todo)}
    option = {(o.task, o.robot): i for i, o in reversed(list(enumerate(built.fleet.options)))}
    out: dict[str, list[int]] = {}
    seen: set[int] = set()
    for c in calls:
        robot = str(c.binding.get("robot"))
        for v in c.binding.values():
            k = of_obj.get(str(v))
            if k is not None and k not in seen and (k, robot) in option:
                seen.add(k)
                out.setdefault(robot, []).append(option[(k, robot)])
    return out
