"""Large neighbourhood search on a fleet model's solution: robots solved again together."""

from __future__ import annotations

import random
from dataclasses import replace

from ortools.sat.python import cp_model

from planner.planning.fleet.formulation import build, keep_order, objective_of, units
from planner.planning.fleet.problem import Fleet, Solution, SolveStatus
from planner.planning.fleet.reading import busy_s, hint_times, read
from planner.planning.fleet.solver import BACKSTOP, SEED, make_solver

LNS_FREE = 2  # robots solved again with the one that finishes last (3: worse within the work)


LNS_WORK = 0.02  # the solver's deterministic work limit per neighbourhood (about 0.1 s here):
# on the four worst floors of bench fleet (8/16 seeds 1, 4; 10/16 seed 1; 8/12 seed 1), from the
# same start, 25 rounds of 0.01 reached a mean makespan of 167.3 s, 12 of 0.03 148.7 s, 18 of
# 0.02 145.3 s, 25 of 0.03 140.1 s (CP-SAT alone given 90 s on two workers: 132.2 s)


def neighbourhoods(
    fleet: Fleet, sol: Solution, h: int, rounds: int, work: float = LNS_WORK
) -> Solution:
    """Large neighbourhood search: ``rounds`` times, the robot that finishes last and
    :data:`LNS_FREE` others (a fixed sequence of draws) are solved again together, on a model of
    only their transports' options and the others' own (the other robots keep their transports
    and their order, their times free); a better solution is kept. Each round has a work limit
    (``work``, :data:`LNS_WORK` unless told), never a clock."""
    rng = random.Random(SEED)
    for _ in range(rounds):
        ends = {r: max((x.start_s + busy_s(fleet, x) for x in xs), default=0.0) for r, xs in sol.order.items()}  # fmt: skip
        last = max(sorted(ends), key=lambda r: ends[r])
        others = [r for r in fleet.robots if r != last]
        free = {last, *rng.sample(others, min(LNS_FREE, len(others)))}
        got = _again(fleet, sol, free, h, work)
        if got is not None and _rank(fleet, got) < _rank(fleet, sol):
            sol = replace(got, status=sol.status, bound_s=sol.bound_s)
    return sol


def _rank(fleet: Fleet, sol: Solution) -> tuple[float, int, float, float]:
    """The makespan, the robots left idle, the sum of the transports' ends, the sum of
    durations (model units): the model's objective, in its order."""
    ends = sum(x.start_s + fleet.options[x.option].body_s + x.wait_s for xs in sol.order.values() for x in xs)  # fmt: skip
    idle = sum(not sol.order.get(r) for r in fleet.robots)
    return (units(sol.makespan_s), idle, units(ends), units(sol.sum_s))


def _again(fleet: Fleet, sol: Solution, free: set[str], h: int, work: float) -> Solution | None:
    """``sol`` with the robots ``free`` solved again (see :func:`~planner.planning.fleet.neighbourhoods.neighbourhoods`)."""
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
    v = build(model, sub, h)
    hint_times(model, sub, v, order, h)
    objective_of(model, sub, v, h, "makespan")
    for r in fleet.robots:
        if r not in free:
            keep_order(model, sub, v, r, [x.option for x in order.get(r, ())])
    solver = make_solver(0.0)
    solver.parameters.max_deterministic_time = work
    solver.parameters.max_time_in_seconds = BACKSTOP
    code = solver.solve(model)
    if code not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
        return None
    got = read(sub, v, solver, SolveStatus.FEASIBLE, 0.0, "makespan")
    back = {r: tuple(replace(x, option=keep[x.option]) for x in xs) for r, xs in got.order.items()}
    return replace(got, order=back)
