"""Large neighbourhood search on a fleet model's solution: robots solved again together."""

from __future__ import annotations

import random
from dataclasses import replace

from ortools.sat.python import cp_model

from planner.planning.fleet.formulation import build, keep_order, objective_of, units
from planner.planning.fleet.problem import Fleet, Solution, SolveStatus
from planner.planning.fleet.reading import busy_s, hint_times, read
from planner.planning.fleet.solver import BACKSTOP, SEED, make_solver

LNS_WORK = 0.01  # the solver's deterministic work limit of a neighbourhood of two robots (about
# 0.05 s here); each size up (:data:`GROW`) doubles it


GROW = 2.0  # the work limit's factor per robot freed beyond two


LARGEST = 3  # robots freed with the one that finishes last, at most


TRIES = 6  # neighbourhoods of more than two robots in a row without a gain before the next size
# (after the largest: the search ends). On the five worst floors of bench fleet (8/16 seeds 0, 1,
# 4; 10/16 seed 2; 8/12 seed 2), from the same start: the last robot and 2 random others, 18
# rounds of 0.02, mean makespan 161.4 s; 36 of 0.02: 157.3 s; pairs first (each other robot in
# a seeded order until one gains), then 3, then 4 robots: 142.0 s in 0.72 work


STALL = 15  # neighbourhoods of the largest size in a row without a gain: the search ends


def neighbourhoods(
    fleet: Fleet, sol: Solution, h: int, rounds: int, budget: float, work: float = LNS_WORK
) -> Solution:
    """Large neighbourhood search: the robot that finishes last and others are solved again
    together, on a model of only their transports' options and the others' own (the other
    robots keep their transports and their order, their times free); a better solution is kept.
    First with one other robot each (in a fixed seeded order; a pair's model is small, often
    solved to optimality, and a pair tried is not tried again while neither robot's transports
    change), once no pair gains with 2, then up to :data:`LARGEST` others drawn by a fixed seed,
    :data:`TRIES` times each size without a gain; any gain goes back to pairs. At most
    ``rounds`` neighbourhoods and ``budget`` of the solver's deterministic work in all
    (``work`` each for a pair, :data:`GROW` times more per robot more); it ends early once the
    makespan is the bound's or :data:`STALL` neighbourhoods of the largest size in a row gained
    nothing: a count and a work limit, never a clock."""
    rng = random.Random(SEED)
    size, fails, spent = 1, 0, 0.0
    tried: set[tuple[str, str]] = set()
    for _ in range(rounds):
        if spent >= budget or sol.makespan_s <= sol.bound_s + 1e-6:
            break
        last = _last(fleet, sol)
        others = [r for r in fleet.robots if r != last]
        if not others:
            break
        left = [r for r in others if (last, r) not in tried]
        if size == 1 and left:
            pick = [rng.choice(left)]
            tried.add((last, pick[0]))
        else:
            size = max(size, 2)
            pick = rng.sample(others, min(size, len(others)))
        limit = work * GROW ** (len(pick) - 1)
        got, used = _again(fleet, sol, {last, *pick}, h, limit)
        spent += used
        if got is not None and _rank(fleet, got) < _rank(fleet, sol):
            moved = {last, *pick}
            tried = {p for p in tried if not set(p) & moved}
            sol = replace(got, status=sol.status, bound_s=sol.bound_s)
            size, fails = 1, 0
        elif size > 1:
            fails += 1
            if size >= min(LARGEST, len(others)):
                if fails >= STALL:
                    break
            elif fails >= TRIES:
                size, fails = size + 1, 0
    return sol


def _last(fleet: Fleet, sol: Solution) -> str:
    ends = {r: max((x.start_s + busy_s(fleet, x) for x in xs), default=0.0) for r, xs in sol.order.items()}  # fmt: skip
    return max(sorted(ends), key=lambda r: ends[r])


def _rank(fleet: Fleet, sol: Solution) -> tuple[float, int, float, float]:
    """The makespan, the robots left idle, the sum of the transports' ends, the sum of
    durations (model units): the model's objective, in its order."""
    ends = sum(x.start_s + fleet.options[x.option].body_s + x.wait_s for xs in sol.order.values() for x in xs)  # fmt: skip
    idle = sum(not sol.order.get(r) for r in fleet.robots)
    return (units(sol.makespan_s), idle, units(ends), units(sol.sum_s))


def _again(
    fleet: Fleet, sol: Solution, free: set[str], h: int, work: float
) -> tuple[Solution | None, float]:
    """``sol`` with the robots ``free`` solved again (see :func:`neighbourhoods`), and the
    solver's deterministic work it took."""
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
    used = solver.deterministic_time
    if code not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
        return None, used
    got = read(sub, v, solver, SolveStatus.FEASIBLE, 0.0, "makespan")
    back = {r: tuple(replace(x, option=keep[x.option]) for x in xs) for r, xs in got.order.items()}
    return replace(got, order=back), used
