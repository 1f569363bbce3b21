"""The least makespan of "carry each object" goals, by exhaustive search over small instances.

A task is one goal object to carry from the station it rests at to the station of its goal
table (:func:`planner.planning.makespan.tasks`). :func:`solve` searches every plan of this kind:

- each task is done by one robot, directly: drive to the object's station, pick it (the Little
  Helper, which may not drive holding, then puts it on its platform), drive to the goal station,
  place it (the Little Helper first takes it off its platform); a robot does its tasks one after
  another, in any order (two stays in a row at one station are one stay), and at most one robot
  makes one detour to a third station between two stays or after its last, out of the way;
- a station holds one robot: the robots' visits of a station come in some order, and a robot
  starts its drive to a station only once the robot there before it has started to drive away,
  by the schedule's release lag (:func:`planner.planning.schedule.release_lag`); a robot that
  stands at a station another one visits later, and has nothing more to do, parks;
- durations are the estimates of :mod:`planner.planning.costs`, and every step starts as early
  as these rules allow (for fixed orders the earliest start is the least one: the rules are
  difference constraints, solved as longest paths). The plan (:func:`actions`) is scheduled by
  :func:`planner.planning.schedule.schedule` exactly as the search timed it.

It enumerates assignments of tasks to robots, each robot's order of its tasks, the detours and
every station's order of visitors (from the interleavings of the robots' visits), cutting off
candidates whose robots alone need longer than the best so far.

With ``relaxed=True`` it computes a lower bound on the makespan of every plan with the first
two rules and any number of detours (``skillplan bench makespan``): drives are the shortest
chains of estimated drives between stations; a robot entering a station after another one
either waits where it is until that one is clear (``leave_s`` after it started to leave) or
makes a detour of any length, to any other station (whoever holds it) or, with its gripper
empty, to the parking spot off the station it leaves, and drives in from there after the
release (:func:`_entry_s`); the robot that leaves drives at least its shortest drive out.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field

from domain.pddl.export import PlannedAction
from domain.predicates import OFF_STATION, Atom
from domain.world.model import World
from planner.planning.costs import duration_s, leave_s
from planner.planning.schedule import release_lag, stage_s
from skills.library import planning_schemas

Task = tuple[str, str, str]  # (object, from station, to station)

MAX_TASKS = 4  # larger goals are not searched exhaustively
MAX_EVALUATIONS = 200_000  # orders evaluated at most (a guard on planning time)


@dataclass(frozen=True)
class Stay:
    """A robot's stay at a station: the tasks it picks up and puts down there, in order."""

    station: str
    hold_s: float
    acts: tuple[tuple[str, int], ...]  # ("pick" | "place", task index)


@dataclass
class Solution:
    makespan_s: float
    who: tuple[int, ...]  # robot index per task
    stays: dict[str, list[Stay]]
    parks: dict[str, bool]  # robot -> parks after its last stay
    starts: dict[tuple[str, int], float]  # (robot, k) -> start of the drive into stay k [s]
    arrives: dict[tuple[str, int], float] = field(default_factory=dict)  # (robot, k) -> its end
    # (robot, k) -> (other, j): the drive into stay k enters once other's drive into stay j
    # (its drive out of the station, j == len: its park) has started
    released_by: dict[tuple[str, int], tuple[str, int]] = field(default_factory=dict)
    evaluations: int = 0
    complete: bool = True  # False when MAX_EVALUATIONS cut the search short


