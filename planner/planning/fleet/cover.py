"""A lower bound on the fleet model's makespan from the robots' sequences: a set cover by CP-SAT.

A robot that does a set ``S`` of transports is busy at least ``seq(S)`` [s]: its approach drives
(the first from its start, each other from the destination of the one before) and the bodies, in
the best order (stations, waits and parks only add time). So no schedule ends before the least
``T`` at which the transports split into one set per robot, disjoint and covering them all, each
with ``seq(S) <= T`` (exact: a dynamic programme over the sets and their last transport, up to a
known makespan). Robots that differ only in their start (same options, same drives between
stations: one robot model) are one group, their first drive the least of the group's: a set is
then one group's, up to as many sets as the group has robots (no symmetry between the robots of
a group, so CP-SAT decides a ``T`` in milliseconds where with one column per robot it left most
undecided after 5 s). A relaxation of the model, so the least ``T`` is a lower bound; a cover CP-SAT cannot
decide within its work counts as feasible, so the bound stays one. A robot with a transport
under way is its own group (the transport first).
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Hashable, Sequence

from ortools.sat.python import cp_model

from planner.planning.fleet.problem import Fleet

WORK = 0.05  # the solver's deterministic work limit per cover decided
EPS = 1e-6  # [s] sums of rounded durations compare with this slack


def groups(fleet: Fleet) -> list[list[str]]:
    """The robots in groups that differ only in their start (see the module docstring)."""
    keyed: dict[Hashable, list[str]] = defaultdict(list)
    for r in fleet.robots:
        keyed[_key(fleet, r)].append(r)
    return list(keyed.values())


def _key(fleet: Fleet, r: str) -> Hashable:
    mine = [fleet.options[k] for k in fleet.options_of(r)]
    if any(o.first for o in mine):
        return ("alone", r)
    ends = {o.dst for o in mine}
    opts = tuple(sorted((o.task, o.src, o.dst, o.body_s) for o in mine))
    drives = tuple(sorted((a, b, d) for (q, a, b), d in fleet.travel.items() if q == r and a in ends))  # fmt: skip
    return (opts, drives)


def columns(fleet: Fleet, robots: Sequence[str], upper_s: float) -> dict[frozenset[int], float]:
    """Every set of transports one robot of ``robots`` (a group) can do within ``upper_s`` [s],
    with its least busy time: a drive from the nearest start of the group, then in the best
    order (a dynamic programme over (set, last option))."""
    r0 = robots[0]
    mine = fleet.options_of(r0)
    layer: dict[tuple[frozenset[int], int], float] = {}
    for k in mine:
        o = fleet.options[k]
        legs = [fleet.travel.get((r, fleet.start[r], o.src), math.inf) for r in robots]
        c = min(legs) + o.body_s
        if c <= upper_s + EPS and c < layer.get((frozenset([o.task]), k), math.inf):
            layer[(frozenset([o.task]), k)] = c
    out: dict[frozenset[int], float] = {}
    while layer:
        nxt: dict[tuple[frozenset[int], int], float] = {}
        for (s, k), c in layer.items():
            out[s] = min(out.get(s, math.inf), c)
            here = fleet.options[k].dst
            for j in mine:
                o = fleet.options[j]
                if o.task in s or o.first:
                    continue
                cc = c + fleet.travel.get((r0, here, o.src), math.inf) + o.body_s
                key = (s | {o.task}, j)
                if cc <= upper_s + EPS and cc < nxt.get(key, math.inf):
                    nxt[key] = cc
        layer = nxt
    return out


def cover_bound_s(fleet: Fleet, upper_s: float, lower_s: float = 0.0, work: float = WORK) -> float:
    """The least ``T`` [s] in ``[lower_s, upper_s]`` at which the transports have a cover (see
    the module docstring); ``lower_s`` if none below it can be told infeasible. ``upper_s``:
    the makespan of a known schedule (its allocation is a cover)."""
    if fleet.tasks == 0:
        return 0.0
    cols = [(g, columns(fleet, g, upper_s)) for g in groups(fleet)]
    costs = sorted({c for _, cs in cols for c in cs.values() if c >= lower_s - EPS})
    if not costs:  # every set fits within lower_s
        return lower_s
    lo, hi = 0, len(costs)  # the least feasible candidate is costs[lo:hi], or none (lower_s)
    while lo < hi:
        mid = (lo + hi) // 2
        if _infeasible(fleet, cols, costs[mid], work):
            lo = mid + 1
        else:
            hi = mid
    return max(lower_s, costs[lo]) if lo < len(costs) else max(lower_s, upper_s)


def _infeasible(
    fleet: Fleet, cols: list[tuple[list[str], dict[frozenset[int], float]]], t: float, work: float
) -> bool:
    """Whether CP-SAT proves that no cover has every set within ``t`` [s]."""
    model = cp_model.CpModel()
    by_task: list[list[cp_model.IntVar]] = [[] for _ in range(fleet.tasks)]
    for g, cs in cols:
        ys = []
        for s, c in cs.items():
            if c <= t + EPS:
                y = model.new_bool_var("")
                ys.append(y)
                for task in s:
                    by_task[task].append(y)
        model.add(sum(ys) <= len(g))
    if any(not ys for ys in by_task):
        return True
    for ys in by_task:
        model.add_exactly_one(ys)
    solver = cp_model.CpSolver()
    solver.parameters.num_workers = 1
    solver.parameters.random_seed = 0
    solver.parameters.max_deterministic_time = work
    solver.parameters.max_time_in_seconds = 10 * work + 1.0  # a backstop only
    return solver.solve(model) == cp_model.INFEASIBLE
