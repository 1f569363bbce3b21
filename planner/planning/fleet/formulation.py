"""The CP-SAT formulation of the fleet model (see :mod:`planner.planning.fleet.model`): its
variables, constraints and objective, in units of :data:`UNIT` [s]."""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Literal

from ortools.sat.python import cp_model
from ortools.sat.python import cp_model_helper as cph

from domain.predicates import OFF_STATION
from planner.planning.fleet.problem import Fleet
from planner.planning.schedule import stage_s

UNIT = 0.1  # [s] per model time unit


Hint = Mapping[str, Sequence[int]]  # robot -> the options it did in order (a plan's)


Objective = Literal["makespan", "cost"]


def units(seconds: float) -> int:
    return round(seconds / UNIT)


@dataclass
class Vars:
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
    stays: Stays | None = None
    depot: dict[str, tuple[cp_model.IntVar, cp_model.IntVar]] | None = None  # clear of start
    there: list[cp_model.IntVar] | None = None  # the body's drive arrives


@dataclass
class Stays:
    """Per option, the ends of its stays that its robot's next move decides: when its source
    stay begins (``src_in``, ``src_log``: held, and in the plan) and its destination stay ends
    (``dst_out``, ``dst_log``)."""

    src_in: list[cp_model.IntVar]
    src_log: list[cp_model.IntVar]
    dst_out: list[cp_model.IntVar]
    dst_log: list[cp_model.IntVar]


def rounded(fleet: Fleet) -> Fleet:
    """``fleet`` with every duration rounded to the model's :data:`UNIT`."""

    def u(x: float) -> float:
        return units(x) * UNIT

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


def horizon(fleet: Fleet) -> int:
    longest = max(fleet.travel.values(), default=0.0)
    body = [0.0] * fleet.tasks
    for o in fleet.options:
        body[o.task] = max(body[o.task], o.body_s)
    return units(sum(body) + (fleet.tasks + 1) * longest) + 1


def build(model: cp_model.CpModel, fleet: Fleet, h: int) -> Vars:
    n = len(fleet.options)
    pres = [model.new_bool_var(f"x{k}") for k in range(n)]
    dep = [model.new_int_var(0, h, f"dep{k}") for k in range(n)]
    start = [model.new_int_var(0, h, f"s{k}") for k in range(n)]
    end = [model.new_int_var(0, h, f"e{k}") for k in range(n)]
    makespan = model.new_int_var(0, h, "makespan")
    park = [model.new_bool_var(f"park{k}") for k in range(n)]
    park_t = [units(fleet.park_s.get(o.robot, 0.0)) for o in fleet.options]
    done = [model.new_int_var(0, h, f"d{k}") for k in range(n)]  # the robot free again
    at = [
        (model.new_int_var(0, h, f"a{k}"), model.new_int_var(0, h, f"b{k}"), model.new_int_var(0, h, f"p{k}"))
        for k in range(n)
    ]  # fmt: skip
    stays = Stays(*([model.new_int_var(0, h, "") for _ in range(n)] for _ in range(4)))
    for task in range(fleet.tasks):
        model.add_exactly_one(pres[k] for k, o in enumerate(fleet.options) if o.task == task)
    held: dict[str, list[cp_model.IntervalVar]] = {}  # station -> physical stays
    arrivals: list[cp_model.IntVar] = []
    plan: dict[str, list[cp_model.IntervalVar]] = {}  # station -> stays in the plan's order
    for k, o in enumerate(fleet.options):
        model.add(done[k] == end[k] + park_t[k] * park[k])
        there = model.new_int_var(0, h, f"t{k}")  # the body's drive arrives
        if o.drives:  # it may wait near the destination (staged)
            model.add(there >= start[k] + units(o.arrive_s))
        else:
            model.add(there == start[k] + units(o.arrive_s))
        arrivals.append(there)
        model.add(end[k] == there + units(o.body_s) - units(o.arrive_s))
        model.add(makespan >= done[k]).only_enforce_if(pres[k])
        if o.robot not in fleet.park_s:
            model.add(park[k] == 0)
        model.add_implication(park[k], pres[k])
        leave = units(fleet.leave_s.get(o.robot, 0.0))
        a, b, p = at[k]
        model.add(dep[k] <= a)
        model.add(a <= start[k])
        off = start[k] + units(o.arrive_s) - units(o.drive_s)  # the body's drive leaves the source
        model.add(off <= b)
        model.add(b <= there)
        model.add(end[k] <= p)
        model.add(p <= done[k])
        model.add(stays.dst_out[k] == end[k] + leave).only_enforce_if(park[k])
        model.add(stays.dst_log[k] == p + 1).only_enforce_if(park[k])
        if o.drives and o.src != OFF_STATION:  # off every station: none to hold
            held.setdefault(o.src, []).append(_stay(model, stays.src_in[k], off + leave, pres[k], h))  # fmt: skip
            plan.setdefault(o.src, []).append(_stay(model, stays.src_log[k], b + 1, pres[k], h))
        phys_in = there - units(stage_s(o.drive_s)) if o.drives else stays.src_in[k]
        log_in = b if o.drives else stays.src_log[k]
        held.setdefault(o.dst, []).append(_stay(model, phys_in, stays.dst_out[k], pres[k], h))
        plan.setdefault(o.dst, []).append(_stay(model, log_in, stays.dst_log[k], pres[k], h))
    v = Vars(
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
    model: cp_model.CpModel, fleet: Fleet, v: Vars, stays: Stays, robot: str, h: int
) -> tuple[cp_model.IntVar, cp_model.IntVar]:
    """The robot's circuit and, per arc, when it leaves the station it drives from (held, and
    in the plan) and enters the next (see the module docstring); returns when it is clear of
    its start station (held, and in the plan)."""
    mine = fleet.options_of(robot)
    out0 = model.new_int_var(0, h, f"out0_{robot}")
    log0 = model.new_int_var(0, h, f"log0_{robot}")
    leave = units(fleet.leave_s.get(robot, 0.0))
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
            d = units(fleet.travel[(robot, src, fleet.options[j].src)])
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
    model: cp_model.CpModel, v: Vars, stays: Stays, j: int, d: int, when: list[cph.Literal]
) -> None:
    """Option ``j``'s source stay begins with its approach drive's (``d`` [UNIT]) window."""
    model.add(stays.src_in[j] == v.start[j] - units(stage_s(d * UNIT))).only_enforce_if(when)
    model.add(stays.src_log[j] == v.at[j][0]).only_enforce_if(when)