class _Durations:
    """Cached estimates for one world."""

    def __init__(self, world: World) -> None:
        self.world = world
        self._drive: dict[tuple[str, str, str], float] = {}
        self._least: dict[str, dict[tuple[str, str], float]] = {}

    def drive(self, robot: str, origin: str, station: str) -> float:
        key = (robot, origin, station)
        if key not in self._drive:
            b = {"robot": robot, "origin": origin, "station": station}
            self._drive[key] = duration_s(self.world, "drive_to_station", b)
        return self._drive[key]

    def places(self) -> list[str]:
        return [*sorted(self.world.stations), OFF_STATION]

    def least(self, robot: str, origin: str, station: str) -> float:
        """The least time [s] from ``origin`` to ``station`` by any chain of drives by way of
        stations: shortest paths over the estimates, so that a detour never beats it
        (OFF_STATION: from the start pose, or into a parking spot)."""
        if robot not in self._least:
            places = self.places()
            dist = {
                (a, b): 0.0 if a == b else self.drive(robot, a, b) for a in places for b in places
            }
            for c in sorted(self.world.stations):
                for a in places:
                    for b in places:
                        dist[(a, b)] = min(dist[(a, b)], dist[(a, c)] + dist[(c, b)])
            self._least[robot] = dist
        return self._least[robot][(origin, station)]

    def handling(self, robot: str, act: str) -> float:
        """Seconds of a pick ("pick": off the table, and onto the platform if the robot may not
        drive holding) or a place ("place": off the platform first, then onto the table)."""
        pick = duration_s(self.world, "pick", {"robot": robot})
        place = duration_s(self.world, "place", {"robot": robot})
        if not self.world.robot(robot).capabilities.may_drive_holding:
            return pick + place
        return pick if act == "pick" else place


def able(init: frozenset[Atom], robot: str, obj: str, table: str | None) -> bool:
    """Whether ``robot`` may pick ``obj`` where it rests and place it on ``table`` (the
    geometry atoms of the initial state; no table: not checked)."""
    reach = Atom("may_reach", (robot, obj)) in init
    return reach and (table is None or Atom("may_place", (robot, table)) in init)


def _stays(d: _Durations, robot: str, tasks: Sequence[tuple[int, Task]]) -> list[Stay]:
    out: list[Stay] = []
    start = d.world.robot(robot).station
    if start is not None:
        out.append(Stay(start, 0.0, ()))
    for i, (_obj, a, b) in tasks:
        for station, act in ((a, "pick"), (b, "place")):
            h = d.handling(robot, act)
            if out and out[-1].station == station:
                last = out[-1]
                out[-1] = Stay(station, last.hold_s + h, (*last.acts, (act, i)))
            else:
                out.append(Stay(station, h, ((act, i),)))
    return out


def _interleavings(lengths: Sequence[int]) -> Iterator[list[int]]:
    """Every sequence of robot indices with ``lengths[r]`` times r (multiset permutations)."""
    total = sum(lengths)
    left = list(lengths)
    seq: list[int] = []

    def rec() -> Iterator[list[int]]:
        if len(seq) == total:
            yield list(seq)
            return
        for r in range(len(left)):
            if left[r]:
                left[r] -= 1
                seq.append(r)
                yield from rec()
                seq.pop()
                left[r] += 1

    yield from rec()


_Visit = tuple[int, int]  # (robot index, stay)
# makespan, drive starts, parks, drive ends, release (visit -> the other's drive out)
_Timed = tuple[float, dict[_Visit, float], list[bool], dict[_Visit, float], dict[_Visit, _Visit]]
Node = tuple[str, int, int]  # ("arrive" | "leave", robot index, stay); leave -1: the start pose


