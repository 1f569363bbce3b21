"""The CP-SAT fleet model on small problems: its makespan is the brute-force optimum, its bound
(and the load and station bounds it starts from) is below the optimum, a warm start never does
worse than its hint, one robot per station, a transport under way is its robot's first."""

from __future__ import annotations

import inspect
import itertools
from collections.abc import Callable
from dataclasses import replace
from typing import Any

import pytest

from domain.predicates import OFF_STATION
from planner.planning.fleet import bounds, cover, cycles, model, neighbourhoods
from planner.planning.fleet.formulation import horizon, rounded
from planner.planning.fleet.greedy import (
    first_sequence,
    first_solution,
    in_sequence,
    replay,
    sequences,
)
from planner.planning.fleet.improve import improve, improve_all
from planner.planning.fleet.problem import Fleet, Option, Solution, SolveStatus, Visit
from planner.planning.fleet.reading import from_visits
from planner.planning.schedule import stage_s

ROBOTS = ("a", "b")
STATIONS = ("s0", "s1", "s2", "s3", "s4", "s5")
SPEED = {"a": 1.0, "b": 1.5}  # [s] per unit of grid distance


def _travel() -> dict[tuple[str, str, str], float]:
    pos = {s: k for k, s in enumerate(STATIONS)} | {OFF_STATION: 0}
    return {
        (r, x, y): 0.0 if x == y else (2.0 + abs(pos[x] - pos[y])) * SPEED[r]
        for r in ROBOTS
        for x in (*STATIONS, OFF_STATION)
        for y in STATIONS
    }


def _fleet(
    pairs: list[tuple[str, str]], body: dict[str, float] | None = None, leave_s: float = 0.0
) -> Fleet:
    """Transports ``pairs``: 3 s at the source, the drive, the rest of ``body`` at the
    destination; robots clear of a station ``leave_s`` [s] into a drive out."""
    body = body or {"a": 10.0, "b": 7.0}
    travel = _travel()
    options = tuple(
        Option(
            t, r, src, dst, body[r] + travel[(r, src, dst)], 3.0 + travel[(r, src, dst)],
            drive_s=travel[(r, src, dst)],
        )
        for t, (src, dst) in enumerate(pairs)
        for r in ROBOTS
    )  # fmt: skip
    start = {r: OFF_STATION for r in ROBOTS}
    park = {"a": 2.0, "b": 2.0}
    return Fleet(
        len(pairs), ROBOTS, start, options, travel, (), park, dict.fromkeys(ROBOTS, leave_s)
    )


def _brute_force(fleet: Fleet) -> float:
    """Least makespan over every allocation and every order per robot, robots never meeting
    at a station (the problems below share none), no parks (they only add time then)."""
    best = float("inf")
    for who in itertools.product(ROBOTS, repeat=fleet.tasks):
        spans = []
        for r in ROBOTS:
            mine = [t for t in range(fleet.tasks) if who[t] == r]
            spans.append(min(_span(fleet, r, order) for order in itertools.permutations(mine)))
        best = min(best, max(spans))
    return best


def _span(fleet: Fleet, robot: str, order: tuple[int, ...]) -> float:
    here, t = fleet.start[robot], 0.0
    for task in order:
        o = next(o for o in fleet.options if o.task == task and o.robot == robot)
        t += fleet.travel[(robot, here, o.src)] + o.body_s
        here = o.dst
    return t


def test_makespan_is_the_brute_force_optimum_on_disjoint_stations() -> None:
    fleet = _fleet([("s0", "s1"), ("s2", "s3"), ("s4", "s5")])
    sol = model.solve(fleet, time_limit_s=10.0)
    assert sol.status is SolveStatus.OPTIMAL
    assert abs(sol.makespan_s - _brute_force(fleet)) <= 0.1 * 6  # rounding to UNIT per step
    assert sol.bound_s <= sol.makespan_s + 1e-9
    assert sol.gap <= 1e-9


