"""Lower bounds on the fleet model's makespan, from the robots' loads.

A robot that does ``k`` transports is busy at least ``load(k)`` [s] from the start: each
transport takes its body and an approach drive from where the robot can be before it (its
start, or the destination of another transport), and the first one's approach is from its
start. The ``k`` transports are the robot's own, so their cheapest ``k`` bound the sum. Every
transport is done by some robot, so with ``n`` transports no schedule ends before the least
``T`` at which the robots together can do ``n`` transports each within ``T``
(:func:`load_bound_s`).

A station holds one robot at a time (:func:`station_bound_s`): each transport holds its source
from the robot's arrival until it is clear of it (its ``leave_s`` into the body's drive), and its
destination from the drive's approach window (:func:`planner.planning.schedule.stage_s` before
it arrives) until it is done there, and these stays at one station never overlap. Each stay has
a release (the earliest a robot can be there: a drive from a robot's start, or from a
destination it reached first) and a tail (what the transport still does after it), so a
station is a machine with release dates and tails, and its classic one-machine bound holds:
for every release ``h``, ``h`` + the stays released at ``h`` or later + their least tail.
Parks and waiting only lengthen a schedule: the bounds hold for any schedule of the model.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass

from domain.predicates import OFF_STATION
from planner.planning.fleet.problem import Fleet
from planner.planning.schedule import stage_s


def loads_s(fleet: Fleet) -> dict[str, list[float]]:
    """Per robot, ``[load(0), load(1), ..., load(m)]`` [s] for the ``m`` transports it has
    options for: the least time it is busy doing ``k`` of them (nondecreasing in ``k``)."""
    out: dict[str, list[float]] = {}
    for r in fleet.robots:
        mine = [fleet.options[k] for k in fleet.options_of(r)]
        body: dict[int, float] = {}
        src: dict[int, str] = {}  # each task's source, from its first option
        for o in mine:
            body[o.task] = min(body.get(o.task, math.inf), o.body_s)
            src.setdefault(o.task, o.src)
        dst = {o.task: o.dst for o in mine}
        here = fleet.start[r]
        quick, first = [], math.inf
        for t, b in body.items():
            before = [here, *(d for u, d in dst.items() if u != t)]
            quick.append(b + min(fleet.travel.get((r, p, src[t]), math.inf) for p in before))
            first = min(first, b + fleet.travel[(r, here, src[t])])
        quick.sort()
        sums = [0.0, *itertools.accumulate(quick)]
        out[r] = [sums[0], *(max(sums[k], first + sums[k - 1]) for k in range(1, len(sums)))]
    return out


def load_bound_s(fleet: Fleet) -> float:
    """The least ``T`` [s] at which the robots' loads let them do every transport: the
    least of the loads ``load_r(k)`` with ``sum_r max{k : load_r(k) <= T} >= tasks``."""
    if fleet.tasks == 0:
        return 0.0
    loads = loads_s(fleet)
    for t in sorted({x for xs in loads.values() for x in xs[1:]}):
        if sum(sum(x <= t + 1e-9 for x in xs[1:]) for xs in loads.values()) >= fleet.tasks:
            return t
    return math.inf


def quickest_s(fleet: Fleet) -> float:
    """The longest transport at its quickest: its best option after the shortest approach its
    robot may have to its source [s]."""
    near: dict[tuple[str, str], float] = {}  # (robot, to): its shortest approach there
    for (r, _, to), d in fleet.travel.items():
        near[(r, to)] = min(near.get((r, to), math.inf), d)
    quick = [math.inf] * fleet.tasks
    for o in fleet.options:
        quick[o.task] = min(quick[o.task], near[(o.robot, o.src)] + o.body_s)
    return max(quick, default=0.0)


def station_bound_s(fleet: Fleet) -> float:
    """The least makespan [s] the stations allow, one at a time (see the module docstring)."""
    inf = math.inf
    held = [inf] * fleet.tasks  # the source stay, from the arrival
    tail = [inf] * fleet.tasks  # what the transport does after it
    window = [inf] * fleet.tasks  # from the arrival to the destination stay
    place = [inf] * fleet.tasks  # the destination stay
    leave = [inf] * fleet.tasks  # clear of the destination after the robot's drive on
    src: dict[int, str] = {}
    dst: dict[int, str] = {}
    for o in fleet.options:
        t, lv, w = o.task, fleet.leave_s.get(o.robot, 0.0), stage_s(o.drive_s)
        clear = o.arrive_s - o.drive_s + lv  # from the arrival until clear of the source
        held[t] = min(held[t], clear)
        tail[t] = min(tail[t], max(0.0, o.body_s - clear))
        window[t] = min(window[t], o.arrive_s - w)
        place[t] = min(place[t], o.body_s - o.arrive_s + w)
        leave[t] = min(leave[t], lv)
        src[t], dst[t] = o.src, o.dst
    ready = {r: min((_first(fleet, k) for k in fleet.options_of(r)), default=math.inf) for r in fleet.robots}  # fmt: skip
    ends = set(dst.values())
    windows = _approach_windows(fleet)
    stays: dict[str, list[_Stay]] = {}
    for t in range(fleet.tasks):
        h = min(_release(fleet, r, src[t], ready[r], ends) for r in fleet.robots)
        if src[t] != dst[t]:
            w = windows(t, src[t])
            stays.setdefault(src[t], []).append(_Stay(h - w, held[t] + w, tail[t], w, True))
        lv = leave[t]
        stays.setdefault(dst[t], []).append(_Stay(h + window[t], place[t] + lv, -lv, lv, False))
    stays.pop(OFF_STATION, None)  # a spot off every station is no station to hold
    starts = [s for s in fleet.start.values()]
    best = 0.0
    for station, js in stays.items():
        n_src = sum(j.source for j in js)
        merges = len(js) - n_src + starts.count(station)  # source stays with no window
        bare = [_Stay(j.release + j.extra, j.length - j.extra, max(0.0, j.tail), 0.0, j.source) if j.source else _Stay(j.release, j.length - j.extra, 0.0, 0.0, False) for j in js]  # fmt: skip
        best = max(best, _one_machine(js, merges, n_src), _one_machine(bare, 0, 0))
    return best


@dataclass(frozen=True)
class _Stay:
    """A stay at a station: its earliest begin, its least length and what the transport does
    after it (a destination's: less its ``extra``, the leave window) [s]; ``extra``: the
    window in its length (a source's approach window, a destination's leave window) that a
    stay has unless its robot stays on at the station (or started there)."""

    release: float
    length: float
    tail: float
    extra: float
    source: bool


def _approach_windows(fleet: Fleet) -> Callable[[int, str], float]:
    """``(t, station)`` -> the least approach window [s] of a drive into ``station`` (from
    elsewhere, of some time) by a robot with an option for transport ``t``."""
    drive: dict[tuple[str, str], float] = {}  # (robot, to): its shortest drive in from elsewhere
    for (r, frm, to), d in fleet.travel.items():
        if to != frm and d > 0:
            drive[(r, to)] = min(drive.get((r, to), math.inf), d)
    robots: dict[int, set[str]] = {}
    for o in fleet.options:
        robots.setdefault(o.task, set()).add(o.robot)

    def window(t: int, station: str) -> float:
        d = min((drive.get((r, station), math.inf) for r in robots.get(t, ())), default=math.inf)
        return stage_s(d) if d < math.inf else 0.0

    return window


def _one_machine(jobs: list[_Stay], merges: int, n_src: int) -> float:
    """The one-machine bound over ``jobs``: up to ``merges`` source stays and ``n_src``
    destination stays may lack their window (a robot stays on), the largest ones; a
    destination stay that lacks it has no tail."""
    best = 0.0
    for h in {j.release for j in jobs}:
        later = [j for j in jobs if j.release >= h]
        sources = sorted((j for j in later if j.source), key=lambda j: -j.extra)
        ends = sorted((j for j in later if not j.source), key=lambda j: -j.extra)
        total = sum(j.length for j in later)
        total -= sum(j.extra for j in sources[:merges]) + sum(j.extra for j in ends[:n_src])
        tails = [j.tail for j in sources] + [0.0] * len(ends[:n_src])
        tails += [j.tail for j in ends[n_src:]]
        best = max(best, h + total + min(tails))
    return best


def _first(fleet: Fleet, k: int) -> float:
    """When option ``k`` taken first arrives at its destination [s]."""
    o = fleet.options[k]
    return fleet.travel[(o.robot, fleet.start[o.robot], o.src)] + o.arrive_s


def _release(fleet: Fleet, r: str, s: str, ready: float, ends: set[str]) -> float:
    """The earliest robot ``r`` can be at station ``s`` [s]: straight from its start, or from
    a destination it reached no earlier than ``ready``."""
    direct = fleet.travel.get((r, fleet.start[r], s), math.inf)
    via = min((fleet.travel.get((r, p, s), math.inf) for p in ends), default=math.inf)
    return min(direct, ready + via)


def lower_bound_s(fleet: Fleet) -> float:
    """A makespan no schedule of ``fleet`` beats [s]: the greatest of :func:`quickest_s`,
    :func:`load_bound_s` and :func:`station_bound_s`."""
    return max(quickest_s(fleet), load_bound_s(fleet), station_bound_s(fleet))
