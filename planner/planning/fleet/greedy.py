"""A first solution of the fleet model by list scheduling: the model's starting point.

Transports longest first, each to the option that finishes it earliest after what its robot
does already, its departure shifted until the stations it visits are free. A robot holds a
station from where its drive in is placed in the sequential plan, the start of the drive's
approach window (:func:`planner.planning.schedule.stage_s` before it arrives), until it is clear
of the station (its ``leave_s`` into the drive out) and the drive out is placed: that covers
both the model's stays, held and in the plan (:mod:`planner.planning.fleet.model`). Robots that
may park park after every transport (they hold no station while idle). Any solution is a valid
hint; CP-SAT improves on it and proves the bound.
"""

from __future__ import annotations

import math
import random
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from domain.predicates import OFF_STATION
from planner.planning.fleet.problem import Fleet, Visit
from planner.planning.schedule import stage_s

EPS = 0.1  # [s] a visit begins this long before the arrival (the model's UNIT)


@dataclass
class _Window:
    robot: str
    begin: float
    end: float


@dataclass
class _State:
    free: dict[str, float]  # robot -> when it is free [s]
    at: dict[str, str]  # robot -> the station its next drive is timed from
    hold: dict[str, _Window] = field(default_factory=dict)  # robot -> open-ended window
    busy: dict[str, list[_Window]] = field(default_factory=dict)  # station -> windows
    order: dict[str, list[Visit]] = field(default_factory=dict)
    seq: list[int] = field(default_factory=list)  # the options in the order they were placed
    parked: set[str] = field(default_factory=set)  # robots off every station, parked


PASSES = 8  # orders of the transports tried (longest first, then shuffled by a fixed seed)


def first_solution(fleet: Fleet) -> dict[str, list[Visit]] | None:
    """Per robot its visits in order, the least makespan of :data:`PASSES` list schedules;
    None when some transport fits no option."""
    got = first_sequence(fleet)
    return None if got is None else in_sequence(fleet, got)


def first_sequence(fleet: Fleet) -> list[int] | None:
    """The options of the least-makespan list schedule of :data:`PASSES` orders of the
    transports, in the order it placed them."""
    seqs = sequences(fleet)
    return seqs[0] if seqs else None


def sequences(fleet: Fleet) -> list[list[int]]:
    """The options of the list schedules of :data:`PASSES` orders of the transports (longest
    first, then shuffled by a fixed seed), each in the order it placed them, least makespan
    first, each once; [] when the first order fits none."""
    under_way = {o.task for o in fleet.options if o.first}  # placed first, by their robots
    order = sorted(range(fleet.tasks), key=lambda t: (t not in under_way, -_longest(fleet, t)))
    rng = random.Random(0)
    found: dict[tuple[int, ...], float] = {}
    for k in range(PASSES):
        got = _list_schedule(fleet, order)
        if got is not None:
            span = max(st for st in got[0].free.values())
            found.setdefault(tuple(got[0].seq), span)
        order = order[:]
        rng.shuffle(order)
        order.sort(key=lambda t: t not in under_way)
        if k == 0 and got is None:
            break
    return [list(seq) for seq in sorted(found, key=lambda q: found[q])]


def _list_schedule(fleet: Fleet, order: Sequence[int]) -> tuple[_State] | None:
    """Each transport in ``order`` to the option that finishes it first; a transport that fits
    none yet (a station held by a robot standing there until its next transport) waits for the
    next pass, after the others; None when a pass places none."""
    st = _start(fleet)
    waiting = {o.robot for o in fleet.options if o.first}  # until its transport under way
    todo = list(order)
    while todo:
        left = []
        for t in todo:
            best: tuple[float, int, float, float] | None = None
            for k, o in enumerate(fleet.options):
                if o.task != t or (o.robot in waiting and not o.first):
                    continue
                got = _fit(fleet, st, k)
                if got is not None and (best is None or got[0] < best[0]):
                    best = (got[0], k, got[1], got[2])
            if best is None:
                left.append(t)
                continue
            _commit(fleet, st, best[1], best[2], wait=best[3])
            waiting.discard(fleet.options[best[1]].robot)
        if len(left) == len(todo):
            return None
        todo = left
    return (st,)


