"""Large neighbourhood search on a fleet model's solution: robots, or transports, solved again
together.

Two kinds of neighbourhood (:class:`Hood`): a **robots'** frees a few robots with all their
options (the others keep their transports, in their order, their times free); a **transports'**
frees the transports of the robot that finishes last and :data:`MOVED` others drawn at random,
which any robot may then take, each robot keeping the rest of its transports in their order with
room between them (the robots' ones cannot move a transport past the robots they free: on bench
fleet's floors the misses of 1.25x the bound were reallocations over four to six robots, which
the transports' ones find).

The search runs in **arms** (:data:`ARMS`), in lockstep rounds: each round each arm solves one
neighbourhood of its own solution (the arms in threads, one per core), and the search's best is
the better of the arms'. An arm's neighbourhood models minimise the makespan alone, or the
makespan then the sum of the transports' ends (``"ends"``); every arm accepts a neighbourhood's
solution by the fleet model's own order (the makespan, the robots left idle, the ends, the
durations: :func:`_rank`). The whole model's weighted objective (weights of about 1e13,
:func:`~planner.planning.fleet.formulation.objective_of`) in the neighbourhoods reached 13/20 of
bench fleet's floors within 1.25x the bound: with such weights CP-SAT proves little within a
neighbourhood's work; the makespan alone 17/20 in 0.82x the time (side by side). Two arms (the
makespan alone; then the ends) reached 18/20, each arm plans the other misses, but in 1.4x the
time: this machine's two cores run two solves at 1.35x the speed of one (each solve's CPU time
1.2 -> 1.8 s beside the other), so one arm is the default; ``aims`` chooses others.

One arm keeps the other core busy by **solving ahead** (:data:`AHEAD`, :class:`_Run`): while
the solver works on the neighbourhood the arm drew, the other core solves the one the arm would
draw next should this one gain nothing (drawn on a copy of the arm), and the arm takes that
result when it does draw it on that solution with that work limit; any other is stopped. Each
model is built in the calling thread and solved in the pool (the solver releases the
interpreter; two builds at once in the pool took turns on it). The same model, hint and work
limit give the same result, so the search and its plan are those of one neighbourhood at a
time: side by side on the dumped fleets of bench fleet's sizes, seeds 0-9 (40 floors, 2.5 s),
the same 40 plans in 0.84x the wall time (1.25x the CPU time: the neighbourhoods that gained
throw away the one solved after them, a quarter of them).

An arm's course: first (``first`` rounds) the robot that finishes
last and :data:`LNS_FREE` others drawn by the arm's seed. Once :data:`SHARED_AFTER`
neighbourhoods in a row gained nothing, and once per solution, the robots that share a station
with the last one (:func:`shared_stations`: one robot per station makes them wait for each
other). Then, on a plan's longer limit, a
descent that starts small: the last robot with one other (each other robot once, in a seeded
order; a pair's model is small and often solved to optimality, so a pair tried is not tried again
while neither robot's transports change), once no pair gains with 2, then 3 others
(:data:`LARGEST`), each size :data:`TRIES` times without a gain; any gain goes back to pairs.
After :data:`ROBOTS_FLAT` robots' neighbourhoods in a row without a gain, or once the descent's
largest size failed :data:`STALL` times, an arm draws transports' neighbourhoods while its
makespan is more than :data:`MOVE_GAP` above the bound, until :data:`MOVE_STALL` of them in a
row gain nothing; then back to robots'. A transports' neighbourhood solved within half its work
(:data:`SOLVED`) without a gain makes the next one free one transport more, up to
:data:`MOVED_MOST`. An arm stops when both its descent and its transports' neighbourhoods have
stalled, or its work budget is spent. Side by side with the robots' alone (bench fleet's 20
floors' dumped fleets, 2.5 s): within 1.25x the bound 17/20 -> 20/20, mean 1.204 -> 1.187x, in
1.15x the time; twelve floors of seeds 5-7 no bench row has: 9/12 -> 10/12 (1.199 -> 1.190x) in
1.31x. The neighbourhoods' solver does not probe (most of a small model's work, see
:func:`_run`); without probing the neighbourhoods that the descent and the transports' ones
draw are solved to optimality more often, and a floor stalls where the probing solver's
unfinished solves had wandered on (8 / 16 seed 4: 1.28x against 1.19x), which the growing
transports' neighbourhoods reach again: side by side with the probing solver and fixed
neighbourhoods of 3, the 20 floors 20/20 -> 20/20, mean 1.187 -> 1.182x, in 0.86x the time, the
12 others 10/12 -> 11/12 (1.190 -> 1.188x) in 0.77x. The search ends when the best makespan is
the bound's, when :data:`FLAT` rounds in a row did not shorten it (:data:`FLAT_NEAR` once it is
within :data:`NEAR` of the bound), or when every arm stopped:
counts and work limits, never a clock, so the plan is the same on a loaded machine (each arm's
course depends on its own solutions only). A neighbourhood an arm draws again on the same
solution is not solved again (the same model, hint and work limit: the same result, rejected),
its work counted as the first time's.
"""

