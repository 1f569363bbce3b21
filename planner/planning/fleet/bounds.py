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

from domain.predicates import OFF_STATION
from planner.planning.fleet.problem import Fleet
from planner.planning.schedule import stage_s


def loads_s(fleet: Fleet) -> dict[str, list[float]]:
    """Per robot, ``[load(0), load(1), ..., load(m)]`` [s] for the ``m`` transports it has
    options for: the least time it is busy doing ``k`` of them (nondecreasing in ``k``)."""
    out: dict[str, list[float]] = {}
    for r in fleet.robots:
        body: dict[int, float] = {}
        for k in fleet.options_of(r):
            o = fleet.options[k]
            body[o.task] = min(body.get(o.task, math.inf), o.body_s)
        dst = {fleet.options[k].task: fleet.options[k].dst for k in fleet.options_of(r)}
        here = fleet.start[r]
        quick, first = [], math.inf
        for t, b in body.items():
            src = next(
                fleet.options[k].src for k in fleet.options_of(r) if fleet.options[k].task == t
            )
            before = [here, *(d for u, d in dst.items() if u != t)]
            quick.append(b + min(fleet.travel.get((r, p, src), math.inf) for p in before))
            first = min(first, b + fleet.travel[(r, here, src)])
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
    quick = [math.inf] * fleet.tasks
    for o in fleet.options:
        near = min(d for (r, _, to), d in fleet.travel.items() if r == o.robot and to == o.src)
        quick[o.task] = min(quick[o.task], near + o.body_s)
    return max(quick, default=0.0)


def station_bound_s(fleet: Fleet) -> float:
    """The least makespan [s] the stations allow, one at a time (see the module docstring)."""
    inf = math.inf
    held = [inf] * fleet.tasks  # the source stay, from the arrival
    tail = [inf] * fleet.tasks  # what the transport does after it
    window = [inf] * fleet.tasks  # from the arrival to the destination stay
    place = [inf] * fleet.tasks  # the destination stay
    src: dict[int, str] = {}
    dst: dict[int, str] = {}
    for o in fleet.options:
        t, leave, w = o.task, fleet.leave_s.get(o.robot, 0.0), stage_s(o.drive_s)
        clear = o.arrive_s - o.drive_s + leave  # from the arrival until clear of the source
        held[t] = min(held[t], clear)
        tail[t] = min(tail[t], max(0.0, o.body_s - clear))
        window[t] = min(window[t], o.arrive_s - w)
        place[t] = min(place[t], o.body_s - o.arrive_s + w)
        src[t], dst[t] = o.src, o.dst
    ready = {r: min((_first(fleet, k) for k in fleet.options_of(r)), default=math.inf) for r in fleet.robots}  # fmt: skip
    ends = set(dst.values())
    stays: dict[str, list[tuple[float, float, float]]] = {}  # station -> (release, length, tail)
    for t in range(fleet.tasks):
        h = min(_release(fleet, r, src[t], ready[r], ends) for r in fleet.robots)
        if src[t] != dst[t]:
            stays.setdefault(src[t], []).append((h, held[t], tail[t]))
        stays.setdefault(dst[t], []).append((h + window[t], place[t], 0.0))
    stays.pop(OFF_STATION, None)  # a spot off every station is no station to hold
    return max((_one_machine(js) for js in stays.values()), default=0.0)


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


def _one_machine(jobs: list[tuple[float, float, float]]) -> float:
    best = 0.0
    for h in {j[0] for j in jobs}:
        later = [j for j in jobs if j[0] >= h]
        best = max(best, h + sum(j[1] for j in later) + min(j[2] for j in later))
    return best


def lower_bound_s(fleet: Fleet) -> float:
    """A makespan no schedule of ``fleet`` beats [s]: the greatest of :func:`quickest_s`,
    :func:`load_bound_s` and :func:`station_bound_s`."""
    return max(quickest_s(fleet), load_bound_s(fleet), station_bound_s(fleet))