def in_sequence(fleet: Fleet, seq: Sequence[int]) -> dict[str, list[Visit]] | None:
    """The list schedule that places the options ``seq`` in that order, each at its earliest
    departure with its stations free, of least makespan (then fewest parks) of three ways to
    park: a robot parks after a transport when another robot comes to its destination anywhere
    in ``seq``; later in ``seq``; or, in the first way's schedule, while it would stay there;
    never when its own next transport starts there (it stays on). None if one does not fit or a
    transport is left out."""
    if sorted(fleet.options[k].task for k in seq) != list(range(fleet.tasks)):
        return None
    if not _first_first(fleet, seq):
        return None
    stays_on = _stays_on(fleet, seq)
    parks = [_comes(fleet, seq, later) for later in (False, True)]
    parks = [[p and not s for p, s in zip(ps, stays_on, strict=True)] for ps in parks]
    got = [x for x in (_placed(fleet, seq, p) for p in parks) if x is not None]
    if not got:
        return None
    after = [p and not s for p, s in zip(_comes_after(fleet, got[0]), stays_on, strict=True)]
    got += [x for x in [_placed(fleet, seq, after)] if x is not None]
    best = min(got, key=lambda st: (max(st.free.values()), sum(v.park for v in _visits(st))))
    return best.order


def _stays_on(fleet: Fleet, seq: Sequence[int]) -> list[bool]:
    """Per place in ``seq``: whether its robot's next transport in ``seq`` starts at its
    destination."""
    out = [False] * len(seq)
    last: dict[str, int] = {}
    for a, k in enumerate(seq):
        o = fleet.options[k]
        if o.robot in last:
            out[last[o.robot]] = fleet.options[seq[last[o.robot]]].dst == o.src
        last[o.robot] = a
    return out


def _visits(st: _State) -> list[Visit]:
    return [v for vs in st.order.values() for v in vs]


def _comes(fleet: Fleet, seq: Sequence[int], later: bool) -> list[bool]:
    """Per place in ``seq``: whether another robot comes to its destination (after it in
    ``seq`` if ``later``)."""
    out = []
    for a, k in enumerate(seq):
        o = fleet.options[k]
        others = (fleet.options[j] for j in (seq[a + 1 :] if later else seq))
        out.append(any(x.robot != o.robot and o.dst in (x.src, x.dst) for x in others))
    return out


def _comes_after(fleet: Fleet, st: _State) -> list[bool]:
    """Per place in ``st.seq``: whether, in the schedule ``st``, another robot arrives at its
    destination after it did and before it arrives at its next source (if it has one)."""
    arrive: dict[str, list[tuple[str, float]]] = {}
    there: dict[int, float] = {}
    until: dict[int, float] = {}
    for vs in st.order.values():
        for a, v in enumerate(vs):
            o = fleet.options[v.option]
            there[v.option] = v.start_s + o.arrive_s + v.wait_s
            until[v.option] = vs[a + 1].start_s if a + 1 < len(vs) else math.inf
            arrive.setdefault(o.src, []).append((o.robot, v.start_s))
            arrive.setdefault(o.dst, []).append((o.robot, there[v.option]))
    out = []
    for k in st.seq:
        o = fleet.options[k]
        came = (t for r, t in arrive.get(o.dst, []) if r != o.robot)
        out.append(any(there[k] < t < until[k] for t in came))
    return out


def _placed(fleet: Fleet, seq: Sequence[int], parks: Sequence[bool]) -> _State | None:
    st = _start(fleet)
    for k, park in zip(seq, parks, strict=True):
        got = _fit(fleet, st, k, park)
        if got is None:
            return None
        _commit(fleet, st, k, got[1], park, got[2])
    return st


def _first_first(fleet: Fleet, seq: Sequence[int]) -> bool:
    """Whether each robot's transport under way (if any) is the first of its in ``seq``."""
    seen: set[str] = set()
    for k in seq:
        o = fleet.options[k]
        if (
            o.robot not in seen
            and not o.first
            and any(x.first and x.robot == o.robot for x in fleet.options)
        ):
            return False
        seen.add(o.robot)
    return True


def replay(fleet: Fleet, order: Mapping[str, Sequence[int]]) -> dict[str, list[Visit]] | None:
    """The list schedule of a given allocation and order (per robot, its options in order):
    each step the robot whose next option can finish first takes it; None if one does not fit
    or some transport is left out."""
    st = _start(fleet)
    todo = {r: list(ks) for r, ks in order.items() if ks}
    if not _first_first(fleet, [k for ks in todo.values() for k in ks]):
        return None
    if sorted(fleet.options[k].task for ks in todo.values() for k in ks) != list(
        range(fleet.tasks)
    ):
        return None
    while todo:
        fits = [(_fit(fleet, st, ks[0]), r) for r, ks in sorted(todo.items())]
        ok = [(got, r) for got, r in fits if got is not None]
        if not ok:
            return None
        (_, dep, wait), r = min(ok)
        _commit(fleet, st, todo[r].pop(0), dep, wait=wait)
        if not todo[r]:
            del todo[r]
    return st.order