from __future__ import annotations

import random
import threading
from collections.abc import Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, field, replace
from typing import Literal

from ortools.sat.python import cp_model

from domain.predicates import OFF_STATION
from planner.planning.fleet.formulation import Vars, build, keep_order, keep_sequence, units
from planner.planning.fleet.problem import Fleet, Solution, SolveStatus
from planner.planning.fleet.reading import busy_s, hint_times, read
from planner.planning.fleet.solver import BACKSTOP, SEED, make_solver

Aim = Literal["makespan", "ends", "spread"]


ARMS: tuple[Aim, ...] = ("makespan",)  # what each arm's neighbourhoods minimise (one arm)


LNS_FREE = 2  # others freed with the last robot in the first phase (3: worse within the work)


LNS_WORK = 0.02  # the solver's deterministic work limit per neighbourhood of three robots (about
# 0.1 s here); a pair's is half (GROW)


GROW = 2.0  # the work limit's factor per robot freed


LARGEST = 3  # others freed with the last robot in the descent, at most


TRIES = 6  # neighbourhoods of a size between pairs and the largest without a gain: the next size


STALL = 10  # neighbourhoods of the largest size in a row without a gain: the arm stops


MOVED = 3  # transports of other robots freed with the last robot's in a transports' neighbourhood
# (2: 17/20 of bench fleet's floors within 1.25x the bound, against 20/20)


MOVE_WORK = 2.0  # a transports' neighbourhood's work limit, in neighbourhoods of three robots'


MOVED_MOST = 8  # others' transports a transports' neighbourhood frees at most: one that gained
# nothing within SOLVED of its work limit (solved to optimality: nothing better among those
# transports) makes the arm's next one free one more; a gain: MOVED again


AHEAD = True  # one arm solves its next neighbourhood ahead on the other core (see _Run)


SOLVED = 0.5  # of a neighbourhood's work limit


ROBOTS_FLAT = 6  # an arm's neighbourhoods in a row without a gain: it goes on to transports'


MOVE_STALL = 5  # transports' neighbourhoods in a row without a gain: the arm goes back to
# robots' (or stops, once its descent has stalled)


MOVE_GAP = 0.2  # an arm draws transports' neighbourhoods only while its makespan is more than
# this share above the bound (a plan within 1.25x of it is near enough for their cost: on bench
# fleet's 20 floors each takes 150-300 ms, a robots' one 40-150 ms)


SPREAD = 2  # neighbourhoods at most that give idle robots work within the makespan, at the end


BUSY_SHARE = 0.8  # of the robots that could work (one per transport): fewer at work after those,
# and one wide neighbourhood tries again (:func:`_spread_wide`)


WIDE_WORK = 16.0  # its work limit, in neighbourhoods of three robots' (0.32 at a plan's limit;
# half that found eight at work on 10 robots / 12 goals seed 5 in one model of it, not in another)


SHARED_AFTER = 3  # an arm's neighbourhoods in a row without a gain: it draws, once per solution,
# the robots' neighbourhoods of the robots that share a station with the last one (side by side on
# bench fleet's 20 floors' dumped fleets: 20/20 within 1.25x the bound, mean 1.182x, as before,
# in 0.93x the time; the 12 floors of seeds 5-7: 11/12 -> 12/12, mean 1.188 -> 1.168x, in 1.04x;
# after 2: 18/20; after 4: 19/20)


SHARED_MOST = 5  # robots at most in a neighbourhood of a station's robots


FLAT = 12  # rounds in a row that did not shorten the best makespan: the search ends. On bench
# fleet's 20 floors (dumped fleets, 2.5 s limit, the one arm): FLAT 16 / STALL 15 and FLAT 12 /
# STALL 10 both 17/20 within 1.25x the bound, mean 1.204x, the longest floor 4.4 s and 3.2 s


