"""The CP-SAT solver's settings: deterministic (one worker, a fixed seed, a work limit)."""

from __future__ import annotations

from ortools.sat.python import cp_model

WORKERS = 1  # one search: deterministic under a work limit (two race: not)


SEED = 0


SEARCH_SHARE = 0.6  # of the time limit, the solver's (the rest: the local search's count)


WORK_PER_S = 0.03  # the whole model's deterministic work limit per second of its share: on
# fleets of 8-10 it rarely improves on its start, so the neighbourhoods get the time


BACKSTOP = 3.0  # the solver's wall-clock limit, in time limits (a backstop only)


LOAD_ONLY = 0.001  # per option of the model: a work limit under this only loads the whole model
# and returns its start (every floor of bench fleet, 96-160 options: 0.045 in 2.5 s gave the same
# plans as no whole-model solve at all, in 0.3-0.6 s less; a replan's 0.0054 likewise)


def work_of(time_limit_s: float) -> float:
    """The whole model's deterministic work limit for a time limit [s]."""
    return WORK_PER_S * SEARCH_SHARE * time_limit_s


def make_solver(time_limit_s: float) -> cp_model.CpSolver:
    """The solver for a time limit [s]: its work limit is deterministic (:data:`WORK_PER_S`);
    one search worker with a fixed seed (two race: the plan would depend on the machine's
    load); no presolve and no linear relaxation (its probing and the circuits' LP cost it a
    second on fleets of ten before the first neighbourhood search). No gap limit: the objective
    is one weighted sum (the makespan, then the robots left idle, the ends, the durations), so a
    relative gap is a gap on the makespan alone and leaves the rest as the search found it (with
    2%, two of the 43 problems of `bench makespan` planned a needless park at the end, 91.9 s
    against 91.6 s without it; none without the gap, their plans' time the same)."""
    s = cp_model.CpSolver()
    s.parameters.max_deterministic_time = work_of(time_limit_s)
    s.parameters.max_time_in_seconds = BACKSTOP * time_limit_s
    s.parameters.num_workers = WORKERS
    s.parameters.cp_model_presolve = False
    s.parameters.linearization_level = 0
    s.parameters.relative_gap_limit = 0.0  # see the docstring
    s.parameters.random_seed = SEED
    return s
