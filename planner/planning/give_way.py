"""Giving way: the meetings of a schedule's drives resolved, first first.

See :mod:`planner.planning.traffic` for the model (drives timed along their routes, robots
standing in a route) and why it is a prediction: :func:`resolve` tries, for the first meeting, each
way round (one robot gives way to the other, a drive is timed on the route round a robot standing
in it, or waits for it to drive off) and keeps the one of lowest makespan.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Generic, Protocol, TypeVar

from domain.world.model import World
from domain.world.pose import Pose
from planner.planning.costs import dock_pose, plan_bindings
from planner.planning.traffic import (
    DRIVE,
    MAX_ROUNDS,
    RELEASE_ZONE,
    Motion,
    Route,
    Stand,
    Zone,
    blocks,
    least_shift,
    meets,
    motion,
    route_of,
    routes_of,
    shift_s,
)
from robots.profiles import get_profile
from skills.floor import Rect
from skills.results import SkillCall

T = TypeVar("T", bound="Timed")

Yields = dict[int, dict[int, float]]  # step -> {step it gives way to: least lag after its start}


class Timed(Protocol):
    """A schedule as :func:`resolve` reads it (planner.planning.schedule.Schedule)."""

    @property
    def makespan_s(self) -> float: ...

    @property
    def steps(self) -> Sequence[Any]: ...


@dataclass(frozen=True)
class _Trial:
    yields: Yields
    around: dict[int, tuple[Rect, ...]]  # per drive: the robots standing it is timed round


@dataclass(frozen=True)
class _Way(Generic[T]):
    """One way round a meeting: the schedule it gives and what it was made from."""

    trial: _Trial
    sched: T
    routes: dict[int, Route]
    durations: list[float]
    tie: bool  # lost on a tie of makespans


@dataclass(frozen=True)
class _Setting(Generic[T]):
    world: World
    bindings: Sequence[Mapping[str, object]]  # the drives' bindings as steps of the plan
    timed: Callable[[Yields, Sequence[float]], T | None]
    stage: Callable[[float], float]
    zones: Mapping[frozenset[int], Zone]


def resolve(
    world: World,
    calls: Sequence[SkillCall],
    durations: Sequence[float],
    released: Mapping[int, set[int]],
    timed: Callable[[Yields, Sequence[float]], T | None],
    stage: Callable[[float], float],
) -> T | None:
    """The schedule (``timed(yields, durations)``; None if the yields make a cycle) with the
    meetings of its drives resolved, first first; None if no drive meets another robot.
    ``released``: per step, the drives that release it; ``stage``: a staged drive's last leg [s]
    from its duration."""
    base = routes_of(world, calls)
    if not base:
        return None
    robots = [str(c.binding["robot"]) for c in calls]
    bindings = plan_bindings(world, calls)
    zones = {
        frozenset((i, j)): (tuple(base[j].points[-1]), RELEASE_ZONE)
        for j, rel in released.items()
        if j in base
        for i in rel
    }
    setting = _Setting(world, bindings, timed, stage, zones)
    first = timed({}, list(durations))
    assert first is not None
    now = _Way(_Trial({}, {}), first, dict(base), list(durations), False)
    skip: set[tuple[object, ...]] = set()
    for _ in range(MAX_ROUNDS):
        motions = {k: _motion(now.sched.steps[k], r, stage) for k, r in sorted(now.routes.items())}
        stands = _stands(world, robots, bindings, now.sched, motions)
        event = _first(motions, stands, skip, zones)
        if event is None:
            break
        a, b = event
        if isinstance(b, Motion):
            key: tuple[object, ...] = ("meet", *sorted((a.index, b.index)))
            ways = _round_a_drive(setting, now, a, b)
        else:
            key = ("stand", a.index, b.robot, b.until)
            ways = _round_a_stand(setting, now, a, b, motions)
        if not ways:
            skip.add(key)
            continue
        now = min(ways, key=lambda w: (round(w.sched.makespan_s, 6), w.tie))
    return None if now.sched is first else now.sched


def _try(
    s: _Setting[T],
    trial: _Trial,
    now: _Way[T],
    tie: bool,
    routes: dict[int, Route] | None = None,
    durations: list[float] | None = None,
) -> list[_Way[T]]:
    """The way ``trial`` gives (with changed ``routes`` and ``durations``), if it has no cycle."""
    routes = now.routes if routes is None else routes
    durations = now.durations if durations is None else durations
    got = s.timed(trial.yields, durations)
    return [] if got is None else [_Way(trial, got, routes, durations, tie)]


def _round_a_drive(s: _Setting[T], now: _Way[T], a: Motion, b: Motion) -> list[_Way[T]]:
    """Either robot gives way to the other: it starts late enough for the other to pass."""
    out = []
    near = s.zones.get(frozenset((a.index, b.index)))
    steps = now.sched.steps
    for first, second in ((a, b), (b, a)):
        lag = steps[second.index].start_s - steps[first.index].start_s
        lag += shift_s(first, second, near)
        trial = _yield(now.trial, second.index, first.index, lag)
        out += _try(s, trial, now, second.robot < first.robot)  # a tie: the greater id waits
    return out


def _round_a_stand(
    s: _Setting[T], now: _Way[T], a: Motion, st: Stand, motions: Mapping[int, Motion]
) -> list[_Way[T]]:
    """The drive waits for the robot standing in its route to drive off (if it does), or is
    timed on the route round it (if there is one)."""
    out = []
    steps = now.sched.steps
    near = s.zones.get(frozenset((a.index, st.until))) if st.until is not None else None
    leaves = motions.get(st.until) if st.until is not None else None
    if leaves is not None:

        def in_way(shift: float) -> bool:
            return (
                blocks(a, st, shift, near) is not None or meets(leaves, a, shift, near) is not None
            )

        shift = least_shift(in_way, a.t0, leaves.t1)
        lag = steps[a.index].start_s + shift - steps[leaves.index].start_s
        out += _try(s, _yield(now.trial, a.index, leaves.index, lag), now, False)
    rects = (*now.trial.around.get(a.index, ()), st.rect)
    detour = route_of(s.world, s.bindings[a.index], rects)
    if detour is None or blocks(_motion(steps[a.index], detour, s.stage), st) is not None:
        return out  # no way round it
    trial = _Trial(now.trial.yields, {**now.trial.around, a.index: rects})
    durations = list(now.durations)
    durations[a.index] += detour.move_s - now.routes[a.index].move_s
    routes = {**now.routes, a.index: detour}
    return out + _try(s, trial, now, True, routes=routes, durations=durations)


def _yield(state: _Trial, who: int, to: int, lag: float) -> _Trial:
    yields = {k: dict(v) for k, v in state.yields.items()}
    mine = yields.setdefault(who, {})
    mine[to] = max(mine.get(to, lag), lag)
    return _Trial(yields, state.around)


def _motion(s: Any, route: Route, stage: Callable[[float], float]) -> Motion:
    leg = stage(s.estimate_s)
    return motion(s.index, s.robot, route, s.start_s, s.end_s, s.estimate_s, s.entry_s, leg)


def _stands(
    world: World,
    robots: Sequence[str],
    bindings: Sequence[Mapping[str, object]],
    sched: Timed,
    motions: Mapping[int, Motion],
) -> list[Stand]:
    """Where each robot of ``world`` stands when it does not drive (not known after a park:
    left out)."""
    out = []
    for r in sorted(world.robots):
        footprint = get_profile(world.robot(r).model).footprint
        pose: Pose | None = world.robot(r).pose
        t = 0.0
        drives = [s for s in sched.steps if robots[s.index] == r and s.call.skill == DRIVE]
        for s in sorted(drives, key=lambda s: (s.start_s, s.index)):
            m = motions.get(s.index)
            leaves = m.t0 if m is not None else s.start_s
            if pose is not None and leaves > t:
                until = s.index if m is not None else None
                out.append(Stand(r, Rect.of_base(r, pose, footprint), t, leaves, until))
            station = str(bindings[s.index]["station"])
            pose = dock_pose(world, r, station) if m is not None else None
            t = s.end_s
        if pose is not None:
            out.append(Stand(r, Rect.of_base(r, pose, footprint), t, math.inf, None))
    return out


def _first(
    motions: Mapping[int, Motion],
    stands: Sequence[Stand],
    skip: set[tuple[object, ...]],
    zones: Mapping[frozenset[int], Zone],
) -> tuple[Motion, Motion | Stand] | None:
    """The first meeting: two drives (the first to move first) or a drive and a robot standing
    in its way."""
    best: tuple[float, Motion, Motion | Stand] | None = None
    ms = list(motions.values())
    for i, a in enumerate(ms):
        for b in ms[i + 1 :]:
            if a.robot == b.robot or ("meet", *sorted((a.index, b.index))) in skip:
                continue
            t = meets(a, b, near=zones.get(frozenset((a.index, b.index))))
            if t is not None and (best is None or t < best[0]):
                best = (t, a, b) if a.t0 <= b.t0 else (t, b, a)
        for st in stands:
            if st.robot == a.robot or ("stand", a.index, st.robot, st.until) in skip:
                continue
            near = zones.get(frozenset((a.index, st.until))) if st.until is not None else None
            t = blocks(a, st, near=near)
            if t is not None and (best is None or t < best[0]):
                best = (t, a, st)
    return None if best is None else (best[1], best[2])
