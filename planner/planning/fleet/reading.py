"""The fleet model's start and its answer: a known solution as the solver's hint, and the
solver's values read back as a :class:`~planner.planning.fleet.problem.Solution`."""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence

from ortools.sat.python import cp_model

from planner.planning.fleet.formulation import UNIT, Hint, Vars, units
from planner.planning.fleet.problem import Fleet, Solution, SolveStatus, Visit
from planner.planning.schedule import stage_s


def hint(model: cp_model.CpModel, fleet: Fleet, v: Vars, hint: Hint) -> None:
    hinted = {i for order in hint.values() for i in order}
    for k in range(len(fleet.options)):
        model.add_hint(v.pres[k], k in hinted)
    for r, order in hint.items():
        mine = {i: a for a, i in enumerate(fleet.options_of(r), 1)}
        nodes = [0, *(mine[i] for i in order if i in mine), 0]
        used = set(itertools.pairwise(nodes))
        for key, lit in v.arcs.get(r, {}).items():
            if key[0] != key[1]:
                model.add_hint(lit, key in used)


def hint_times(
    model: cp_model.CpModel,
    fleet: Fleet,
    v: Vars,
    order: Mapping[str, Sequence[Visit]],
    h: int,
) -> None:
    """A complete solution (:mod:`planner.planning.fleet.greedy`, on the rounded fleet) as the
    hint: every variable the search decides, so that it starts from a solution."""
    hint(model, fleet, v, {r: [x.option for x in xs] for r, xs in order.items()})
    assert v.stays is not None and v.depot is not None
    st = v.stays
    span = 0
    for r in fleet.robots:
        xs = list(order.get(r, ()))
        if r in v.arcs:
            model.add_hint(v.arcs[r][(0, 0)], not xs)
        here, parked = fleet.start[r], False
        out, log = v.depot[r]
        for x in xs:
            k, o = x.option, fleet.options[x.option]
            s, dep = units(x.start_s), units(x.depart_s)
            a_in, a_body, a_park = (units(t) for t in (x.at_s or (x.start_s, x.start_s, x.start_s)))
            d = units(fleet.travel[(r, here, o.src)])
            drive_in = d > 0 or parked
            src_in, src_log = (s - units(stage_s(d * UNIT)), a_in) if drive_in else (s, s)
            out_t, log_t = (dep + units(fleet.leave_s.get(r, 0.0)), a_in + 1) if d > 0 else (s, s)
            if not parked:
                model.add_hint(out, out_t)
                model.add_hint(log, log_t)
            there = s + units(o.arrive_s) + units(x.wait_s)
            end = there + units(o.body_s) - units(o.arrive_s)
            done = end + (v.park_t[k] if x.park else 0)
            assert v.there is not None
            model.add_hint(v.there[k], there)
            for var, val in (
                (v.dep[k], dep), (v.start[k], s), (v.end[k], end), (v.done[k], done),
                (v.park[k], x.park), (v.at[k][0], a_in), (v.at[k][1], a_body),
                (v.at[k][2], a_park), (st.src_in[k], src_in), (st.src_log[k], src_log),
            ):  # fmt: skip
                model.add_hint(var, val)
            if x.park:
                model.add_hint(st.dst_out[k], end + units(fleet.leave_s.get(r, 0.0)))
                model.add_hint(st.dst_log[k], a_park + 1)
            out, log = st.dst_out[k], st.dst_log[k]
            here, parked, span = o.dst, x.park, max(span, done)
        if not parked:
            model.add_hint(out, h)
            model.add_hint(log, h)
    model.add_hint(v.makespan, span)


def read(
    fleet: Fleet,
    v: Vars,
    s: cp_model.CpSolver,
    status: SolveStatus,
    bound: float,
    objective: str,
) -> Solution:
    order: dict[str, tuple[Visit, ...]] = {}
    for r in fleet.robots:
        mine = [i for i in fleet.options_of(r) if s.boolean_value(v.pres[i])]
        mine.sort(key=lambda i: s.value(v.start[i]))
        order[r] = tuple(
            Visit(
                i,
                s.value(v.dep[i]) * UNIT,
                s.value(v.start[i]) * UNIT,
                s.boolean_value(v.park[i]),
                (
                    s.value(v.at[i][0]) * UNIT,
                    s.value(v.at[i][1]) * UNIT,
                    s.value(v.at[i][2]) * UNIT,
                ),
                (s.value(v.end[i]) - s.value(v.start[i]) - units(fleet.options[i].body_s)) * UNIT,
            )
            for i in mine
        )
    taken = [x for vs in order.values() for x in vs]
    span = max((s.value(v.done[x.option]) * UNIT for x in taken), default=0.0)
    body = sum(busy_s(fleet, x) for x in taken)
    drives = sum(x.start_s - x.depart_s for vs in order.values() for x in vs)
    return _solution(status, order, span, body + drives, bound, objective)


def _solution(
    status: SolveStatus,
    order: dict[str, tuple[Visit, ...]],
    span: float,
    total: float,
    bound: float,
    objective: str,
) -> Solution:
    primary = span if objective == "makespan" else total
    return Solution(status, order, span, total, min(bound, primary), primary)


def from_visits(fleet: Fleet, order: Mapping[str, Sequence[Visit]], objective: str) -> Solution:
    """A solution known without the solver (its bound 0 until the solver proves one)."""
    taken = [x for xs in order.values() for x in xs]
    span = max((x.start_s + busy_s(fleet, x) for x in taken), default=0.0)
    total = sum(busy_s(fleet, x) + x.start_s - x.depart_s for x in taken)
    ordered = {r: tuple(xs) for r, xs in order.items()}
    return _solution(SolveStatus.FEASIBLE, ordered, span, total, 0.0, objective)


def busy_s(fleet: Fleet, x: Visit) -> float:
    """An option's body and, if it parks, its park [s]."""
    o = fleet.options[x.option]
    return o.body_s + x.wait_s + (fleet.park_s.get(o.robot, 0.0) if x.park else 0.0)
