"""Large neighbourhood search on a fleet model's solution: robots solved again together.

Two phases. First (:func:`neighbourhoods`' ``first`` rounds) the robot that finishes last and
:data:`LNS_FREE` others drawn by a fixed seed. Then, on a plan's longer limit, a descent that
starts small: the last robot with one other (each other robot once, in a seeded order; a pair's
model is small and often solved to optimality, so a pair tried is not tried again while neither
robot's transports change), once no pair gains with 2, then 3 others (:data:`LARGEST`), each
size :data:`TRIES` times without a gain; any gain goes back to pairs. On bench fleet's 20 floors
pairs gained 23 s of makespan per CPU second, 3 and 4 robots 2-4 s. The search ends when the
makespan is the bound's, when :data:`FLAT` neighbourhoods in a row did not shorten it, when the
largest size failed :data:`STALL` times in a row, or when its work budget is spent: counts and
work limits, never a clock. A neighbourhood drawn again on the same solution is not solved
again (the same model, hint and work limit: the same result, rejected), its work counted as the
first time's: the same plans in fewer solves.
"""

from __future__ import annotations

import random
from dataclasses import replace

from ortools.sat.python import cp_model

from planner.planning.fleet.formulation import build, keep_order, objective_of, units
from planner.planning.fleet.problem import Fleet, Solution, SolveStatus
from planner.planning.fleet.reading import busy_s, hint_times, read
from planner.planning.fleet.solver import BACKSTOP, SEED, make_solver

LNS_FREE = 2  # others freed with the last robot in the first phase (3: worse within the work)


LNS_WORK = 0.02  # the solver's deterministic work limit per neighbourhood of three robots (about
# 0.1 s here); a pair's is half (GROW). On the four worst floors of bench fleet (8/16 seeds 1, 4;
# 10/16 seed 1; 8/12 seed 1), from the same start, 25 rounds of 0.01 reached a mean makespan of
# 167.3 s, 12 of 0.03 148.7 s, 18 of 0.02 145.3 s, 25 of 0.03 140.1 s (CP-SAT alone given 90 s
# on two workers: 132.2 s)


GROW = 2.0  # the work limit's factor per robot freed


LARGEST = 3  # others freed with the last robot in the descent, at most


TRIES = 6  # neighbourhoods of a size between pairs and the largest without a gain: the next size


STALL = 15  # neighbourhoods of the largest size in a row without a gain: the search ends


FLAT = 16  # neighbourhoods in a row that did not shorten the makespan: the search ends (on bench
# fleet's 20 floors: 30 gave 16/20 within 1.25x the bound, mean makespan 140.4 s, 3.2 s of CPU;
# 16 the same 16/20, 141.5 s, 2.6 s; 12 15/20, 143.0 s, 2.2 s)


def neighbourhoods(
    fleet: Fleet,
    sol: Solution,
    h: int,
    first: int,
    rounds: int,
    budget: float,
    work: float = LNS_WORK,
) -> Solution:
    """Large neighbourhood search (see the module docstring): ``first`` rounds of the first
    phase, then the descent, ``rounds`` neighbourhoods in all at most; each solves the robots
    freed again together, on a model of only their transports' options and the others' own (the
    other robots keep their transports and their order, their times free), and a better
    solution is kept. ``work``: a neighbourhood of three robots' work limit (:data:`LNS_WORK`
    unless told), :data:`GROW` times less or more per robot; ``budget``: the work in all (a
    neighbourhood counts at least a pair's limit)."""
    rng = random.Random(SEED)
    size, fails, spent, flat = 1, 0, 0.0, 0
    tried: set[tuple[str, str]] = set()
    seen: dict[frozenset[str], float] = {}  # neighbourhoods solved on this solution: their work
    for n in range(rounds):
        if spent >= budget or flat >= FLAT or sol.makespan_s <= sol.bound_s + 1e-6:
            break
        last = _last(fleet, sol)
        others = [r for r in fleet.robots if r != last]
        if not others:
            break
        left = [r for r in others if (last, r) not in tried]
        if n < first:
            pick = rng.sample(others, min(LNS_FREE, len(others)))
        elif size == 1 and left:
            pick = [rng.choice(left)]
            tried.add((last, pick[0]))
        else:
            size = max(size, 2)
            pick = rng.sample(others, min(size, len(others)))
        limit = work * GROW ** (len(pick) - LNS_FREE)
        free = frozenset({last, *pick})
        if free in seen:  # the same model, hint and limit: the same (rejected) result
            got, used = None, seen[free]
        else:
            got, used = _again(fleet, sol, set(free), h, limit)
            seen[free] = used
        spent += max(used, work / GROW)  # at least a pair's: its model's build
        flat += 1
        if got is not None and _rank(fleet, got) < _rank(fleet, sol):
            if units(got.makespan_s) < units(sol.makespan_s):
                flat = 0
            tried = {p for p in tried if not set(p) & free}
            sol = replace(got, status=sol.status, bound_s=sol.bound_s)
            seen.clear()
            size, fails = 1, 0
        elif n >= first and size > 1:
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