def test_both_robots_work_when_it_pays() -> None:
    fleet = _fleet([("s0", "s1"), ("s2", "s3"), ("s4", "s5"), ("s1", "s4")])
    sol = model.solve(fleet, time_limit_s=10.0)
    assert all(sol.order[r] for r in ROBOTS)
    assert abs(sol.makespan_s - _brute_force_shared(fleet)) <= 0.1 * 8


def _brute_force_shared(fleet: Fleet) -> float:
    """A lower bound that ignores stations, and what the solver's plan must not beat."""
    return _brute_force(fleet)


def test_one_robot_per_station_at_a_time() -> None:
    fleet = _fleet([("s0", "s1"), ("s0", "s2")])  # both start at s0
    sol = model.solve(fleet, time_limit_s=10.0)
    windows = []  # at s0: from the approach window until clear (leave_s 0: the drive out)
    for r, visits in sol.order.items():
        for v in visits:
            o = fleet.options[v.option]
            window = stage_s(fleet.travel[(r, OFF_STATION, "s0")])
            windows.append((v.start_s - window, v.start_s + o.arrive_s - o.drive_s, r))
    (_a0, a1, ra), (b0, _b1, rb) = sorted(windows)
    if ra != rb:
        assert b0 >= a1 - 1e-6  # the second's approach once the first has driven out


def test_bound_is_below_the_makespan_of_a_short_search() -> None:
    fleet = _fleet([(f"s{k % 6}", f"s{(k + 2) % 6}") for k in range(5)])
    sol = model.solve(fleet, time_limit_s=0.5)
    assert sol.found
    assert 0.0 <= sol.bound_s <= sol.makespan_s + 1e-9


def test_warm_start_is_at_least_as_good_as_its_hint() -> None:
    fleet = _fleet([("s0", "s1"), ("s2", "s3"), ("s4", "s5"), ("s1", "s4")])
    lazy = {"a": [k for k, o in enumerate(fleet.options) if o.robot == "a"]}  # a does it all
    hinted = replay(fleet, lazy)
    assert hinted is not None
    hint_span = max(v.start_s + fleet.options[v.option].body_s for v in hinted["a"])
    sol = model.solve(fleet, time_limit_s=0.2, hint=lazy)
    assert sol.makespan_s <= hint_span + 1e-6


def test_the_list_schedule_gives_every_transport_a_robot() -> None:
    fleet = _fleet([(f"s{k % 6}", f"s{(k + 1) % 6}") for k in range(6)])
    order = first_solution(fleet)
    assert order is not None
    done = sorted(fleet.options[v.option].task for vs in order.values() for v in vs)
    assert done == list(range(6))


def test_the_lower_bound_is_below_the_brute_force_optimum() -> None:
    for pairs in (
        [("s0", "s1"), ("s2", "s3"), ("s4", "s5")],
        [("s0", "s1"), ("s2", "s3"), ("s4", "s5"), ("s1", "s4")],
        [("s0", "s1"), ("s2", "s3"), ("s4", "s5"), ("s1", "s2"), ("s3", "s0")],
    ):  # stations shared by one robot at most in the optimum: the brute force is exact
        fleet = _fleet(pairs)
        assert bounds.lower_bound_s(fleet) <= _brute_force(fleet) + 1e-9


def test_the_station_bound_counts_every_stay_at_a_busy_station() -> None:
    fleet = _fleet([("s0", "s1"), ("s0", "s2"), ("s0", "s3")])
    quickest_arrival = min(o.arrive_s for o in fleet.options)
    assert bounds.station_bound_s(fleet) >= 3 * quickest_arrival
    sol = model.solve(fleet, time_limit_s=10.0)
    assert sol.bound_s >= bounds.station_bound_s(fleet) - 0.1 * (fleet.tasks + 1)


def test_the_local_search_is_no_worse_than_its_start() -> None:
    fleet = _fleet([(f"s{k % 6}", f"s{(k + 3) % 6}") for k in range(6)])
    seq = first_sequence(fleet)
    assert seq is not None
    start, better = in_sequence(fleet, seq), improve(fleet, seq)
    assert start is not None and better is not None
    assert _end(fleet, better) <= _end(fleet, start) + 1e-9


