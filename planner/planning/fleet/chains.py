"""Each robot's chain of skill calls for one transport, from the PDDL domain.

For a robot kind (model and capabilities) the classical planner plans one transport with that
robot alone (a single "object on surface" clause); its plan, with the entities replaced by their
roles (robot, object, src, dst, src_surface, dst_surface, platform, here), is the kind's chain:
a direct carry for a robot that may drive holding, a carry on its platform for one that may not,
whatever the domain allows it. The chain's first step is the approach: the drive (a schema with a
``chain`` declaration: the parameters it moves the base from and to) from where the robot stands
(``here``) to ``src``. ``park``: the kind's way off a station to a spot off every station (the
plan of "robot at OFF_STATION" from a station), which a robot may take after a transport to
leave the station free. Chains are cached per kind and whether other robots are on the floor:
they depend on the domain, not on the world, but a robot alone learns no park (a chain learned
on rotor_press left the Little Helpers of a later fleet floor in the same process without their
way off a station: bench fleet's 10 robots / 12 goals seed 5 128.7 s against 119.7 s).
"""

from __future__ import annotations

import logging
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from domain.actions import ActionSchema, Lit
from domain.goals.goal import Goal
from domain.pddl.export import PlannedAction
from domain.predicates import OFF_STATION, PREDICATES, Atom
from domain.world.model import World
from planner.planning import engines
from planner.planning.fleet.tasks import Task
from skills.library import get_skill
from skills.profile import RobotProfile
from skills.results import SkillCall

log = logging.getLogger(__name__)

Roles = tuple[tuple[str, str], ...]  # (parameter, role)
Kind = tuple[str, object, bool]  # (robot model, capabilities, with other robots)
_CHAINS: dict[Kind, Chain | None] = {}
TRIES = 3  # representative transports planned per kind before giving up


@dataclass(frozen=True)
class Step:
    schema: ActionSchema
    roles: Roles

    def bind(self, values: Mapping[str, str]) -> PlannedAction:
        return PlannedAction(self.schema, {p: values[r] for p, r in self.roles})


@dataclass(frozen=True)
class Chain:
    """``approach``: the drive from ``here`` to ``src``; ``body``: the steps from there on;
    ``park``: from ``here`` to a spot off every station (None: the kind cannot)."""

    approach: Step
    body: tuple[Step, ...]
    park: Step | None = None


def values(world: World, robot: str, task: Task, here: str) -> dict[str, str]:
    """The role -> entity map of ``robot`` doing ``task`` from station ``here``."""
    platform = world.platform_of(robot)
    out = {
        "robot": robot,
        "object": task.obj,
        "src": task.src,
        "dst": task.dst,
        "src_surface": task.src_surface,
        "dst_surface": task.dst_surface,
        "here": here,
        "off": OFF_STATION,
    }
    if platform is not None:
        out["platform"] = platform.id
    return out


def chain_for(
    world: World,
    profiles: Mapping[str, RobotProfile],
    robot: str,
    todo: Sequence[Task],
    seed: int,
) -> Chain | None:
    """``robot``'s kind's chain (cached), planned on a transport of ``todo`` it could start."""
    r = world.robot(robot)
    # a robot alone learns no park (nobody to make way for): not the chain of a fleet's robot
    kind: Kind = (r.model, r.capabilities, len(world.robots) > 1)
    if kind not in _CHAINS:
        found = None
        tasks, where = _representatives(world, robot, todo), world
        if not tasks:  # every transport's stations held (robots docked there): learn the chain
            where = _undocked(world)  # on the floor with every robot off its station
            tasks = list(todo)
        for task in tasks[:TRIES]:
            found = _derive(where, profiles, robot, task, seed)
            if found is not None:
                break
        if found is None:
            return None  # not cached: another world may have a transport to learn it from
        _CHAINS[kind] = found
    return _CHAINS[kind]