def _evaluate(
    d: _Durations,
    robots: Sequence[str],
    stays: Sequence[list[Stay]],
    order: Sequence[tuple[int, int]],
    relaxed: bool,
) -> _Timed | None:
    """Earliest times, given the global order of visits (which fixes each station's order of
    visitors); None if the orders deadlock. Returns the makespan, the start of the drive into
    each stay (robot, stay) (into stay ``len``: the park) and which robots park."""
    n = len(robots)
    home = [d.world.robot(r).station for r in robots]
    parks = [False] * n
    prev_at: dict[str, tuple[int, int]] = {}  # station -> its last visit (robot, stay)
    release: dict[tuple[int, int], tuple[int, int]] = {}  # visit -> visit it waits to leave
    for r in range(n):
        if stays[r] and stays[r][0].station == home[r]:
            prev_at[stays[r][0].station] = (r, 0)  # there from the start
    for r, k in order:
        st = stays[r][k].station
        if k == 0 and st == home[r]:
            continue  # there from the start
        if st in prev_at and prev_at[st][0] != r:
            release[(r, k)] = prev_at[st]
        prev_at[st] = (r, k)
    for a, ka in release.values():
        if ka == len(stays[a]) - 1:
            parks[a] = True
    if not relaxed and _cyclic(n, release):
        return None  # robots that wait for each other to leave: no plan has these orders

    def park_s(r: int) -> float:
        here = stays[r][-1].station
        if relaxed:  # it drives somewhere: at least its least drive out
            return min(d.least(robots[r], here, p) for p in d.places() if p != here)
        return d.drive(robots[r], here, OFF_STATION)

    keys = sorted(release)
    best: _Timed | None = None
    # relaxed: each robot entering a station another one leaves waits where it is (False) or
    # makes a detour (True); exact: it waits where it is
    choices = [(False,) * len(keys)]
    if relaxed:
        choices = list(itertools.product((False, True), repeat=len(keys)))
    for ways in choices:
        direct = {v: release[v] for v, way in zip(keys, ways, strict=True) if not way}
        if relaxed and _cyclic(n, direct):
            continue  # (a detour breaks a cycle: its robot leaves by way of another place)
        res = _times(d, robots, stays, release, dict(zip(keys, ways, strict=True)), parks, relaxed)
        if res is None:
            continue
        t = res
        end = 0.0
        starts: dict[tuple[int, int], float] = {}
        arrives: dict[tuple[int, int], float] = {}
        for r in range(n):
            m = len(stays[r])
            if not m:
                continue
            for k in range(m + 1):
                if ("leave", r, k - 1) in t and (k < m or parks[r]):
                    starts[(r, k)] = t[("leave", r, k - 1)]
                if k < m:
                    arrives[(r, k)] = t[("arrive", r, k)]
            end = max(end, t[("arrive", r, m - 1)] + stays[r][m - 1].hold_s)
            if parks[r]:
                end = max(end, t[("leave", r, m - 1)] + park_s(r))
        if best is None or end < best[0]:
            best = (end, starts, parks, arrives, {v: (a, ka + 1) for v, (a, ka) in release.items()})
    return best


def _cyclic(n: int, release: Mapping[_Visit, _Visit]) -> bool:
    """Whether the drives cannot come in one sequence: the drive into a visit comes after the
    drive out of the visit it is released by (a staged drive leaves before that one, so the
    times allow a swap; a plan, one action after another, does not)."""
    after: dict[_Visit, set[_Visit]] = {}
    for (r, k), (a, ka) in release.items():
        after.setdefault((r, k), set()).add((a, ka + 1))
    state: dict[_Visit, int] = {}  # 1: on the path, 2: done

    def visit(v: _Visit) -> bool:
        if state.get(v) == 1:
            return True
        if state.get(v) == 2:
            return False
        state[v] = 1
        r, k = v
        earlier = [(r, j) for j in range(k)] + sorted(after.get(v, ()))
        found = any(visit(u) for u in earlier)
        state[v] = 2
        return found

    return any(visit(v) for v in sorted(release))