FLAT_NEAR = 6  # ... and once the makespan is within NEAR of the bound, this many: there (no
# transports' neighbourhoods, MOVE_GAP) the later gains on bench fleet's floors came within six
# rounds of the one before. Side by side (model.solve 2.5 s, the dumped fleets of bench
# fleet's 20 floors and of 12 floors of seeds 5-7): the same makespan on all 32, in 0.96x and 0.94x
# the time (after 3 rounds: 0.87x and 0.81x, mean 1.182 -> 1.185x and 1.168 -> 1.177x)


NEAR = 0.2  # a makespan at most (1 + NEAR) times the bound ends the search after FLAT_NEAR rounds


@dataclass
class _Arm:
    aim: Aim
    sol: Solution
    rng: random.Random
    size: int = 1
    fails: int = 0
    spent: float = 0.0
    drawn: int = 0
    stopped: bool = False
    moving: bool = False  # drawing transports' neighbourhoods
    robots_stalled: bool = False
    flat: int = 0  # neighbourhoods since its last gain
    moves: int = 0  # transports' neighbourhoods in a row without a gain
    moved: int = MOVED  # others' transports its next transports' neighbourhood frees
    tried: set[tuple[str, str]] = field(default_factory=set)
    seen: dict[Hood, float] = field(default_factory=dict)  # solved on this solution
    shared: list[frozenset[str]] | None = None  # stations' neighbourhoods left, this solution


@dataclass(frozen=True)
class Hood:
    """What a neighbourhood solves again: the robots ``robots`` with all their options, and
    the transports ``tasks``, which any robot may take; the other robots keep the rest of their
    transports, in their order (with room between them for transports of ``tasks``)."""

    robots: frozenset[str]
    tasks: frozenset[int] = frozenset()


def neighbourhoods(
    fleet: Fleet,
    sol: Solution,
    h: int,
    first: int,
    rounds: int,
    budget: float,
    work: float = LNS_WORK,
    spread: int = SPREAD,
    aims: Sequence[Aim] | None = None,
) -> Solution:
    """Large neighbourhood search (see the module docstring): ``first`` rounds of the first
    phase, then the descent, ``rounds`` rounds in all at most; each neighbourhood solves the
    robots freed again together, on a model of only their transports' options and the others'
    own (the other robots keep their transports and their order, their times free), and an arm
    keeps a better solution. ``work``: a neighbourhood of three robots' work limit
    (:data:`LNS_WORK` unless told), :data:`GROW` times less or more per robot; ``budget``: each
    arm's work in all (a neighbourhood counts at least a pair's limit); then up to ``spread``
    neighbourhoods give robots left idle work within the makespan (:func:`_spread`). ``aims``:
    the arms (:data:`ARMS` unless told)."""
    arms = [_Arm(aim, sol, random.Random(SEED + i)) for i, aim in enumerate(aims or ARMS)]
    best, flat = sol, 0
    ahead: _Run | None = None  # one arm: its next neighbourhood, solved ahead (see _Run)
    with ThreadPoolExecutor(max(2, len(arms))) as pool:
        for _ in range(rounds):
            near = best.makespan_s <= (1 + NEAR) * best.bound_s
            if flat >= (FLAT_NEAR if near else FLAT) or best.makespan_s <= best.bound_s + 1e-6:
                break
            live = [a for a in arms if not a.stopped]
            if not live:
                break
            drawn = [(a, _draw(fleet, a, first, work)) for a in live]
            if len(arms) == 1:  # the other core solves the arm's next neighbourhood ahead
                ((arm, d),) = drawn
                runs = [_current(pool, fleet, arm, d, h, ahead)]
                ahead = _ahead(pool, fleet, arm, d, h, first, budget, work)
            else:  # the arms' neighbourhoods at once
                runs = [_current(pool, fleet, a, d, h, None) for a, d in drawn]
            solved = [r.result() for r in runs]
            for (arm, (hood, _)), (got, used) in zip(drawn, solved, strict=True):
                _take(fleet, arm, hood, got, used, first, budget, work)
            now = min((a.sol for a in arms), key=lambda s: _rank(fleet, s))
            flat = 0 if units(now.makespan_s) < units(best.makespan_s) else flat + 1
            if _rank(fleet, now) < _rank(fleet, best):
                best = now
        if ahead is not None:
            ahead.cancel()
        return _spread(fleet, best, h, work, pool, spread)