def test_the_local_search_from_every_start_is_no_worse_than_from_the_first() -> None:
    fleet = _fleet([(f"s{k % 6}", f"s{(k + 3) % 6}") for k in range(7)])
    seqs = sequences(fleet)
    assert seqs and seqs[0] == first_sequence(fleet)
    assert len({tuple(q) for q in seqs}) == len(seqs)
    first, every = improve(fleet, seqs[0]), improve_all(fleet, seqs)
    assert first is not None and every is not None
    assert _end(fleet, every) <= _end(fleet, first) + 1e-9


def _end(fleet: Fleet, order: dict[str, list[Visit]]) -> float:
    return max(v.start_s + fleet.options[v.option].body_s for vs in order.values() for v in vs)


def test_a_transport_under_way_is_its_robots_first() -> None:
    base = _fleet([("s0", "s1"), ("s2", "s3"), ("s4", "s5")])
    # robot a holds task 2's object at s4: its only option for it, first, no approach
    options = tuple(
        replace(o, first=True) if (o.task, o.robot) == (2, "a") else o
        for o in base.options
        if o.task != 2 or o.robot == "a"
    )
    fleet = replace(base, options=options, start={"a": "s4", "b": OFF_STATION})
    sol = model.solve(fleet, time_limit_s=10.0)
    assert sol.found
    assert fleet.options[sol.order["a"][0].option].task == 2
    assert sol.order["a"][0].start_s == sol.order["a"][0].depart_s  # no drive before it


def test_a_sequence_that_puts_a_transport_under_way_second_does_not_fit() -> None:
    base = _fleet([("s0", "s1"), ("s2", "s3")])
    options = tuple(replace(o, first=(o.task, o.robot) == (1, "a")) for o in base.options)
    fleet = replace(base, options=options)
    a = {o.task: k for k, o in enumerate(options) if o.robot == "a"}
    assert in_sequence(fleet, [a[0], a[1]]) is None
    assert in_sequence(fleet, [a[1], a[0]]) is not None


def test_a_transport_into_a_station_a_robot_stands_at_waits_for_it_to_leave() -> None:
    """Robot a carries task 1's object to s3, where robot b stands until its next transport:
    the list schedule places a's transport after b's, which takes b away; a's approach window
    at s3 begins once b has driven out."""
    base = _fleet([("s3", "s0"), ("s2", "s3")])
    options = tuple(
        replace(o, first=True, src="s2") if (o.task, o.robot) == (1, "a") else o
        for o in base.options
        if o.task != 1 or o.robot == "a"
    )
    b_only = [o for o in options if o.task == 0 and o.robot == "b"]
    fleet = replace(
        base,
        options=(*b_only, *(o for o in options if o.task == 1)),
        start={"a": "s2", "b": "s3"},
        park_s={},
    )
    seq = first_sequence(fleet)
    assert seq is not None
    assert [fleet.options[k].task for k in seq] == [0, 1]
    sol = model.solve(fleet, time_limit_s=10.0)
    assert sol.found
    (b_visit,), (a_visit,) = sol.order["b"], sol.order["a"]
    b_out = fleet.options[b_visit.option]
    b_gone = b_visit.start_s + b_out.arrive_s - b_out.drive_s  # b drives out of s3
    a_in = fleet.options[a_visit.option]
    a_window = a_visit.start_s + a_in.arrive_s - stage_s(a_in.drive_s)  # a's approach to s3
    assert a_window >= b_gone - 1e-6


