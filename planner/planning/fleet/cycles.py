"""A lower bound on the fleet model's makespan from transports whose stations form a cycle.

Two transports that swap stations (``a -> b`` and ``b -> a``), or three around a cycle
(``a -> b -> c -> a``), cannot all be under way at once: in the sequential plan a robot drives
into a station only after the one there drove out (the model's stays in the plan,
:mod:`planner.planning.fleet.model`), and around a cycle each drive would have to come after
the next one's. So at some station of the cycle the transport out of it begins only once the
transport into it has ended there: its body starts after the other's ends. Whichever pair it is,
the makespan is at least the first one's earliest start, its body and the second's body
(:func:`cycle_bound_s`). The load and station bounds see neither (each transport alone fits):
on a warehouse floor of ten robots and ten goals with one swap (seed 3) they gave 80.5 s, the
cycle bound 141.8 s, CP-SAT's proven optimum 145.2 s.

The argument needs the stays at both ends: transports under way (no approach), transports off
every station or that do not drive, and tasks whose options differ in their stations are left
out.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from domain.predicates import OFF_STATION
from planner.planning.fleet.problem import Fleet


def cycle_bound_s(fleet: Fleet) -> float:
    """The least makespan [s] the cycles of two and three transports allow (0 without any):
    per cycle, the least over its consecutive pairs of the first's earliest start and both
    bodies at their quickest."""
    cycles = _cycles(_ends(fleet))
    tasks = {t for cycle in cycles for t in cycle}  # only theirs: most floors have none
    rel = {t: _release(fleet, t) for t in tasks}
    body = {t: min(o.body_s for o in fleet.options if o.task == t) for t in tasks}
    best = 0.0
    for cycle in cycles:
        pairs = zip(cycle, (*cycle[1:], cycle[0]), strict=True)
        best = max(best, min(rel[t] + body[t] + body[u] for t, u in pairs))
    return best


def _ends(fleet: Fleet) -> dict[int, tuple[str, str]]:
    """Per task that the argument covers, its source and destination."""
    out: dict[int, tuple[str, str]] = {}
    left_out: set[int] = set()
    for o in fleet.options:
        here = (o.src, o.dst)
        if o.first or not o.drives or OFF_STATION in here or out.get(o.task, here) != here:
            left_out.add(o.task)
        out[o.task] = here
    return {t: x for t, x in out.items() if t not in left_out}


def _cycles(ends: dict[int, tuple[str, str]]) -> list[Sequence[int]]:
    """The cycles of two and three transports: each leaves a station where the one before it
    in the cycle arrives (each cycle once)."""
    into: dict[str, list[int]] = {}
    for t, (src, _) in ends.items():
        into.setdefault(src, []).append(t)
    out: list[Sequence[int]] = []
    for t, (src, dst) in ends.items():
        for u in into.get(dst, ()):
            if u > t and ends[u][1] == src:
                out.append((t, u))
            for w in into.get(ends[u][1], ()) if u > t else ():
                if w > t and ends[w][1] == src and len({src, dst, ends[u][1]}) == 3:
                    out.append((t, u, w))
    return out


def _release(fleet: Fleet, t: int) -> float:
    """The earliest the body of transport ``t`` can start [s]: its robot's drive from its start,
    or after the body of another of its transports (and the drive from where that one ends)."""
    best = math.inf
    for o in fleet.options:
        if o.task != t:
            continue
        r = o.robot
        best = min(best, fleet.travel.get((r, fleet.start[r], o.src), math.inf))
        for k in fleet.options_of(r):
            p = fleet.options[k]
            if p.task != t:
                best = min(best, p.body_s + fleet.travel.get((r, p.dst, o.src), 0.0))
    return 0.0 if best == math.inf else best