def _spread(
    fleet: Fleet, sol: Solution, h: int, work: float, pool: ThreadPoolExecutor, most: int
) -> Solution:
    """``sol`` with robots it leaves idle given transports of the robots that do several, where
    that keeps its makespan (``most`` neighbourhoods at most, two a round): the makespan alone
    does not ask for them (a floor of ten robots and ten goals, logistics seed 12: six at work
    and 115.3 s without this step, eight and 114.8 s with it). Each neighbourhood frees two idle robots and the two with the most
    transports (the two lists in turn), its makespan at most ``sol``'s, and minimises the robots
    left idle, then the ends; then, with ``most``, :func:`_spread_wide`."""
    cap = units(sol.makespan_s)
    for _ in range(0, most, 2):  # two at a time, from the better of the last two
        idle, many = _idle_and_busy(fleet, sol)
        if not idle or not many:
            break
        frees = sorted(
            {frozenset({*idle[:2], *many[:2]}), frozenset({*_next2(idle), *_next2(many)})},
            key=sorted,
        )
        before = sol
        models = [_model(fleet, before, set(f), h, work, "spread", cap=cap) for f in frees]
        solved = pool.map(_run, models)
        for got, _ in solved:
            if got is not None and _rank(fleet, got) < _rank(fleet, sol):
                sol = replace(got, status=sol.status, bound_s=sol.bound_s)
        if sol is before:
            break
    return _spread_wide(fleet, sol, h, work) if most else sol


def _spread_wide(fleet: Fleet, sol: Solution, h: int, work: float) -> Solution:
    """``sol``, or, while fewer than :data:`BUSY_SHARE` of the robots that could work (one per
    transport) do, the solution of a transports' neighbourhood of every transport of the robots
    that do several, which the idle robots (or any other) may take, its makespan at most
    ``sol``'s, work :data:`WIDE_WORK` times ``work``: the robots' neighbourhoods free two of those
    robots, whose transports an idle robot cannot take within the makespan while the others keep
    theirs (bench fleet's 10 robots / 12 goals seed 5: seven at work at 120.3 s, three Little
    Helpers idle and five PR2s with two transports each; this neighbourhood: eight at 119.8 s,
    planning 1.5 s longer). Only then: on bench fleet's floors it would cost their planning time
    where most robots already work."""
    idle, many = _idle_and_busy(fleet, sol)
    could = min(len(fleet.robots), fleet.tasks)
    if not idle or not many or len(fleet.robots) - len(idle) >= BUSY_SHARE * could:
        return sol
    tasks = frozenset(fleet.options[x.option].task for r in many for x in sol.order[r])
    got, _ = _run(
        _model(fleet, sol, set(idle), h, work * WIDE_WORK, "spread", units(sol.makespan_s), tasks)
    )
    if got is not None and _rank(fleet, got) < _rank(fleet, sol):
        return replace(got, status=sol.status, bound_s=sol.bound_s)
    return sol


def _idle_and_busy(fleet: Fleet, sol: Solution) -> tuple[list[str], list[str]]:
    """The robots ``sol`` leaves idle, and those that do several transports, the most first."""
    idle = [r for r in fleet.robots if not sol.order.get(r)]
    many = [r for r in fleet.robots if len(sol.order.get(r, ())) > 1]
    many.sort(key=lambda r: -len(sol.order[r]))
    return idle, many


def _next2(xs: list[str]) -> list[str]:
    """The third and fourth of ``xs``, or its first two when it has no third."""
    return xs[2:4] if len(xs) > 2 else xs[:2]