def _undocked(world: World) -> World:
    """A copy of ``world`` with every robot standing where it is, off every station."""
    out = world.copy()
    for r in world.robots.values():
        if r.station is not None:
            out.move_robot(r.id, r.pose, None)
    return out


def _representatives(world: World, robot: str, todo: Sequence[Task]) -> list[Task]:
    """Transports whose stations are free of every robot (``robot`` too)."""
    held = {r.station for r in world.robots.values() if r.station is not None}
    return [t for t in todo if t.src not in held and t.dst not in held]


def _derive(
    world: World, profiles: Mapping[str, RobotProfile], robot: str, task: Task, seed: int
) -> Chain | None:
    goal = Goal((Atom("on", (task.obj, task.dst_surface)),))
    res = engines.plan(world, goal, profiles, robots=[robot], seed=seed)
    if not res.solved:
        log.info("no chain for %s from %s: %s", robot, task, res.status.value)
        return None
    here = world.robot(robot).station or OFF_STATION
    role_of = {v: k for k, v in values(world, robot, task, here).items() if k != "off"}
    steps = [_abstract(a, role_of) for a in actions_of(res.calls)]
    if not steps or any(s is None for s in steps):
        log.info("the plan of %s for %s has steps no role names", robot, task)
        return None
    first = steps[0]
    assert first is not None
    moves = first.schema.chain
    if moves is None or dict(first.roles).get(moves[1]) != "src":
        return None
    body = tuple(s for s in steps[1:] if s is not None)
    return Chain(first, body, _park(world, profiles, robot, task, seed))


def _park(
    world: World, profiles: Mapping[str, RobotProfile], robot: str, task: Task, seed: int
) -> Step | None:
    """The one-step plan of ``robot`` docked at ``task.src`` to be off every station (None alone:
    a robot alone has nobody to make way for)."""
    others = sorted(set(world.robots) - {robot})
    if not others:
        return None
    trial = world.copy()
    model = profiles[world.robot(robot).model].model
    trial.move_robot(robot, model.base_at(world.station(task.src).pose), task.src)
    goal = Goal((Atom("robot_at", (robot, OFF_STATION)),))
    res = engines.plan(trial, goal, profiles, robots=[robot, others[0]], seed=seed)
    if not res.solved or len(res.calls) != 1:
        return None
    return _abstract(
        actions_of(res.calls)[0], {robot: "robot", task.src: "here", OFF_STATION: "off"}
    )


def _abstract(action: PlannedAction, role_of: Mapping[str, str]) -> Step | None:
    roles = []
    for p, v in action.binding.items():
        if v not in role_of:
            return None
        roles.append((p, role_of[v]))
    return Step(action.schema, tuple(roles))


def actions_of(calls: Sequence[SkillCall]) -> list[PlannedAction]:
    """Bound skill calls back to planned actions (entity arguments only)."""
    out = []
    for c in calls:
        schema = get_skill(c.skill).schema(c.schema)
        b = c.binding
        out.append(PlannedAction(schema, {p.name: str(b[p.name]) for p in schema.entity_params}))
    return out


def allowed(steps: Sequence[PlannedAction], facts: frozenset[Atom]) -> bool:
    """Whether every static precondition of ``steps`` holds in ``facts`` (reach, platform,
    surfaces at stations: what no skill changes)."""
    for a in steps:
        for lit in _static_pre(a.schema):
            atom = Atom(lit.predicate, tuple(str(a.binding[x]) for x in lit.args))
            if (atom in facts) != lit.positive:
                return False
    return True


def _static_pre(schema: ActionSchema) -> tuple[Lit, ...]:
    """The schema's preconditions on static predicates, in order (kept per schema object:
    hashing a schema costs more than this)."""
    hit = _STATIC.get(id(schema))
    if hit is None or hit[0] is not schema:
        hit = _STATIC[id(schema)] = (
            schema,
            tuple(lit for lit in schema.pre if PREDICATES[lit.predicate].static),
        )
    return hit[1]


_STATIC: dict[int, tuple[ActionSchema, tuple[Lit, ...]]] = {}