def test_a_robot_enters_a_station_once_the_one_before_it_is_clear_not_once_it_arrived() -> None:
    """Both transports start at s0: the second robot's approach window at s0 begins once the
    first is ``leave_s`` into its drive out; so it arrives before the first arrives at s5."""
    fleet = _fleet([("s0", "s5"), ("s0", "s4")], leave_s=2.0)
    sol = model.solve(fleet, time_limit_s=10.0)
    assert sol.status is SolveStatus.OPTIMAL
    (r1, v1), (r2, v2) = sorted(((r, vs[0]) for r, vs in sol.order.items()), key=lambda x: x[1].start_s)  # fmt: skip
    assert r1 != r2
    first = fleet.options[v1.option]
    clear = v1.start_s + first.arrive_s - first.drive_s + 2.0
    window = stage_s(fleet.travel[(r2, OFF_STATION, "s0")])
    assert v2.start_s - window >= clear - 1e-6
    assert v2.start_s < v1.start_s + first.arrive_s  # before the first reaches s5


def test_the_bounds_are_below_the_proven_optimum_with_shared_stations() -> None:
    """The load, station and cover bounds, and the solver's own, stay below the optimum where
    robots wait for each other at stations (no brute force: CP-SAT proves the optimum)."""
    for pairs in (
        [("s0", "s1"), ("s0", "s2"), ("s0", "s3")],
        [("s0", "s1"), ("s1", "s2"), ("s2", "s0")],
        [("s1", "s0"), ("s2", "s0"), ("s3", "s0"), ("s0", "s4")],
    ):
        fleet = _fleet(pairs, leave_s=2.0)
        sol = model.solve(fleet, time_limit_s=20.0)
        assert sol.status is SolveStatus.OPTIMAL
        # the model's durations are rounded to its unit, two per transport
        rounding = 2 * model.UNIT * fleet.tasks
        assert bounds.lower_bound_s(fleet) <= sol.makespan_s + rounding
        assert bounds.station_bound_s(fleet) <= sol.makespan_s + rounding
        assert cover.cover_bound_s(fleet, upper_s=sol.makespan_s) <= sol.makespan_s + rounding
        assert sol.bound_s <= sol.makespan_s + 1e-9


def test_the_same_problem_gets_the_same_schedule() -> None:
    fleet = _fleet([(f"s{k % 6}", f"s{(k + 2) % 6}") for k in range(6)], leave_s=2.0)
    one, two = model.solve(fleet, time_limit_s=0.5), model.solve(fleet, time_limit_s=0.5)
    assert one.found and one.order == two.order


def test_a_transport_into_a_busy_station_waits_near_it_not_at_its_source() -> None:
    """Robot b stands at s1 until its transport out; robot a's transport into s1 leaves its
    source on time and its drive waits near s1 until b is clear (staged)."""
    base = _fleet([("s1", "s4"), ("s0", "s1")], leave_s=6.0)
    only = tuple(o for o in base.options if (o.task, o.robot) in ((0, "b"), (1, "a")))
    fleet = replace(base, options=only, start={"a": OFF_STATION, "b": "s1"}, park_s={})
    b, a = (next(k for k, o in enumerate(only) if o.robot == r) for r in "ba")
    order = in_sequence(fleet, [b, a])
    assert order is not None
    (visit,) = order["a"]
    assert visit.depart_s == 0.0 and visit.wait_s > 0.0
    clear = order["b"][0].start_s + only[b].arrive_s - only[b].drive_s + 6.0
    window = visit.start_s + only[a].arrive_s + visit.wait_s - stage_s(only[a].drive_s)
    assert window >= clear - 1e-9


def test_a_replans_limit_goes_from_its_start_to_the_neighbourhoods_and_still_finds_the_optimum() -> (
    None
):
    # 0.3 s: too little work per option for the whole model (it would only load it); the
    # neighbourhoods (both robots free: the robot that finishes last and another) solve it
    fleet = _fleet([("s0", "s1"), ("s2", "s3"), ("s4", "s5")])
    sol = model.solve(fleet, time_limit_s=0.3)
    assert sol.found
    assert abs(sol.makespan_s - _brute_force(fleet)) <= 0.1 * 6  # rounding to UNIT per step
    assert 0.0 <= sol.bound_s <= sol.makespan_s + 1e-9
    assert sol.bound_s >= bounds.lower_bound_s(fleet) - 0.1 * (fleet.tasks + 1)


