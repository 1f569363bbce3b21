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
one object need no precedence. Objective: the makespan, then the robots left idle, then the sum of
the transports' ends (no robot idle while a transport waits that it could do sooner), then the
sum of durations.
Times in units of :data:`UNIT` [s].
"""

from __future__ import annotations

import math
from dataclasses import replace

from ortools.sat.python import cp_model

from planner.planning.fleet.bounds import lower_bound_s
from planner.planning.fleet.cover import cover_bound_s
from planner.planning.fleet.cycles import cycle_bound_s
from planner.planning.fleet.formulation import (
    UNIT,
    Hint,
    Objective,
    build,
    horizon,
    objective_of,
    rounded,
    units,
)
from planner.planning.fleet.greedy import replay, sequences
from planner.planning.fleet.improve import TOTAL, improve_all
from planner.planning.fleet.neighbourhoods import LNS_WORK, SPREAD, neighbourhoods
from planner.planning.fleet.problem import Fleet, Solution, SolveStatus
from planner.planning.fleet.reading import from_visits, hint_times, read
from planner.planning.fleet.solver import LOAD_ONLY, make_solver, work_of

__all__ = ["UNIT", "Hint", "Objective", "solve"]
LNS_PER_S = 7  # neighbourhoods of the search's first phase per second of the time limit (a count,
# never a clock): 18 in 2.5 s, 2 in a replan's 0.3 s (all it does)


LNS_FULL_PER_S = 40  # neighbourhoods in all per second of a limit from FULL_FROM_S: 100 in 2.5 s
# (bench fleet's floors end earlier: the descent stalls, or the work budget is spent)


LNS_WORK_PER_S = 0.034  # each neighbourhood's work limit per second of the time limit, at most
# LNS_WORK: 0.02 in 2.5 s, 0.01 in a replan's 0.3 s


LNS_BUDGET_PER_S = 0.35  # the neighbourhoods' deterministic work in all per second of the limit
# (0.875 in 2.5 s): most searches end by their rounds without a gain first; with 0.25, 8 / 16
# seed 8 (no bench row has it) was stopped while still gaining at 1.264x the bound, 1.200x now
# (0.9 s more); the other 39 dumped fleets of bench fleet's sizes, seeds 0-9, the same plans in
# the same time (1.003x, side by side)


FULL_FROM_S = 1.0  # [s] limits from this one compute the cover bound (tens of ms on fleets of
# ten) and go on to the search's descent; a replan's short limit keeps its bound and its count


EVALS_PER_S = 40  # list schedules the local search times per second of the time limit (a
# count from the limit, never the clock: 100 in 2.5 s, 12 in a replan's 0.3 s); the
# neighbourhoods reach as good a plan from the first list schedule as from 250 or 1000 evals'
# (the four worst floors: 141.6 s, 145.3 s and 142.1 s mean after 18 neighbourhoods of 0.02)


def solve(
    fleet: Fleet,
    time_limit_s: float = 5.0,
    hint: Hint | None = None,
    objective: Objective = "makespan",
) -> Solution:
    """The least-makespan schedule of ``fleet`` for ``time_limit_s`` [s] (a work limit from it,
    the start schedule's included), then the least sum of the transports' ends, then the least
    sum of durations (``objective="cost"``: the sum of durations, then the makespan; ``bound_s``
    is then the bound on the sum), as one weighted objective (:func:`~planner.planning.fleet.formulation.objective_of`: each weight
    above any value of what follows, so the order is strict), then :func:`~planner.planning.fleet.neighbourhoods.neighbourhoods`. ``hint``: a solution to start from
    (a previous plan); the solver starts from the better of it and the list schedule improved
    by local search (:mod:`planner.planning.fleet.greedy`, :mod:`~planner.planning.fleet.
    improve`), and returns that one if it finds nothing better. The makespan is at least
    :func:`planner.planning.fleet.bounds.lower_bound_s` and
    :func:`planner.planning.fleet.cycles.cycle_bound_s` and, on a limit from
    :data:`FULL_FROM_S`, :func:`planner.planning.fleet.cover.cover_bound_s` (a constraint: the
    solver's bound starts there) and at most the start's (the horizon). Every duration is first rounded to
    the model's :data:`UNIT`, so that the start schedule is a solution of the model as it is
    (a complete hint). A limit whose whole-model work would only load the model
    (:data:`~planner.planning.fleet.solver.LOAD_ONLY` per option: fleets of 8-10 robots) goes
    from the start straight to the neighbourhoods, its bound the lower bound's."""
    fleet = rounded(fleet)
    starts = [
        improve_all(fleet, sequences(fleet), min(TOTAL, round(EVALS_PER_S * time_limit_s))),
        replay(fleet, hint) if hint else None,
    ]
    known = [from_visits(fleet, x, objective) for x in starts if x is not None]
    best = min(known, key=lambda x: (x.value_s, x.sum_s), default=None)
    h = horizon(fleet)
    if best is not None and objective == "makespan":  # no better schedule ends later
        h = min(h, units(best.makespan_s) + 2 * fleet.tasks + 2)
    # the bound in model units, less the rounding of each transport's two durations
    floor = (
        max(0, math.floor(max(lower_bound_s(fleet), cycle_bound_s(fleet)) / UNIT) - fleet.tasks)
        if objective == "makespan"
        else 0
    )
    full = time_limit_s >= FULL_FROM_S
    if best is not None and objective == "makespan" and full:
        floor = round(cover_bound_s(fleet, best.makespan_s, floor * UNIT) / UNIT)
    first = round(LNS_PER_S * time_limit_s)
    lns = round(LNS_FULL_PER_S * time_limit_s) if full else first
    work = min(LNS_WORK, LNS_WORK_PER_S * time_limit_s)
    budget = LNS_BUDGET_PER_S * time_limit_s
    loads_only = work_of(time_limit_s) < LOAD_ONLY * len(fleet.options)
    if best is not None and objective == "makespan" and loads_only:
        # the whole model's work would only load it and return its start: straight to the
        # neighbourhoods (the bound: the lower bound's)
        got = replace(best, bound_s=min(floor * UNIT, best.value_s))
        return neighbourhoods(fleet, got, h, first, lns, budget, work, SPREAD if full else 0)
    model = cp_model.CpModel()
    v = build(model, fleet, h)
    if best is not None:
        hint_times(model, fleet, v, best.order, h)
    weight = objective_of(model, fleet, v, h, objective)
    model.add(v.makespan >= floor)
    solver = make_solver(time_limit_s)
    code = solver.solve(model)
    bound = max(floor, int(solver.best_objective_bound) // weight) * UNIT
    if code in (cp_model.OPTIMAL, cp_model.FEASIBLE):
        status = SolveStatus.OPTIMAL if code == cp_model.OPTIMAL else SolveStatus.FEASIBLE
        got = read(fleet, v, solver, status, bound, objective)
    elif best is not None:
        got = replace(best, bound_s=min(bound, best.value_s))
    else:
        status = SolveStatus.INFEASIBLE if code == cp_model.INFEASIBLE else SolveStatus.UNKNOWN
        return Solution(status, {}, 0.0, 0.0, 0.0)
    if got.status is SolveStatus.FEASIBLE and objective == "makespan":
        got = neighbourhoods(fleet, got, h, first, lns, budget, work, SPREAD if full else 0)
    return got