def _draw(fleet: Fleet, arm: _Arm, first: int, work: float) -> tuple[Hood, float]:
    """The neighbourhood the arm solves next and its work limit."""
    last = _last(fleet, arm.sol)
    others = [r for r in fleet.robots if r != last]
    left = [r for r in others if (last, r) not in arm.tried]
    arm.drawn += 1
    if not others:
        return Hood(frozenset({last})), 0.0
    if arm.moving and arm.sol.makespan_s - arm.sol.bound_s <= MOVE_GAP * arm.sol.makespan_s:
        if arm.robots_stalled:
            arm.stopped = True
            return Hood(frozenset({last})), 0.0
        arm.moving = False
    if arm.moving:
        mine = {fleet.options[x.option].task for x in arm.sol.order.get(last, ())}
        rest = [t for t in range(fleet.tasks) if t not in mine]
        moved = arm.rng.sample(rest, min(arm.moved, len(rest)))
        return Hood(frozenset(), frozenset({*mine, *moved})), work * MOVE_WORK
    if arm.flat >= SHARED_AFTER:
        if arm.shared is None:
            arm.shared = shared_stations(fleet, arm.sol, last)
        if arm.shared:
            return _robots(arm.shared.pop(0), work)
    if arm.drawn <= first:
        pick = arm.rng.sample(others, min(LNS_FREE, len(others)))
        return Hood(frozenset({last, *pick})), work
    if arm.size == 1 and left:
        pick = [arm.rng.choice(left)]
        arm.tried.add((last, pick[0]))
    else:
        arm.size = max(arm.size, 2)
        pick = arm.rng.sample(others, min(arm.size, len(others)))
    return _robots(frozenset({last, *pick}), work)


def _robots(free: frozenset[str], work: float) -> tuple[Hood, float]:
    """The robots' neighbourhood of ``free`` and its work limit: ``work`` for the last robot and
    :data:`LNS_FREE` others, :data:`GROW` times less or more per robot."""
    return Hood(free), work * GROW ** (len(free) - 1 - LNS_FREE)


class _Stop:
    """Stops a neighbourhood's solve from another thread (one solved ahead, not wanted)."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._solver: cp_model.CpSolver | None = None
        self._stopped = False

    def attach(self, solver: cp_model.CpSolver) -> bool:
        """Whether the solve may run (False: stopped before it began)."""
        with self._lock:
            self._solver = solver
            return not self._stopped

    def stop(self) -> None:
        with self._lock:
            self._stopped = True
            if self._solver is not None:
                self._solver.stop_search()


@dataclass
class _Run:
    """A neighbourhood's solve in the pool: with one arm, the one the arm would draw next
    should the one it solves now gain nothing (drawn on a copy of the arm), solved on the
    other core meanwhile, and taken when the arm draws it on that solution with that work
    limit, so the search and its plan are those of solving one at a time (the same model,
    hint and work limit: the same result); stopped when the arm draws another."""

    sol: Solution
    hood: Hood
    limit: float
    future: Future[tuple[Solution | None, float]]
    stopper: _Stop

    def fits(self, sol: Solution, drawn: tuple[Hood, float]) -> bool:
        return sol is self.sol and drawn == (self.hood, self.limit)

    def result(self) -> tuple[Solution | None, float]:
        return self.future.result()

    def cancel(self) -> None:
        self.stopper.stop()
        self.future.cancel()


class _Done:
    """A neighbourhood's result known without a solve (see :func:`_trivial`)."""

    def __init__(self, got: tuple[Solution | None, float]) -> None:
        self._got = got

    def result(self) -> tuple[Solution | None, float]:
        return self._got


def _trivial(arm: _Arm, hood: Hood) -> tuple[Solution | None, float] | None:
    """A neighbourhood's result without a solve: one robot (nothing to exchange), or one
    solved on this solution before (the same model, hint and limit: the same result)."""
    if len(hood.robots) < 2 and not hood.tasks:
        return None, 0.0
    if hood in arm.seen:
        return None, arm.seen[hood]
    return None


def _start(
    pool: ThreadPoolExecutor, fleet: Fleet, arm: _Arm, drawn: tuple[Hood, float], h: int
) -> _Run:
    """The drawn neighbourhood's model, built here (the interpreter's: two builds at once
    take turns) and solved in the pool (the solver releases the interpreter)."""
    hood, limit = drawn
    stopper = _Stop()
    model = _model(fleet, arm.sol, set(hood.robots), h, limit, arm.aim, tasks=hood.tasks)
    return _Run(arm.sol, hood, limit, pool.submit(_run, model, stopper), stopper)


def _current(
    pool: ThreadPoolExecutor,
    fleet: Fleet,
    arm: _Arm,
    drawn: tuple[Hood, float],
    h: int,
    ahead: _Run | None,
) -> _Run | _Done:
    """The arm's drawn neighbourhood's result to come: the one solved ahead if it is that one
    (any other is stopped), else its solve started."""
    known = _trivial(arm, drawn[0])
    if ahead is not None and known is None and ahead.fits(arm.sol, drawn):
        return ahead
    if ahead is not None:
        ahead.cancel()
    return _Done(known) if known is not None else _start(pool, fleet, arm, drawn, h)