def keep_order(
    model: cp_model.CpModel, fleet: Fleet, v: Vars, robot: str, order: Sequence[int]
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


def keep_sequence(
    model: cp_model.CpModel, fleet: Fleet, v: Vars, robot: str, order: Sequence[int]
) -> None:
    """``robot`` does the options ``order`` in that order (its times free), and may do others
    between them: of two options of ``order`` an arc joins only consecutive ones, and each
    begins after the one before it ended."""
    for k in order:
        model.add(v.pres[k] == 1)
    mine = {i: a for a, i in enumerate(fleet.options_of(robot), 1)}
    kept = {0, *(mine[i] for i in order)}
    allowed = set(itertools.pairwise([0, *(mine[i] for i in order), 0]))
    for (a, b), lit in v.arcs.get(robot, {}).items():
        if a != b and a in kept and b in kept and (a, b) not in allowed:
            model.add(lit == 0)
    for i, j in itertools.pairwise(order):
        model.add(v.dep[j] >= v.done[i])


def objective_of(
    model: cp_model.CpModel, fleet: Fleet, v: Vars, h: int, objective: Objective
) -> int:
    """Minimise the first objective times its weight plus the rest; returns the weight. The
    makespan first: then the robots left idle (as many robots at work as the makespan allows:
    with the ends first, the neighbourhoods left 3 of 10 robots idle on a 12-goal floor), then
    the sum of the transports' ends (no robot idle while a transport waits that it could do
    sooner), then the sum of durations; the sum of durations first
    (``"cost"``): then the makespan."""
    total = cp_model.LinearExpr.weighted_sum(
        [*v.pres, *v.travel, *v.park],
        [*(units(o.body_s) for o in fleet.options), *v.travel_s, *v.park_t],
    )
    n = max(1, len(fleet.robots), len(fleet.options))
    if objective == "makespan":
        # each robot's durations fit in its time, so the sum is below h per robot; an option
        # not taken ends at its least (its body: a constant)
        ends = cp_model.LinearExpr.sum(v.end)
        flow = n * h + 1
        spread = flow * (n * h + 1)
        idle = cp_model.LinearExpr.sum([arcs[(0, 0)] for arcs in v.arcs.values()])
        weight = spread * (len(fleet.robots) + 1)
        model.minimize(weight * v.makespan + spread * idle + flow * ends + total)
        return weight
    weight = h + 1
    model.minimize(weight * total + v.makespan)
    return weight