def test_the_cover_bound_is_below_the_brute_force_optimum_and_above_the_load_bound() -> None:
    for pairs in (
        [("s0", "s1"), ("s2", "s3"), ("s4", "s5")],
        [("s0", "s1"), ("s2", "s3"), ("s4", "s5"), ("s1", "s4")],
        [("s0", "s1"), ("s2", "s3"), ("s4", "s5"), ("s1", "s2"), ("s3", "s0")],
        [("s5", "s0"), ("s4", "s1"), ("s3", "s2"), ("s0", "s5"), ("s2", "s4")],
    ):  # stations shared by one robot at most in the optimum: the brute force is exact
        fleet = _fleet(pairs)
        best = _brute_force(fleet)
        got = cover.cover_bound_s(fleet, upper_s=best)
        assert got <= best + 1e-9
        # with one robot per group, the cover's sets are the robots' own: exact sequences
        assert got >= bounds.load_bound_s(fleet) - 1e-9


def test_the_cover_bound_is_the_brute_force_optimum_when_stations_never_meet() -> None:
    """Disjoint stations, robots that never wait: the optimum is the best split of the
    transports between the robots in the best orders, which is what the cover finds."""
    fleet = _fleet([("s0", "s1"), ("s2", "s3"), ("s4", "s5")])
    best = _brute_force(fleet)
    assert abs(cover.cover_bound_s(fleet, upper_s=best) - best) <= 1e-9


def test_robots_that_differ_only_in_their_start_share_a_group() -> None:
    base = _fleet([("s0", "s1"), ("s2", "s3")])
    twin = {(("c" if r == "b" else r), x, y): d for (r, x, y), d in base.travel.items()}
    twin |= {(r, x, y): d for (r, x, y), d in base.travel.items() if r == "b"}
    twin[("c", OFF_STATION, "s2")] = 0.5  # c starts elsewhere: near s2
    options = (*base.options, *(replace(o, robot="c") for o in base.options if o.robot == "b"))
    fleet = replace(base, robots=("a", "b", "c"), options=options, travel=twin,
                    start={"a": OFF_STATION, "b": OFF_STATION, "c": OFF_STATION})  # fmt: skip
    assert sorted(map(sorted, cover.groups(fleet))) == [["a"], ["b", "c"]]


def test_the_robots_that_share_the_last_robots_stations_are_solved_again_together() -> None:
    # a picks at s0 and places at s1, then picks at s4 and places at s2; b and c use s1 too, b
    # also s2, d s4: per station of a's the robots there with a, those of the most robots first
    # (s0 is a's alone: no neighbourhood), each set once
    moves = [("a", "s0", "s1"), ("a", "s4", "s2"), ("b", "s2", "s1"), ("c", "s1", "s3"), ("d", "s4", "s5")]  # fmt: skip
    options = tuple(Option(t, r, src, dst, 10.0, 5.0) for t, (r, src, dst) in enumerate(moves))
    order: dict[str, list[Visit]] = {}
    for k, o in enumerate(options):
        order.setdefault(o.robot, []).append(Visit(k, 0.0, 0.0))
    fleet = Fleet(len(moves), ("a", "b", "c", "d"), dict.fromkeys("abcd", OFF_STATION), options, {})  # fmt: skip
    sol = Solution(SolveStatus.FEASIBLE, {r: tuple(xs) for r, xs in order.items()}, 50.0, 50.0, 0.0)  # fmt: skip
    got = neighbourhoods.shared_stations(fleet, sol, "a")
    assert got == [frozenset("abc"), frozenset("ab"), frozenset("ad")]
    assert neighbourhoods.shared_stations(fleet, sol, "d") == [frozenset("ad")]


Again = Callable[[Solution, frozenset[str], str, frozenset[int]], tuple[Solution | None, float]]