def _ahead(
    pool: ThreadPoolExecutor,
    fleet: Fleet,
    arm: _Arm,
    drawn: tuple[Hood, float],
    h: int,
    first: int,
    budget: float,
    work: float,
) -> _Run | None:
    """The solve of the arm's next neighbourhood should ``drawn`` gain nothing with all its
    work limit (see :class:`_Run`), or None when there would be none to solve."""
    if not AHEAD or arm.stopped or _trivial(arm, drawn[0]) is not None:
        return None
    rng = random.Random()
    rng.setstate(arm.rng.getstate())
    twin = replace(
        arm,
        rng=rng,
        tried=set(arm.tried),
        seen=dict(arm.seen),
        shared=None if arm.shared is None else list(arm.shared),
    )
    _take(fleet, twin, drawn[0], None, drawn[1], first, budget, work)
    if twin.stopped:
        return None
    nxt = _draw(fleet, twin, first, work)
    if twin.stopped or _trivial(twin, nxt[0]) is not None:
        return None
    return _start(pool, fleet, twin, nxt, h)


def _take(
    fleet: Fleet,
    arm: _Arm,
    hood: Hood,
    got: Solution | None,
    used: float,
    first: int,
    budget: float,
    work: float,
) -> None:
    """The arm after its neighbourhood ``hood`` gave ``got`` for ``used`` work."""
    arm.seen.setdefault(hood, used)
    arm.spent += max(used, work / GROW)  # at least a pair's: its model's build
    gained = got is not None and _rank(fleet, got) < _rank(fleet, arm.sol)
    if len(hood.robots) < 2 and not hood.tasks:
        arm.stopped = True
    elif gained and got is not None:
        # pairs to try again: those of robots whose transports changed (any, after a move)
        arm.tried = set() if hood.tasks else {p for p in arm.tried if not set(p) & hood.robots}
        arm.sol = replace(got, status=arm.sol.status, bound_s=arm.sol.bound_s)
        arm.seen.clear()
        arm.size, arm.fails, arm.moves, arm.flat = 1, 0, 0, 0
        arm.moved, arm.shared = MOVED, None
    elif hood.tasks:
        arm.moves += 1
        if used < SOLVED * work * MOVE_WORK:  # solved: the next one frees one more
            arm.moved = min(arm.moved + 1, MOVED_MOST)
        if arm.moves >= MOVE_STALL:
            arm.stopped = arm.robots_stalled
            arm.moving, arm.moves, arm.flat = False, 0, 0
    elif arm.drawn > first and arm.size > 1:
        arm.fails += 1
        if arm.size >= min(LARGEST, len(fleet.robots) - 1):
            if arm.fails >= STALL:
                arm.robots_stalled = arm.moving = True
        elif arm.fails >= TRIES:
            arm.size, arm.fails = arm.size + 1, 0
    if not gained:
        arm.flat += 1
        arm.moving = arm.moving or arm.flat >= ROBOTS_FLAT
    if arm.spent >= budget:
        arm.stopped = True


def shared_stations(fleet: Fleet, sol: Solution, last: str) -> list[frozenset[str]]:
    """Per station that a transport of ``last`` picks from or places at, ``last`` and the other
    robots whose transports in ``sol`` use that station too (2 to :data:`SHARED_MOST` robots;
    each set once), those of the most robots first: one robot per station makes them wait for
    each other, and a neighbourhood of the last robot and two others drawn at random seldom holds
    them all (bench fleet's 10 robots / 12 goals seed 3: six transports at one station, 162.7 s
    after the first phase; the four robots at that station solved again, 154.6 s)."""
    users: dict[str, set[str]] = {}
    for r, xs in sol.order.items():
        for x in xs:
            o = fleet.options[x.option]
            for st in (o.src, o.dst):
                users.setdefault(st, set()).add(r)
    mine = [fleet.options[x.option] for x in sol.order.get(last, ())]
    stations = {st for o in mine for st in (o.src, o.dst) if st != OFF_STATION}
    hoods = {frozenset(users[st] | {last}) for st in stations}
    return sorted(
        (f for f in hoods if 2 <= len(f) <= SHARED_MOST), key=lambda f: (-len(f), sorted(f))
    )


