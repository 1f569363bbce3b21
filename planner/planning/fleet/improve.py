"""Local search on the list schedule: a better start for the CP-SAT model.

A list schedule is the options in the order they are placed, each at its earliest departure
with its stations free (:func:`planner.planning.fleet.greedy.in_sequence`). From the list
schedule's own sequence, one transport of the robot that finishes last is given to another
robot (at its place in the sequence or earlier) or placed earlier; each candidate is timed and
the first that is better is taken (it ends sooner; or as soon, with the next robot sooner; or
with less driving), until none is or :data:`EVALS` schedules were timed. A count, not a clock:
the same start on a busy machine as on an idle one. The solver's start is the best of that from
several starts (:func:`improve_all`), up to a count of schedules timed (never a clock).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping, Sequence

from planner.planning.fleet.greedy import in_sequence
from planner.planning.fleet.problem import Fleet, Visit

EVALS = 1500  # list schedules timed at most, from one start
TOTAL = 3000  # list schedules timed at most, over every start of :func:`improve_all`


def improve_all(
    fleet: Fleet, seqs: Sequence[Sequence[int]], total: int = TOTAL
) -> dict[str, list[Visit]] | None:
    """The best schedule of the local search from each sequence of ``seqs`` in turn (up to
    :data:`EVALS` schedules each, ``total`` in all: counted, never timed, so that a plan is
    the same on a busy machine): the search ends at a local optimum, and other starts reach
    others, often better (None when no sequence fits)."""
    best: dict[str, list[Visit]] | None = None
    left = total
    for seq in seqs:
        got, used = _improve(fleet, seq, min(EVALS, left))
        left -= used
        if got is not None and (best is None or _score(fleet, got) < _score(fleet, best)):
            best = got
        if left <= 0:
            break
    return best


def improve(fleet: Fleet, seq: Sequence[int]) -> dict[str, list[Visit]] | None:
    """The best schedule found from the sequence ``seq`` (see the module docstring); None
    when ``seq`` does not fit."""
    return _improve(fleet, seq, EVALS)[0]


def _improve(
    fleet: Fleet, seq: Sequence[int], limit: int
) -> tuple[dict[str, list[Visit]] | None, int]:
    """:func:`improve` with at most ``limit`` schedules timed; and how many were."""
    best = in_sequence(fleet, seq)
    if best is None:
        return None, 1
    score, cur = _score(fleet, best), list(seq)
    option = {(o.task, o.robot): k for k, o in reversed(list(enumerate(fleet.options)))}
    evals = 1
    while evals < limit:
        for cand in _moves(fleet, cur, _last(fleet, best), option):
            evals += 1
            got = in_sequence(fleet, cand)
            if got is not None and (s := _score(fleet, got)) < score:
                best, score, cur = got, s, cand
                break
            if evals >= limit:
                return best, evals
        else:
            return best, evals
    return best, evals


def _moves(
    fleet: Fleet, seq: list[int], last: str, option: Mapping[tuple[int, str], int]
) -> Iterator[list[int]]:
    for a, k in enumerate(seq):
        o = fleet.options[k]
        if o.robot != last:
            continue
        rest = seq[:a] + seq[a + 1 :]
        for r in fleet.robots:
            j = option.get((o.task, r))
            if r == last or j is None:
                continue
            for p in range(a, -1, -1):
                yield [*rest[:p], j, *rest[p:]]
        for p in range(a - 1, -1, -1):
            yield [*rest[:p], k, *rest[p:]]


def _busy(fleet: Fleet, v: Visit) -> float:
    o = fleet.options[v.option]
    return o.body_s + v.wait_s + (fleet.park_s.get(o.robot, 0.0) if v.park else 0.0)


def _last(fleet: Fleet, order: Mapping[str, Sequence[Visit]]) -> str:
    ends = {r: max((v.start_s + _busy(fleet, v) for v in vs), default=0.0) for r, vs in order.items()}  # fmt: skip
    return max(sorted(ends), key=lambda r: ends[r])


def _score(fleet: Fleet, order: Mapping[str, Sequence[Visit]]) -> tuple[float, ...]:
    """The robots' end times [s], latest first, then the sum of durations, rounded to the
    model's resolution: a move that ends a robot tied for last sooner is progress."""
    ends = [max((v.start_s + _busy(fleet, v) for v in vs), default=0.0) for vs in order.values()]
    ends += [0.0] * (len(fleet.robots) - len(ends))
    taken = [v for vs in order.values() for v in vs]
    total = sum(_busy(fleet, v) + v.start_s - v.depart_s for v in taken)
    return (*(round(e, 1) for e in sorted(ends, reverse=True)), round(total, 1))