def _solved_by(monkeypatch: pytest.MonkeyPatch, again: Again) -> None:
    """The search's neighbourhoods solved by ``again`` (the solution, the robots freed, the aim,
    the transports freed), not by CP-SAT."""
    signature = inspect.signature(neighbourhoods._model)

    def model(*args: object, **kwargs: object) -> tuple[object, ...]:
        bound = signature.bind(*args, **kwargs)
        bound.apply_defaults()
        x = bound.arguments
        return x["sol"], frozenset(x["free"]), x["aim"], x["tasks"]

    monkeypatch.setattr(neighbourhoods, "_model", model)
    monkeypatch.setattr(neighbourhoods, "_run", lambda m, stopper=None: again(*m))


def test_the_neighbourhood_search_solves_a_neighbourhood_of_one_solution_once(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # three robots: the first phase frees all three every round; with nothing gained the
    # same model, hint and work limit would give an arm the same result again
    fleet = replace(_fleet([("s0", "s1"), ("s2", "s3")]), robots=("a", "b", "c"))
    solved: list[tuple[str, frozenset[str], frozenset[int]]] = []

    def again(
        sol: Solution, free: frozenset[str], aim: str, tasks: frozenset[int]
    ) -> tuple[Solution | None, float]:
        solved.append((aim, free, tasks))
        return None, 0.01

    _solved_by(monkeypatch, again)
    monkeypatch.setattr(neighbourhoods, "_last", lambda fleet, sol: "a")
    sol = Solution(SolveStatus.FEASIBLE, {}, 30.0, 30.0, 0.0, 30.0)
    aims: tuple[neighbourhoods.Aim, ...] = ("makespan", "ends")
    got = neighbourhoods.neighbourhoods(fleet, sol, 1000, 18, 100, 10.0, aims=aims)
    assert got == sol
    assert {aim for aim, *_ in solved} == set(aims)
    assert solved and len(solved) == len(set(solved))


@pytest.mark.parametrize(
    ("makespan_s", "rounds"), [(30.0, neighbourhoods.FLAT), (11.0, neighbourhoods.FLAT_NEAR)]
)
def test_the_search_ends_sooner_without_a_gain_once_near_the_bound(
    monkeypatch: pytest.MonkeyPatch, makespan_s: float, rounds: int
) -> None:
    # nothing ever gains: the search ends FLAT rounds after its start, or FLAT_NEAR once its
    # makespan is within NEAR of the bound (10 s)
    fleet = replace(_fleet([("s0", "s1"), ("s2", "s3")]), robots=("a", "b", "c"))
    taken: list[object] = []
    take = neighbourhoods._take
    _solved_by(monkeypatch, lambda *a: (None, 0.001))
    monkeypatch.setattr(neighbourhoods, "AHEAD", False)  # only the arm's own neighbourhoods
    monkeypatch.setattr(neighbourhoods, "_last", lambda fleet, sol: "a")

    def counted(*args: Any) -> None:
        taken.append(args)
        take(*args)

    monkeypatch.setattr(neighbourhoods, "_take", counted)
    sol = Solution(SolveStatus.FEASIBLE, {}, makespan_s, makespan_s, 10.0, makespan_s)
    assert neighbourhoods.neighbourhoods(fleet, sol, 1000, 18, 100, 10.0) == sol
    assert len(taken) == rounds


def test_solving_ahead_gives_the_search_of_one_neighbourhood_at_a_time(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # one arm; a neighbourhood that frees b gains 1 s while the makespan is above 25 s, the
    # rest gain nothing: with the next neighbourhood solved ahead (on the guess that the one
    # under way gains nothing) the search ends with the same solution, and no neighbourhood of
    # a solution is solved twice
    fleet = replace(_fleet([("s0", "s1"), ("s2", "s3")]), robots=("a", "b", "c", "d"))
    sol = Solution(SolveStatus.FEASIBLE, {}, 30.0, 30.0, 0.0, 10.0)
    asked: list[tuple[float, frozenset[str], frozenset[int]]] = []

    def again(
        cur: Solution, free: frozenset[str], aim: str, tasks: frozenset[int]
    ) -> tuple[Solution | None, float]:
        asked.append((cur.makespan_s, free, tasks))
        if "b" in free and cur.makespan_s > 25.0:
            return replace(cur, makespan_s=cur.makespan_s - 1.0), 0.005
        return None, 0.01

    _solved_by(monkeypatch, again)
    monkeypatch.setattr(neighbourhoods, "_last", lambda fleet, sol: "a")
    got = {}
    for ahead in (False, True):
        monkeypatch.setattr(neighbourhoods, "AHEAD", ahead)
        asked.clear()
        got[ahead] = neighbourhoods.neighbourhoods(fleet, sol, 1000, 18, 100, 10.0, spread=0)
        assert len(asked) == len(set(asked))
    assert got[True] == got[False] and got[True].makespan_s == 25.0


@pytest.mark.parametrize("finder", ["makespan", "ends"])
def test_the_neighbourhood_search_returns_the_better_of_its_arms(
    monkeypatch: pytest.MonkeyPatch, finder: str
) -> None:
    # only one arm's neighbourhoods ever find a shorter plan: the search returns that one
    fleet = replace(_fleet([("s0", "s1"), ("s2", "s3")]), robots=("a", "b", "c"))
    sol = Solution(SolveStatus.FEASIBLE, {}, 30.0, 30.0, 0.0, 10.0)

    def again(
        cur: Solution, free: frozenset[str], aim: str, tasks: frozenset[int]
    ) -> tuple[Solution | None, float]:
        if aim != finder or cur.makespan_s <= 20.0:
            return None, 0.01
        return replace(cur, makespan_s=cur.makespan_s - 5.0), 0.01

    _solved_by(monkeypatch, again)
    monkeypatch.setattr(neighbourhoods, "_last", lambda fleet, sol: "a")
    got = neighbourhoods.neighbourhoods(fleet, sol, 1000, 18, 100, 10.0, aims=("makespan", "ends"))
    assert got.makespan_s == 20.0
    assert got.bound_s == sol.bound_s and got.status is sol.status


def test_the_search_gives_an_idle_robot_work_that_keeps_the_makespan() -> None:
    # a's one long transport sets the makespan; b does two short ones well within it while c,
    # as quick as b, stands idle: after the search c does one of them, the makespan no longer
    two = _fleet([("s0", "s1"), ("s2", "s3"), ("s4", "s5")], body={"a": 60.0, "b": 7.0})
    travel = {**two.travel, **{("c", x, y): t for (r, x, y), t in two.travel.items() if r == "b"}}
    options = (*two.options, *(replace(o, robot="c") for o in two.options if o.robot == "b"))
    fleet = replace(
        two,
        robots=("a", "b", "c"),
        options=options,
        travel=travel,
        start={**two.start, "c": OFF_STATION},
        park_s={**two.park_s, "c": 2.0},
        leave_s={**two.leave_s, "c": 0.0},
    )
    pick = {(o.task, o.robot): k for k, o in enumerate(fleet.options)}
    order = in_sequence(fleet, [pick[(0, "a")], pick[(1, "b")], pick[(2, "b")]])
    assert order is not None
    sol = from_visits(fleet, order, "makespan")
    assert not sol.order.get("c") and sol.makespan_s > _span(fleet, "b", (1, 2))
    got = neighbourhoods.neighbourhoods(fleet, sol, 10_000, 0, 0, 1.0)
    assert got.order.get("c") and got.makespan_s <= sol.makespan_s + 1e-9
    assert sorted(fleet.options[x.option].task for xs in got.order.values() for x in xs) == [
        0,
        1,
        2,
    ]


@pytest.mark.parametrize(
    "pairs",
    [
        [("s0", "s1"), ("s1", "s0")],
        [("s0", "s1"), ("s1", "s2"), ("s2", "s0")],
        [("s0", "s3"), ("s3", "s0"), ("s1", "s2")],
        [("s0", "s1"), ("s1", "s2"), ("s2", "s0"), ("s1", "s0")],
    ],
)
def test_the_cycle_bound_is_below_the_proven_optimum(pairs: list[tuple[str, str]]) -> None:
    # transports that swap stations or go round a cycle cannot all be under way at once
    fleet = _fleet(pairs, leave_s=2.0)
    sol = model.solve(fleet, time_limit_s=20.0)
    assert sol.status is SolveStatus.OPTIMAL
    rounding = 2 * model.UNIT * fleet.tasks
    got = cycles.cycle_bound_s(fleet)
    assert 0.0 < got <= sol.makespan_s + rounding
    assert sol.bound_s >= got - rounding


def test_a_swap_of_two_stations_takes_both_transports_one_after_the_other() -> None:
    # two robots, one transport each: the load and station bounds see each alone; the optimum
    # and the cycle bound see one end before the other starts
    fleet = _fleet([("s0", "s3"), ("s3", "s0")], leave_s=2.0)
    sol = model.solve(fleet, time_limit_s=20.0)
    assert sol.status is SolveStatus.OPTIMAL
    quickest = min(o.body_s for o in fleet.options)
    assert sol.makespan_s >= 2 * quickest
    assert bounds.lower_bound_s(fleet) < 1.5 * quickest
    assert cycles.cycle_bound_s(fleet) >= 2 * quickest


def test_the_cycle_bound_is_nought_without_a_cycle() -> None:
    fleet = _fleet([("s0", "s1"), ("s1", "s2"), ("s2", "s3"), ("s4", "s5")])
    assert cycles.cycle_bound_s(fleet) == 0.0


def test_a_transports_neighbourhood_moves_freed_transports_and_keeps_the_rest_in_order() -> None:
    # a does three transports, b two: freeing a's lets b take some, between or around its own
    # two, which it keeps in their order
    fleet = rounded(_fleet([("s0", "s1"), ("s2", "s3"), ("s4", "s5"), ("s1", "s2"), ("s3", "s4")]))
    pick = {(o.task, o.robot): k for k, o in enumerate(fleet.options)}
    seq = [pick[(0, "a")], pick[(1, "a")], pick[(2, "a")], pick[(3, "b")], pick[(4, "b")]]
    order = in_sequence(fleet, seq)
    assert order is not None
    sol = from_visits(fleet, order, "makespan")
    got, _ = neighbourhoods._run(
        neighbourhoods._model(fleet, sol, set(), horizon(fleet), 1.0, tasks=frozenset({0, 1, 2}))
    )
    assert got is not None and got.makespan_s < sol.makespan_s
    mine = {r: [fleet.options[x.option].task for x in xs] for r, xs in got.order.items()}
    assert [t for t in mine["b"] if t in (3, 4)] == [3, 4]  # b's own, in their order
    assert len(mine["b"]) > 2  # and one of a's at least
    assert sorted(mine["a"] + mine["b"]) == [0, 1, 2, 3, 4]


def test_the_search_reallocates_over_more_robots_than_a_robots_neighbourhood_frees() -> None:
    # bench fleet's 8 robots / 12 goals, seed 1: the robots' neighbourhoods alone stop at
    # 132.3 s, 1.31x the bound; the transports' reach within 1.25x
    from planner.bench.fleet import Floor, floor_world
    from planner.execution.session import ROUTES, SKILL_PROFILES
    from planner.planning import costs
    from planner.planning.fleet.build import build
    from planner.planning.fleet.durations import Durations
    from planner.planning.fleet.tasks import tasks

    world, goal = floor_world(Floor(8, 12, 1))
    with costs.using(ROUTES):
        built = build(
            world,
            SKILL_PROFILES,
            sorted(world.robots),
            goal,
            tasks(world, goal),
            Durations(world),
            0,
        )
    assert built is not None
    sol = model.solve(built.fleet, 2.5)
    assert sol.makespan_s <= 1.25 * sol.bound_s