def _last(fleet: Fleet, sol: Solution) -> str:
    ends = {r: max((x.start_s + busy_s(fleet, x) for x in xs), default=0.0) for r, xs in sol.order.items()}  # fmt: skip
    return max(sorted(ends), key=lambda r: ends[r])


def _rank(fleet: Fleet, sol: Solution) -> tuple[float, int, float, float]:
    """The makespan, the robots left idle, the sum of the transports' ends, the sum of
    durations (model units): the model's objective, in its order."""
    ends = sum(x.start_s + fleet.options[x.option].body_s + x.wait_s for xs in sol.order.values() for x in xs)  # fmt: skip
    idle = sum(not sol.order.get(r) for r in fleet.robots)
    return (units(sol.makespan_s), idle, units(ends), units(sol.sum_s))


@dataclass
class _Model:
    """A neighbourhood's CP-SAT model (:func:`_model`), to solve (:func:`_run`)."""

    model: cp_model.CpModel
    sub: Fleet
    v: Vars
    keep: list[int]  # the sub-fleet's options' indices in the fleet's
    work: float


def _model(
    fleet: Fleet,
    sol: Solution,
    free: set[str],
    h: int,
    work: float,
    aim: Aim = "makespan",
    cap: int | None = None,
    tasks: frozenset[int] = frozenset(),
) -> _Model:
    """The model of ``sol`` with the robots ``free`` and the transports ``tasks`` solved again
    (see :class:`Hood`), minimising ``aim`` (``"spread"``: the robots left idle, then the ends;
    the makespan at most ``cap`` units), ``sol`` its hint."""
    kept = {
        x.option
        for r, xs in sol.order.items()
        if r not in free
        for x in xs
        if fleet.options[x.option].task not in tasks
    }
    done = {fleet.options[k].task for k in kept}
    keep = [
        k
        for k, o in enumerate(fleet.options)
        if k in kept or o.task in tasks or (o.robot in free and o.task not in done)
    ]
    new = {k: a for a, k in enumerate(keep)}
    sub = replace(fleet, options=tuple(fleet.options[k] for k in keep))
    order = {r: [replace(x, option=new[x.option]) for x in xs] for r, xs in sol.order.items()}
    model = cp_model.CpModel()
    v = build(model, sub, h)
    hint_times(model, sub, v, order, h)
    ends = cp_model.LinearExpr.sum(v.end)
    weight = len(sub.options) * h + 1  # each end is at most h: the first term comes first
    if aim == "makespan":
        model.minimize(v.makespan)
    elif aim == "ends":
        model.minimize(weight * v.makespan + ends)
    else:
        idle = cp_model.LinearExpr.sum([arcs[(0, 0)] for arcs in v.arcs.values()])
        model.add(v.makespan <= (h if cap is None else cap))
        model.minimize(weight * idle + ends)
    for r in fleet.robots:
        if r not in free:
            mine = [x.option for x in order.get(r, ()) if sub.options[x.option].task not in tasks]
            (keep_sequence if tasks else keep_order)(model, sub, v, r, mine)
    return _Model(model, sub, v, keep, work)


def _run(m: _Model, stopper: _Stop | None = None) -> tuple[Solution | None, float]:
    """The best solution of a neighbourhood's model within its work limit (None: none) and
    the solver's deterministic work it took; ``stopper`` may stop it from another thread."""
    solver = make_solver(0.0)
    solver.parameters.max_deterministic_time = m.work
    # the wall clock a backstop only, as long for more work (the wide neighbourhood's 0.32 took
    # 1.5 s alone and over 3 s beside two physics runs, where a flat 3 s cut it: another plan)
    solver.parameters.max_time_in_seconds = BACKSTOP * max(1.0, m.work / LNS_WORK)
    # no probing: a neighbourhood's model is small and often solved to optimality, where the
    # probing at the root was most of the work (the same optima in 0.0003 of work, not 0.004)
    solver.parameters.cp_model_probing_level = 0
    if stopper is not None and not stopper.attach(solver):
        return None, 0.0
    code = solver.solve(m.model)
    used = solver.deterministic_time
    if code not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
        return None, used
    got = read(m.sub, m.v, solver, SolveStatus.FEASIBLE, 0.0, "makespan")
    back = {
        r: tuple(replace(x, option=m.keep[x.option]) for x in xs) for r, xs in got.order.items()
    }
    return replace(got, order=back), used
