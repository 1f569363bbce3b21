"""Allocation and scheduling of transports as a CP-SAT model (OR-Tools).

Per (task, robot, chain) option an optional interval: the approach drive (leaves at ``dep``,
sequence-dependent: from the robot's previous station; it may wait near the station, staged)
then the chain's body (``start`` .. ``end``). Exactly one option per task. Per robot a circuit
(``AddCircuit``) over a depot node (its start) and its options orders them: an arc i -> j makes
j's approach leave after i ends (and its park, if it parks), and its body start after the drive
from i's destination to j's source. One robot per station, with its approach and leave windows:
a robot holds a station from the last :func:`~planner.planning.schedule.stage_s` of its drive in
(the approach window) until it is clear of it (``leave_s`` into its drive out), as the schedule
(:mod:`planner.planning.schedule`) times a drive released by another robot's; these stays are
optional intervals, ``NoOverlap`` per station. Each drive also has a place in the sequential
plan (``at``), between its start and its end; a robot's stay at a station in the plan, from the
place of its drive in to just past the place of its drive out, is a second interval per stay,
``NoOverlap`` per station too: so the steps in the order of their places (drives) and starts (the
rest) are a sequential plan whose partial order the schedule times as the model did (a robot
leaves a station in the plan before the next one drives in, though it may arrive after it).
The gripper and the platform hold one object because a robot does one transport at a time (the
circuit); each object has one transport (a goal puts an object in one place), so transports on
one object need no precedence. Objective: the makespan, then the sum of the transports' ends
(no robot idle while a transport waits that it could do sooner), then the sum of durations.
Times in units of :data:`UNIT` [s].
"""

from __future__ import annotations

import itertools
import math
import random
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Literal

from ortools.sat.python import cp_model
from ortools.sat.python import cp_model_helper as cph

from domain.predicates import OFF_STATION
from planner.planning.fleet.bounds import lower_bound_s
from planner.planning.fleet.greedy import replay, sequences
from planner.planning.fleet.improve import TOTAL, improve_all
from planner.planning.fleet.problem import Fleet, Solution, SolveStatus, Visit
from planner.planning.schedule import stage_s

UNIT = 0.1  # [s] per model time unit
WORKERS = 1  # one search: deterministic under a work limit (two race: not)
SEED = 0
SEARCH_SHARE = 0.6  # of the time limit, the solver's (the rest: the local search's count)
WORK_PER_S = 0.03  # the whole model's deterministic work limit per second of its share: on
# fleets of 8-10 it rarely improves on its start, so the neighbourhoods get the time
BACKSTOP = 3.0  # the solver's wall-clock limit, in time limits (a backstop only)
LNS_PER_S = 10  # neighbourhoods solved per second of the time limit (a count, never a clock)
LNS_FREE = 2  # robots solved again with the one that finishes last (3: worse within the work)
LNS_WORK = 0.01  # the solver's deterministic work limit per neighbourhood (about 60 ms here)
GAP_LIMIT = 0.02  # stop once the makespan is within 2% of the proven bound
EVALS_PER_S = 100  # list schedules the local search times per second of the time limit (a
# count from the limit, never the clock: 250 in 2.5 s, about 0.6 s on ten robots here)
Hint = Mapping[str, Sequence[int]]  # robot -> the options it did in order (a plan's)
Objective = Literal["makespan", "cost"]


def _t(seconds: float) -> int:
    return round(seconds / UNIT)


@dataclass
class _Vars:
    pres: list[cp_model.IntVar]
    dep: list[cp_model.IntVar]
    start: list[cp_model.IntVar]
    end: list[cp_model.IntVar]
    done: list[cp_model.IntVar]
    park: list[cp_model.IntVar]
    park_t: list[int]
    at: list[tuple[cp_model.IntVar, cp_model.IntVar, cp_model.IntVar]]  # drives' plan points
    arcs: dict[str, dict[tuple[int, int], cph.Literal]]  # robot -> (node, node) -> literal
    travel: list[cp_model.IntVar]  # arc literals with a drive
    travel_s: list[int]  # their drives [UNIT]
    makespan: cp_model.IntVar
    stays: _Stays | None = None
    depot: dict[str, tuple[cp_model.IntVar, cp_model.IntVar]] | None = None  # clear of start
    there: list[cp_model.IntVar] | None = None  # the body's drive arrives