def _start(fleet: Fleet) -> _State:
    st = _State({r: 0.0 for r in fleet.robots}, dict(fleet.start))
    for s in fleet.held:
        st.busy.setdefault(s, []).append(_Window("", 0.0, math.inf))
    for r in fleet.robots:
        if fleet.start[r] != OFF_STATION:
            st.hold[r] = _Window(r, 0.0, math.inf)
            st.busy.setdefault(fleet.start[r], []).append(st.hold[r])
    return st


def _longest(fleet: Fleet, t: int) -> float:
    return max(o.body_s for o in fleet.options if o.task == t)


@dataclass(frozen=True)
class _Timed:
    """Option ``k`` leaving at ``dep``: its arrival, when its robot is free again, its drives'
    places in the plan (:attr:`Visit.at_s`), when its robot is clear of the station it leaves
    and its stays [(station, begin, end)] [s]."""

    arrive: float
    done: float
    at: tuple[float, float, float]
    out: float
    stays: list[tuple[str, float, float]]


def _windows(
    fleet: Fleet, st: _State, k: int, dep: float, park: bool = True, wait: float = 0.0
) -> _Timed:
    """Option ``k`` leaving at ``dep``, its body's drive waiting ``wait`` [s] near its
    destination, parking after it if ``park`` and its robot may."""
    o = fleet.options[k]
    r = o.robot
    leave = fleet.leave_s.get(r, 0.0)
    d = fleet.travel[(r, st.at[r], o.src)]
    arrive = dep + d
    drive_in = d > 0 or r in st.parked
    a_in = arrive - stage_s(d) if drive_in else arrive
    there = arrive + o.arrive_s + wait
    a_body = there - stage_s(o.drive_s) if o.drives else there
    park_s = fleet.park_s.get(r) if park else None
    end = arrive + o.body_s + wait
    done = end + (park_s or 0.0)
    a_park = end + min(leave, park_s) if park_s is not None else end
    end_dst = max(a_park + EPS, end + leave) if park_s is not None else math.inf
    wins = [(o.dst, a_body if o.drives else a_in, end_dst)]
    if o.drives:
        wins.append((o.src, a_in, max(a_body + EPS, arrive + o.arrive_s - o.drive_s + leave)))
    out = max(a_in + EPS, dep + leave) if drive_in else arrive
    stays = [w for w in wins if w[0] != OFF_STATION]
    return _Timed(arrive, done, (a_in, a_body, a_park), out, stays)


def _fit(fleet: Fleet, st: _State, k: int, park: bool = True) -> tuple[float, float, float] | None:
    """(done, departure, wait) of option ``k`` at its earliest departure with its source free,
    its body's drive waiting near its destination until that is free."""
    o = fleet.options[k]
    r = o.robot
    if (r, st.at[r], o.src) not in fleet.travel:
        return None  # a transport under way is its robot's first: not after another
    dep, wait = st.free[r], 0.0
    for _ in range(4 * len(fleet.options) + 4):
        timed = _windows(fleet, st, k, dep, park, wait)
        late = {o.src: 0.0, o.dst: 0.0}
        for s, b, e in timed.stays:
            for w in st.busy.get(s, []):
                if w.robot != r and b < w.end and w.begin < e:
                    late[s] = max(late[s], w.end + EPS - b)
        if o.drives and late[o.src] > 0.0:
            shift = late[o.src]
            dep, wait = dep + shift, max(0.0, wait - shift)
        elif late[o.dst] > 0.0:
            if not o.drives:
                dep += late[o.dst]
            else:
                wait += late[o.dst]
        else:
            return timed.done, dep, wait
        if math.isinf(dep) or math.isinf(wait):
            return None
    return None


def _commit(
    fleet: Fleet, st: _State, k: int, dep: float, park: bool = True, wait: float = 0.0
) -> None:
    o = fleet.options[k]
    r = o.robot
    timed = _windows(fleet, st, k, dep, park, wait)
    if r in st.hold:
        st.hold.pop(r).end = timed.out
    for s, b, e in timed.stays:
        w = _Window(r, b, e)
        st.busy.setdefault(s, []).append(w)
        if math.isinf(e):
            st.hold[r] = w
    park = park and r in fleet.park_s
    st.order.setdefault(r, []).append(Visit(k, dep, timed.arrive, park, timed.at, wait))
    st.seq.append(k)
    st.free[r] = timed.done
    st.at[r] = o.dst
    (st.parked.add if park else st.parked.discard)(r)