def _times(
    d: _Durations,
    robots: Sequence[str],
    stays: Sequence[list[Stay]],
    release: Mapping[tuple[int, int], tuple[int, int]],
    detour: Mapping[tuple[int, int], bool],
    parks: Sequence[bool],
    relaxed: bool,
) -> dict[Node, float] | None:
    """Earliest arrivals at and departures from the stays (longest paths); None on a cycle."""
    n = len(robots)
    home = [d.world.robot(r).station for r in robots]

    def at(r: int, k: int) -> str:
        return stays[r][k].station if k >= 0 else OFF_STATION

    def drive_s(r: int, k: int) -> float:
        """The drive into stay k (k == len: the park) of robot r."""
        if k == 0 and home[r] == stays[r][0].station:
            return 0.0
        dest = OFF_STATION if k == len(stays[r]) else stays[r][k].station
        if relaxed:
            return d.least(robots[r], at(r, k - 1), dest)
        return d.drive(robots[r], at(r, k - 1), dest)

    preds: dict[Node, list[tuple[Node, float]]] = {}
    entries: dict[Node, tuple[Node, Node, float, str, str, bool, bool]] = {}  # relaxed releases
    for r in range(n):
        m = len(stays[r])
        first = 0 if m and home[r] == stays[r][0].station else -1
        if first == -1 and m:
            preds[("leave", r, -1)] = []
        if first == 0:
            preds[("arrive", r, 0)] = []
        for k in range(max(first, 0), m):
            if not (k == 0 and first == 0):
                preds[("arrive", r, k)] = [(("leave", r, k - 1), drive_s(r, k))]
            if k < m - 1 or parks[r]:
                preds[("leave", r, k)] = [(("arrive", r, k), stays[r][k].hold_s)]
    for (r, k), (a, ka) in release.items():
        gone = ("leave", a, ka)
        lag = leave_s(d.world, robots[a])
        if relaxed:  # see _entry_s
            own = ("leave", r, k - 1)
            if not detour[(r, k)]:  # in after the release, at least the last leg of a staged drive
                leg = stage_s(d.least(robots[r], at(r, k - 1), at(r, k)))
                preds[("arrive", r, k)].append((gone, lag + leg))
            preds[("arrive", r, k)].append((gone, 0.0))
            park = _empty_handed(d.world, robots[r], stays[r][k])
            entries[("arrive", r, k)] = (own, gone, lag, robots[r], robots[a], detour[(r, k)], park)
        else:  # the schedule's release: staged when the last leg is shorter than the drive
            out, own_s = drive_s(a, ka + 1), drive_s(r, k)
            leg = stage_s(own_s)
            if leg < own_s:
                preds[("arrive", r, k)].append((gone, release_lag(out, leg, lag) + leg))
            else:
                preds[("leave", r, k - 1)].append((gone, release_lag(out, own_s, lag)))
    t: dict[Node, float] = {}
    pending = dict(preds)

    def value(v: Node) -> float:
        out = max((t[p] + c for p, c in pending[v]), default=0.0)
        if v in entries:
            own, gone, lag, robot, other, via, park = entries[v]
            _, r, k = v
            here, there = at(r, k - 1), at(r, k)
            times = (t[own], t[gone], lag)
            out = max(out, _entry_s(d, robot, other, here, there, *times, via, park))
        return out

    while pending:
        ready = [v for v, ps in pending.items() if all(p in t for p, _ in ps)]
        if not ready:
            return None  # a cycle: the orders deadlock
        for v in ready:
            t[v] = value(v)
            del pending[v]
    return t


def _entry_s(
    d: _Durations,
    robot: str,
    other: str,
    here: str,
    station: str,
    ready: float,
    gone: float,
    lag: float,
    detour: bool,
    may_park: bool,
) -> float:
    """The earliest arrival [s] of ``robot`` at ``station`` after ``other`` started to leave it
    at ``gone``, ``robot`` leaving ``here`` at ``ready``: with a ``detour``, its last drive
    comes from another station c (or, ``may_park``, the parking spot off ``here``), which it
    reaches no earlier than ``ready`` plus its least drive there, and starts no earlier than
    the release (``lag``: ``other``'s time to clear the station); without, it waited at
    ``here`` for the release (``ready`` includes that). Either way ``other`` left by a drive no
    shorter than its least one."""
    places = [p for p in d.places() if p != station]
    if not detour:
        return gone + min(d.least(other, station, p) for p in places)
    via = (
        min(
            max(ready + d.least(robot, here, c), gone + lag) + d.least(robot, c, station)
            for c in d.world.stations
            if c not in (here, station)
        )
        if len(d.world.stations) > 2
        else float("inf")
    )
    if here != OFF_STATION and may_park:  # parked off the station it leaves, drove on from there
        park = ready + d.drive(robot, here, OFF_STATION)
        via = min(via, max(park, gone + lag) + d.least(robot, here, station))
    out = min(d.least(other, station, p) for p in places)
    return max(via, gone + out)


def _alone_s(d: _Durations, robot: str, stays: Sequence[Stay], relaxed: bool) -> float:
    """The robot's time for its stays with nobody in its way: no evaluation of them is less."""
    t, here = 0.0, d.world.robot(robot).station or OFF_STATION
    drive = d.least if relaxed else d.drive
    for s in stays:
        t += (0.0 if s.station == here else drive(robot, here, s.station)) + s.hold_s
        here = s.station
    return t