@dataclass
class _Stays:
    """Per option, the ends of its stays that its robot's next move decides: when its source
    stay begins (``src_in``, ``src_log``: held, and in the plan) and its destination stay ends
    (``dst_out``, ``dst_log``)."""

    src_in: list[cp_model.IntVar]
    src_log: list[cp_model.IntVar]
    dst_out: list[cp_model.IntVar]
    dst_log: list[cp_model.IntVar]


def solve(
    fleet: Fleet,
    time_limit_s: float = 5.0,
    hint: Hint | None = None,
    objective: Objective = "makespan",
) -> Solution:
    """The least-makespan schedule of ``fleet`` for ``time_limit_s`` [s] (a work limit from it,
    the start schedule's included), then the least sum of the transports' ends, then the least
    sum of durations (``objective="cost"``: the sum of durations, then the makespan; ``bound_s``
    is then the bound on the sum), as one weighted objective (:func:`_objective`: each weight
    above any value of what follows, so the order is strict), then :func:`_neighbourhoods`. ``hint``: a solution to start from
    (a previous plan); the solver starts from the better of it and the list schedule improved
    by local search (:mod:`planner.planning.fleet.greedy`, :mod:`~planner.planning.fleet.
    improve`), and returns that one if it finds nothing better. The makespan is at least
    :func:`planner.planning.fleet.bounds.lower_bound_s` (a constraint: the solver's bound
    starts there) and at most the start's (the horizon). Every duration is first rounded to
    the model's :data:`UNIT`, so that the start schedule is a solution of the model as it is
    (a complete hint)."""
    fleet = rounded(fleet)
    starts = [
        improve_all(fleet, sequences(fleet), min(TOTAL, round(EVALS_PER_S * time_limit_s))),
        replay(fleet, hint) if hint else None,
    ]
    known = [_from_visits(fleet, x, objective) for x in starts if x is not None]
    best = min(known, key=lambda x: (x.value_s, x.sum_s), default=None)
    h = _horizon(fleet)
    if best is not None and objective == "makespan":  # no better schedule ends later
        h = min(h, _t(best.makespan_s) + 2 * fleet.tasks + 2)
    model = cp_model.CpModel()
    v = _build(model, fleet, h)
    if best is not None:
        _hint_times(model, fleet, v, best.order, h)
    weight = _objective(model, fleet, v, h, objective)
    # the bound in model units, less the rounding of each transport's two durations
    floor = (
        max(0, math.floor(lower_bound_s(fleet) / UNIT) - fleet.tasks)
        if objective == "makespan"
        else 0
    )
    model.add(v.makespan >= floor)
    solver = _solver(time_limit_s)
    code = solver.solve(model)
    bound = max(floor, int(solver.best_objective_bound) // weight) * UNIT
    if code in (cp_model.OPTIMAL, cp_model.FEASIBLE):
        status = SolveStatus.OPTIMAL if code == cp_model.OPTIMAL else SolveStatus.FEASIBLE
        got = _read(fleet, v, solver, status, bound, objective)
    elif best is not None:
        got = replace(best, bound_s=min(bound, best.value_s))
    else:
        status = SolveStatus.INFEASIBLE if code == cp_model.INFEASIBLE else SolveStatus.UNKNOWN
        return Solution(status, {}, 0.0, 0.0, 0.0)
    if got.status is SolveStatus.FEASIBLE and objective == "makespan":
        got = _neighbourhoods(fleet, got, h, round(LNS_PER_S * time_limit_s))
    return got


def _neighbourhoods(fleet: Fleet, sol: Solution, h: int, rounds: int) -> Solution:
    """Large neighbourhood search: ``rounds`` times, the robot that finishes last and
    :data:`LNS_FREE` others (a fixed sequence of draws) are solved again together, on a model of
    only their transports' options and the others' own (the other robots keep their transports
    and their order, their times free); a better solution is kept. Each round has a work limit
    (:data:`LNS_WORK`), never a clock."""
    rng = random.Random(SEED)
    for _ in range(rounds):
        ends = {r: max((x.start_s + _busy_s(fleet, x) for x in xs), default=0.0) for r, xs in sol.order.items()}  # fmt: skip
        last = max(sorted(ends), key=lambda r: ends[r])
        others = [r for r in fleet.robots if r != last]
        free = {last, *rng.sample(others, min(LNS_FREE, len(others)))}
        got = _again(fleet, sol, free, h)
        if got is not None and _rank(fleet, got) < _rank(fleet, sol):
            sol = replace(got, status=sol.status, bound_s=sol.bound_s)
    return sol


def _rank(fleet: Fleet, sol: Solution) -> tuple[float, float, float]:
    """The makespan, the sum of the transports' ends, the sum of durations (model units)."""
    ends = sum(x.start_s + fleet.options[x.option].body_s + x.wait_s for xs in sol.order.values() for x in xs)  # fmt: skip
    return (_t(sol.makespan_s), _t(ends), _t(sol.sum_s))


def _again(fleet: Fleet, sol: Solution, free: set[str], h: int) -> Solution | None:
    """``sol`` with the robots ``free`` solved again (see :func:`_neighbourhoods`)."""
    kept = {x.option for r, xs in sol.order.items() if r not in free for x in xs}
    done = {fleet.options[k].task for k in kept}
    keep = [
        k
        for k, o in enumerate(fleet.options)
        if k in kept or (o.robot in free and o.task not in done)
    ]
    new = {k: a for a, k in enumerate(keep)}
    sub = replace(fleet, options=tuple(fleet.options[k] for k in keep))
    order = {r: [replace(x, option=new[x.option]) for x in xs] for r, xs in sol.order.items()}
    model = cp_model.CpModel()
    v = _build(model, sub, h)
    _hint_times(model, sub, v, order, h)
    _objective(model, sub, v, h, "makespan")
    for r in fleet.robots:
        if r not in free:
            _keep(model, sub, v, r, [x.option for x in order.get(r, ())])
    solver = _solver(0.0)
    solver.parameters.max_deterministic_time = LNS_WORK
    solver.parameters.max_time_in_seconds = BACKSTOP
    code = solver.solve(model)
    if code not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
        return None
    got = _read(sub, v, solver, SolveStatus.FEASIBLE, 0.0, "makespan")
    back = {r: tuple(replace(x, option=keep[x.option]) for x in xs) for r, xs in got.order.items()}
    return replace(got, order=back)


def _keep(
    model: cp_model.CpModel, fleet: Fleet, v: _Vars, robot: str, order: Sequence[int]
) -> None:
    """``robot`` does the options ``order`` in that order (its times free)."""
    taken = set(order)
    for k in fleet.options_of(robot):
        model.add(v.pres[k] == (k in taken))
    mine = {i: a for a, i in enumerate(fleet.options_of(robot), 1)}
    used = set(itertools.pairwise([0, *(mine[i] for i in order), 0]))
    for key, lit in v.arcs.get(robot, {}).items():
        if key[0] != key[1]:
            model.add(lit == (key in used))


def _objective(
    model: cp_model.CpModel, fleet: Fleet, v: _Vars, h: int, objective: Objective
) -> int:
    """Minimise the first objective times its weight plus the rest; returns the weight. The
    makespan first: then the sum of the transports' ends (no robot idle while a transport
    waits that it could do sooner), then the sum of durations; the sum of durations first
    (``"cost"``): then the makespan."""
    total = cp_model.LinearExpr.weighted_sum(
        [*v.pres, *v.travel, *v.park],
        [*(_t(o.body_s) for o in fleet.options), *v.travel_s, *v.park_t],
    )
    n = max(1, len(fleet.robots), len(fleet.options))
    if objective == "makespan":
        # each robot's durations fit in its time, so the sum is below h per robot; an option
        # not taken ends at its least (its body: a constant)
        ends = cp_model.LinearExpr.sum(v.end)
        flow = n * h + 1
        weight = flow * (n * h + 1)
        model.minimize(weight * v.makespan + flow * ends + total)
        return weight
    weight = h + 1
    model.minimize(weight * total + v.makespan)
    return weight


def rounded(fleet: Fleet) -> Fleet:
    """``fleet`` with every duration rounded to the model's :data:`UNIT`."""

    def u(x: float) -> float:
        return _t(x) * UNIT

    options = tuple(
        replace(o, body_s=u(o.body_s), arrive_s=u(o.arrive_s), drive_s=u(o.drive_s))
        for o in fleet.options
    )
    return replace(
        fleet,
        options=options,
        travel={k: u(x) for k, x in fleet.travel.items()},
        park_s={k: u(x) for k, x in fleet.park_s.items()},
        leave_s={k: u(x) for k, x in fleet.leave_s.items()},
    )


def _solver(time_limit_s: float) -> cp_model.CpSolver:
    """The solver for a time limit [s]: its work limit is deterministic (:data:`WORK_PER_S`);
    one search worker with a fixed seed (two race: the plan would depend on the machine's
    load); no presolve and no linear relaxation (its probing and the circuits' LP cost it a
    second on fleets of ten before the first neighbourhood search)."""
    s = cp_model.CpSolver()
    s.parameters.max_deterministic_time = WORK_PER_S * SEARCH_SHARE * time_limit_s
    s.parameters.max_time_in_seconds = BACKSTOP * time_limit_s
    s.parameters.num_workers = WORKERS
    s.parameters.cp_model_presolve = False
    s.parameters.linearization_level = 0
    s.parameters.relative_gap_limit = GAP_LIMIT
    s.parameters.random_seed = SEED
    return s


def _horizon(fleet: Fleet) -> int:
    longest = max(fleet.travel.values(), default=0.0)
    body = [0.0] * fleet.tasks
    for o in fleet.options:
        body[o.task] = max(body[o.task], o.body_s)
    return _t(sum(body) + (fleet.tasks + 1) * longest) + 1


def _build(model: cp_model.CpModel, fleet: Fleet, h: int) -> _Vars:
    n = len(fleet.options)
    pres = [model.new_bool_var(f"x{k}") for k in range(n)]
    dep = [model.new_int_var(0, h, f"dep{k}") for k in range(n)]
    start = [model.new_int_var(0, h, f"s{k}") for k in range(n)]
    end = [model.new_int_var(0, h, f"e{k}") for k in range(n)]
    makespan = model.new_int_var(0, h, "makespan")
    park = [model.new_bool_var(f"park{k}") for k in range(n)]
    park_t = [_t(fleet.park_s.get(o.robot, 0.0)) for o in fleet.options]
    done = [model.new_int_var(0, h, f"d{k}") for k in range(n)]  # the robot free again
    at = [
        (model.new_int_var(0, h, f"a{k}"), model.new_int_var(0, h, f"b{k}"), model.new_int_var(0, h, f"p{k}"))
        for k in range(n)
    ]  # fmt: skip
    stays = _Stays(*([model.new_int_var(0, h, "") for _ in range(n)] for _ in range(4)))
    for task in range(fleet.tasks):
        model.add_exactly_one(pres[k] for k, o in enumerate(fleet.options) if o.task == task)
    held: dict[str, list[cp_model.IntervalVar]] = {}  # station -> physical stays
    arrivals: list[cp_model.IntVar] = []
    plan: dict[str, list[cp_model.IntervalVar]] = {}  # station -> stays in the plan's order
    for k, o in enumerate(fleet.options):
        model.add(done[k] == end[k] + park_t[k] * park[k])
        there = model.new_int_var(0, h, f"t{k}")  # the body's drive arrives
        if o.drives:  # it may wait near the destination (staged)
            model.add(there >= start[k] + _t(o.arrive_s))
        else:
            model.add(there == start[k] + _t(o.arrive_s))
        arrivals.append(there)
        model.add(end[k] == there + _t(o.body_s) - _t(o.arrive_s))
        model.add(makespan >= done[k]).only_enforce_if(pres[k])
        if o.robot not in fleet.park_s:
            model.add(park[k] == 0)
        model.add_implication(park[k], pres[k])
        leave = _t(fleet.leave_s.get(o.robot, 0.0))
        a, b, p = at[k]
        model.add(dep[k] <= a)
        model.add(a <= start[k])
        off = start[k] + _t(o.arrive_s) - _t(o.drive_s)  # the body's drive leaves the source
        model.add(off <= b)
        model.add(b <= there)
        model.add(end[k] <= p)
        model.add(p <= done[k])
        model.add(stays.dst_out[k] == end[k] + leave).only_enforce_if(park[k])
        model.add(stays.dst_log[k] == p + 1).only_enforce_if(park[k])
        if o.drives and o.src != OFF_STATION:  # off every station: none to hold
            held.setdefault(o.src, []).append(_stay(model, stays.src_in[k], off + leave, pres[k], h))  # fmt: skip
            plan.setdefault(o.src, []).append(_stay(model, stays.src_log[k], b + 1, pres[k], h))
        phys_in = there - _t(stage_s(o.drive_s)) if o.drives else stays.src_in[k]
        log_in = b if o.drives else stays.src_log[k]
        held.setdefault(o.dst, []).append(_stay(model, phys_in, stays.dst_out[k], pres[k], h))
        plan.setdefault(o.dst, []).append(_stay(model, log_in, stays.dst_log[k], pres[k], h))
    v = _Vars(
        pres, dep, start, end, done, park, park_t, at, {}, [], [], makespan, stays, {}, arrivals
    )
    for r in fleet.robots:
        out, log_out = _circuit(model, fleet, v, stays, r, h)
        v.depot[r] = (out, log_out)  # type: ignore[index]
        here = fleet.start[r]
        if here != OFF_STATION:
            held.setdefault(here, []).append(model.new_interval_var(0, out, out, f"at0_{r}"))
            plan.setdefault(here, []).append(model.new_interval_var(0, log_out, log_out, ""))
    for s in fleet.held:
        for stays_at in (held, plan):
            stays_at.setdefault(s, []).append(model.new_fixed_size_interval_var(0, h, ""))
    for ivs in (*held.values(), *plan.values()):
        model.add_no_overlap(ivs)
    return v


def _stay(
    model: cp_model.CpModel,
    begin: cp_model.LinearExprT,
    finish: cp_model.LinearExprT,
    present: cp_model.IntVar,
    h: int,
) -> cp_model.IntervalVar:
    size = model.new_int_var(0, h, "")
    return model.new_optional_interval_var(begin, size, finish, present, "")


def _circuit(
    model: cp_model.CpModel, fleet: Fleet, v: _Vars, stays: _Stays, robot: str, h: int
) -> tuple[cp_model.IntVar, cp_model.IntVar]:
    """The robot's circuit and, per arc, when it leaves the station it drives from (held, and
    in the plan) and enters the next (see the module docstring); returns when it is clear of
    its start station (held, and in the plan)."""
    mine = fleet.options_of(robot)
    out0 = model.new_int_var(0, h, f"out0_{robot}")
    log0 = model.new_int_var(0, h, f"log0_{robot}")
    leave = _t(fleet.leave_s.get(robot, 0.0))
    arcs: dict[tuple[int, int], cph.Literal] = {}
    idle = model.new_bool_var(f"idle_{robot}")
    arcs[(0, 0)] = idle
    model.add(out0 == h).only_enforce_if(idle)
    model.add(log0 == h).only_enforce_if(idle)
    for a, k in enumerate(mine, 1):
        arcs[(a, a)] = ~v.pres[k]
        model.add_implication(idle, ~v.pres[k])
    if not mine:
        model.add(idle == 1)
        return out0, log0
    here = fleet.start[robot]
    nodes: list[tuple[int, int | None]] = [(0, None), *enumerate(mine, 1)]
    for a, i in nodes:
        src = here if i is None else fleet.options[i].dst
        out, log = (out0, log0) if i is None else (stays.dst_out[i], stays.dst_log[i])
        for b, j in enumerate(mine, 1):
            if a == b or (i is not None and fleet.options[j].first):
                continue
            lit = model.new_bool_var("")
            arcs[(a, b)] = lit
            d = _t(fleet.travel[(robot, src, fleet.options[j].src)])
            stays_on: list[cph.Literal] = [lit] if i is None else [lit, ~v.park[i]]
            if i is not None:
                model.add(v.dep[j] >= v.done[i]).only_enforce_if(lit)
                # parked: the drive back in comes from off every station
                _drive_in(model, v, stays, j, d, [lit, v.park[i]])
            if d > 0:  # a drive in may wait near the station (staged)
                model.add(v.start[j] >= v.dep[j] + d).only_enforce_if(lit)
            else:
                model.add(v.start[j] == v.dep[j]).only_enforce_if(lit)
            if d > 0:
                _drive_in(model, v, stays, j, d, stays_on)
                model.add(out == v.dep[j] + leave).only_enforce_if(stays_on)
                model.add(log == v.at[j][0] + 1).only_enforce_if(stays_on)
            else:  # no drive: it stays where it is
                for x in (stays.src_in[j], stays.src_log[j], out, log):
                    model.add(x == v.start[j]).only_enforce_if(stays_on)
            v.travel.append(lit)
            v.travel_s.append(d)
        if i is not None:
            back = model.new_bool_var("")
            arcs[(a, 0)] = back
            model.add(out == h).only_enforce_if([back, ~v.park[i]])
            model.add(log == h).only_enforce_if([back, ~v.park[i]])
    for a, k in enumerate(mine, 1):
        if fleet.options[k].first:  # a transport under way: the robot's first
            model.add(arcs[(0, a)] == 1)
    model.add_circuit([(a, b, lit) for (a, b), lit in arcs.items()])
    v.arcs[robot] = arcs
    robot_ivs = [
        model.new_optional_interval_var(
            v.dep[i], model.new_int_var(0, h, ""), v.done[i], v.pres[i], ""
        )
        for i in mine
    ]
    model.add_no_overlap(robot_ivs)
    return out0, log0


def _drive_in(
    model: cp_model.CpModel, v: _Vars, stays: _Stays, j: int, d: int, when: list[cph.Literal]
) -> None:
    """Option ``j``'s source stay begins with its approach drive's (``d`` [UNIT]) window."""
    model.add(stays.src_in[j] == v.start[j] - _t(stage_s(d * UNIT))).only_enforce_if(when)
    model.add(stays.src_log[j] == v.at[j][0]).only_enforce_if(when)


def _hint(model: cp_model.CpModel, fleet: Fleet, v: _Vars, hint: Hint) -> None:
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


def _hint_times(
    model: cp_model.CpModel,
    fleet: Fleet,
    v: _Vars,
    order: Mapping[str, Sequence[Visit]],
    h: int,
) -> None:
    """A complete solution (:mod:`planner.planning.fleet.greedy`, on the rounded fleet) as the
    hint: every variable the search decides, so that it starts from a solution."""
    _hint(model, fleet, v, {r: [x.option for x in xs] for r, xs in order.items()})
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
            s, dep = _t(x.start_s), _t(x.depart_s)
            a_in, a_body, a_park = (_t(t) for t in (x.at_s or (x.start_s, x.start_s, x.start_s)))
            d = _t(fleet.travel[(r, here, o.src)])
            drive_in = d > 0 or parked
            src_in, src_log = (s - _t(stage_s(d * UNIT)), a_in) if drive_in else (s, s)
            out_t, log_t = (dep + _t(fleet.leave_s.get(r, 0.0)), a_in + 1) if d > 0 else (s, s)
            if not parked:
                model.add_hint(out, out_t)
                model.add_hint(log, log_t)
            there = s + _t(o.arrive_s) + _t(x.wait_s)
            end = there + _t(o.body_s) - _t(o.arrive_s)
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
                model.add_hint(st.dst_out[k], end + _t(fleet.leave_s.get(r, 0.0)))
                model.add_hint(st.dst_log[k], a_park + 1)
            out, log = st.dst_out[k], st.dst_log[k]
            here, parked, span = o.dst, x.park, max(span, done)
        if not parked:
            model.add_hint(out, h)
            model.add_hint(log, h)
    model.add_hint(v.makespan, span)


def _read(
    fleet: Fleet,
    v: _Vars,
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
                (s.value(v.end[i]) - s.value(v.start[i]) - _t(fleet.options[i].body_s)) * UNIT,
            )
            for i in mine
        )
    taken = [x for vs in order.values() for x in vs]
    span = max((s.value(v.done[x.option]) * UNIT for x in taken), default=0.0)
    body = sum(_busy_s(fleet, x) for x in taken)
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


def _from_visits(fleet: Fleet, order: Mapping[str, Sequence[Visit]], objective: str) -> Solution:
    """A solution known without the solver (its bound 0 until the solver proves one)."""
    taken = [x for xs in order.values() for x in xs]
    span = max((x.start_s + _busy_s(fleet, x) for x in taken), default=0.0)
    total = sum(_busy_s(fleet, x) + x.start_s - x.depart_s for x in taken)
    ordered = {r: tuple(xs) for r, xs in order.items()}
    return _solution(SolveStatus.FEASIBLE, ordered, span, total, 0.0, objective)


def _busy_s(fleet: Fleet, x: Visit) -> float:
    """An option's body and, if it parks, its park [s]."""
    o = fleet.options[x.option]
    return o.body_s + x.wait_s + (fleet.park_s.get(o.robot, 0.0) if x.park else 0.0)