def solve(
    world: World,
    robots: Sequence[str],
    todo: Sequence[Task],
    init: frozenset[Atom] | None = None,
    *,
    tables: Sequence[str] | None = None,
    relaxed: bool = False,
) -> Solution | None:
    """The least makespan over the plans of the module docstring, or None if no robot may do
    some task (or there are too many tasks). ``init``: the initial facts, to leave out robots
    that may not reach an object or place it on its goal table (``tables``: per task)."""
    if not todo or len(todo) > MAX_TASKS or not robots:
        return None
    d = _Durations(world)
    n = len(robots)
    goal_tables = list(tables) if tables is not None else [None] * len(todo)
    options = [
        [k for k, r in enumerate(robots) if init is None or able(init, r, t[0], table)]
        for t, table in zip(todo, goal_tables, strict=True)
    ]
    if any(not o for o in options):
        return None
    best: Solution | None = None
    evaluations = 0
    candidates = []
    for who in itertools.product(*options):
        per: list[list[tuple[int, Task]]] = [[] for _ in robots]
        for i, w in enumerate(who):
            per[w].append((i, todo[i]))
        orders_per_robot = [list(itertools.permutations(p)) for p in per]
        for orders in itertools.product(*orders_per_robot):
            base = [_stays(d, robots[r], orders[r]) for r in range(n)]
            for stays in [base] if relaxed else _with_detour(world, robots, base):
                alone = max(_alone_s(d, robots[r], stays[r], relaxed) for r in range(n))
                candidates.append((alone, who, stays))
    candidates.sort(key=lambda c: (c[0], c[1]))
    complete = True
    for alone, who, stays in candidates:
        if best is not None and alone >= best.makespan_s - 1e-9:
            break  # the rest cannot beat it: every robot needs at least its time alone
        seen: set[tuple[tuple[tuple[int, int], ...], ...]] = set()
        for seq in _interleavings([len(s) for s in stays]):
            if evaluations >= MAX_EVALUATIONS:
                complete = False
                break
            counts = [0] * n
            order = []
            for r in seq:
                order.append((r, counts[r]))
                counts[r] += 1
            key = _station_orders(stays, order)
            if key in seen:
                continue
            seen.add(key)
            evaluations += 1
            res = _evaluate(d, robots, stays, order, relaxed)
            if res is None:
                continue
            span, start, parks, ends, rel = res
            if best is None or span < best.makespan_s - 1e-9:
                best = Solution(
                    span,
                    tuple(who),
                    {robots[r]: stays[r] for r in range(n)},
                    {robots[r]: parks[r] for r in range(n)},
                    {(robots[r], k): t for (r, k), t in start.items()},
                    {(robots[r], k): t for (r, k), t in ends.items()},
                    {(robots[r], k): (robots[a], j) for (r, k), (a, j) in rel.items()},
                )
    if best is not None:
        best.evaluations, best.complete = evaluations, complete
    return best


def _with_detour(
    world: World, robots: Sequence[str], stays: list[list[Stay]]
) -> Iterator[list[list[Stay]]]:
    """``stays`` as they are, and with one detour: a robot, between two of its stays, drives
    to a third station first, or after its last stay drives to another station (instead of
    parking; out of the way of a robot that needs the one it stands at). Not
    to a parking spot: in the physics a park off a busy station may find no free spot (seen on
    factory_trio's warehouse). The relaxed search has its own (:func:`_entry_s`)."""
    yield stays
    shared = {s.station for r in stays for s in r}
    for r, mine in enumerate(stays):
        others = {s.station for j, o in enumerate(stays) if j != r for s in o}
        if mine and mine[-1].station in others:  # at the end, out of the way of another
            for c in sorted(world.stations):
                if c != mine[-1].station:
                    yield [[*mine, Stay(c, 0.0, ())] if j == r else o for j, o in enumerate(stays)]
        for g in range(1, len(mine)):
            for c in sorted(world.stations):
                if c in (mine[g - 1].station, mine[g].station) or mine[g - 1].station not in shared:
                    continue
                yield [
                    [*mine[:g], Stay(c, 0.0, ()), *mine[g:]] if j == r else other
                    for j, other in enumerate(stays)
                ]


def _empty_handed(world: World, robot: str, stay: Stay) -> bool:
    """Whether ``robot`` drives into ``stay`` with its gripper empty."""
    holds = world.robot(robot).capabilities.may_drive_holding
    return not (holds and stay.acts and stay.acts[0][0] == "place")


def _station_orders(
    stays: Sequence[list[Stay]], order: Sequence[tuple[int, int]]
) -> tuple[tuple[tuple[int, int], ...], ...]:
    by: dict[str, list[tuple[int, int]]] = {}
    for r, k in order:
        by.setdefault(stays[r][k].station, []).append((r, k))
    return tuple(tuple(v) for _, v in sorted(by.items()))


def actions(
    world: World, tables: Sequence[tuple[str, str]], todo: Sequence[Task], sol: Solution
) -> list[PlannedAction]:
    """The solution as a plan: every robot's drives, picks and places (and parks), in the
    order of their estimated start times, except that a drive into a station comes after the
    drive of the robot there before it out of it (a staged drive starts before that one).
    ``tables``: per task, the surface the object rests on and its goal surface."""
    timed: list[_Step] = []
    for robot in sol.stays:
        timed += _robot_actions(world, tables, todo, sol, robot)
    drive_of = {a.visit: a for a in timed if a.visit is not None}
    waits: dict[int, set[int]] = {id(a): set() for a in timed}
    for a in timed:
        if a.visit is not None and a.visit in sol.released_by:
            other = drive_of.get(sol.released_by[a.visit])
            if other is not None:
                waits[id(a)].add(id(other))
    by_robot: dict[str, list[_Step]] = {}
    for a in sorted(timed, key=lambda a: a.index):
        by_robot.setdefault(a.robot, []).append(a)
    for mine in by_robot.values():
        for prev, nxt in itertools.pairwise(mine):
            waits[id(nxt)].add(id(prev))
    out: list[PlannedAction] = []
    left = sorted(timed, key=lambda a: (round(a.t, 6), a.robot, a.index))
    placed: set[int] = set()
    while left:  # the earliest action whose predecessors are placed (a cycle: plan order)
        pick = next((a for a in left if waits[id(a)] <= placed), left[0])
        left.remove(pick)
        placed.add(id(pick))
        out.append(pick.action)
    return out


@dataclass(frozen=True)
class _Step:
    t: float  # estimated start [s]
    robot: str
    index: int  # in the robot's own order
    action: PlannedAction
    visit: tuple[str, int] | None = None  # a drive: (robot, the stay it drives into)


def _robot_actions(
    world: World, tables: Sequence[tuple[str, str]], todo: Sequence[Task], sol: Solution, robot: str
) -> list[_Step]:
    schemas = {s.name: s for s in planning_schemas()}
    out: list[_Step] = []
    r = world.robot(robot)
    holds = r.capabilities.may_drive_holding

    def add(t: float, name: str, visit: tuple[str, int] | None = None, **binding: str) -> float:
        b = {"robot": robot, **binding}
        out.append(_Step(t, robot, len(out), PlannedAction(schemas[name], b), visit))
        return t + duration_s(world, schemas[name].skill, b)

    here = r.station or OFF_STATION
    t = 0.0
    stays = sol.stays[robot]
    for k, stay in enumerate(stays):
        t = sol.starts.get((robot, k), t)  # none into a stay where it starts
        if stay.station != here:
            name = "drive_to_station_holding" if holds else "drive_to_station"
            t = add(t, name, (robot, k), station=stay.station, origin=here)
            t = max(t, sol.arrives.get((robot, k), t))  # staged: it waited near the station
        here = stay.station
        for act, i in stay.acts:
            obj = todo[i][0]
            src, dst = tables[i]
            if act == "pick":
                t = add(t, "pick", object=obj, surface=src, station=here)
                if not holds:
                    t = add(t, "place_on_platform", object=obj, surface=_platform(world, robot))
            else:
                if not holds:
                    t = add(t, "pick_from_platform", object=obj, surface=_platform(world, robot))
                t = add(t, "place", object=obj, surface=dst, station=here)
    if sol.parks.get(robot):
        park = (robot, len(stays))
        add(sol.starts[park], "park", park, station=OFF_STATION, origin=here)
    return out


def _platform(world: World, robot: str) -> str:
    platform = world.platform_of(robot)
    if platform is None:
        raise ValueError(f"{robot} may not drive holding and has no platform")
    return platform.id
