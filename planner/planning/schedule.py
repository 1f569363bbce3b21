"""A plan's partial order and its schedule: which steps wait for which, and when each runs.

Orderings (step i before step j, i earlier in the plan) come from interference between their
declared conditions and effects, which covers causal links and threats:

- i adds an atom j needs, or deletes an atom j needs false (a causal link);
- i needs an atom j deletes, or needs false an atom j adds (j would threaten i's condition);
- i deletes an atom j needs, or i and j change one atom in opposite ways (a threat to a link
  between them, or a conflict of effects);
- i and j are calls of the same robot (one robot does one thing at a time).

A station holds one robot because a drive needs ``station_free`` of its destination and frees
its origin: the rules above order the drives. Every linearisation of this order reaches what
the plan reaches (each precondition keeps its producer and no step in between undoes it), so the
steps may run concurrently wherever it leaves them unordered. The schedule starts every step as
early as its predecessors allow (they end before it starts), in plan order, with one exception:
a drive that waits only for another robot to leave its destination (the link is ``station_free``)
may enter it once that robot is clear of it, its ``leave_s`` into its drive (:func:`release_lag`),
though it arrives before that robot arrives where it goes. Such a drive is *staged* when that ends
it sooner: it starts as soon as its robot is free, drives to a spot near the destination and waits
there (the drive's guard, ``station_free``), then takes the last leg in (``STAGE_S``); otherwise
it starts once the other robot is clear, and the navigation sees a robot still in the way and
waits for it. Either way it waits for what the drive it waits for waited for (the robot that
leaves arrived first) through that drive: a staged drive starts before, and drives in after.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from domain.predicates import Atom
from domain.world.model import World
from planner.planning.costs import leave_s, plan_durations_s
from skills.library import get_skill
from skills.results import SkillCall

STAGE_S = 10.0  # [s] a staged drive's last leg, from where it waited (10.6 s measured)


@dataclass(frozen=True)
class Scheduled:
    """One step: its robot, estimated start and end [s] from the plan's start, and the
    0-based indices of the steps it waits for (direct predecessors only)."""

    index: int
    call: SkillCall
    robot: str
    start_s: float
    end_s: float
    after: tuple[int, ...]
    released_by: tuple[int, ...] = ()  # of ``after``: drives it only waits to see leave
    lags_s: tuple[float, ...] = ()  # per ``released_by``: its start (staged: entry) after theirs
    entry_s: float | None = None  # staged: when it may take its last leg in [s]
    estimate_s: float = 0.0  # its estimated duration [s] (staged: without the wait)

    @property
    def staged(self) -> bool:
        return self.entry_s is not None

    def lag_s(self, i: int) -> float:
        """The release lag [s] after step ``i`` (one of ``released_by``)."""
        return self.lags_s[self.released_by.index(i)]

    @property
    def duration_s(self) -> float:
        return self.end_s - self.start_s

    def to_json(self) -> dict[str, object]:
        out: dict[str, object] = {
            "robot": self.robot,
            "start_s": round(self.start_s, 3),
            "end_s": round(self.end_s, 3),
            "after": list(self.after),
        }
        if self.entry_s is not None:
            out["entry_s"] = round(self.entry_s, 3)
        return out


@dataclass(frozen=True)
class Schedule:
    steps: tuple[Scheduled, ...]

    @property
    def cost_s(self) -> float:
        """The sum of the estimated durations [s] (without the waits of staged drives): the
        makespan of running the steps one at a time."""
        return sum(s.estimate_s for s in self.steps)

    @property
    def makespan_s(self) -> float:
        """Estimated time from the first start to the last end [s], robots working at once."""
        return max((s.end_s for s in self.steps), default=0.0)

    def by_robot(self) -> dict[str, list[Scheduled]]:
        out: dict[str, list[Scheduled]] = {}
        for s in sorted(self.steps, key=lambda s: (s.start_s, s.index)):
            out.setdefault(s.robot, []).append(s)
        return out


Effects = tuple[frozenset[Atom], frozenset[Atom], frozenset[Atom], frozenset[Atom]]


def _plain(atoms: Sequence[Atom], positive: bool) -> frozenset[Atom]:
    return frozenset(Atom(a.predicate, a.args) for a in atoms if a.positive == positive)


def effects(call: SkillCall) -> Effects:
    """(needs true, needs false, adds, deletes) of a call's declared schema."""
    schema = get_skill(call.skill).schema(call.schema)
    pre, eff = schema.preconditions(call.binding), schema.postconditions(call.binding)
    return _plain(pre, True), _plain(pre, False), _plain(eff, True), _plain(eff, False)


def interferes(a: Effects, b: Effects) -> bool:
    """Whether a step with ``a`` earlier in the plan must stay before one with ``b``."""
    pos_a, neg_a, add_a, del_a = a
    pos_b, neg_b, add_b, del_b = b
    return bool(
        add_a & pos_b
        or del_a & neg_b
        or pos_a & del_b
        or neg_a & add_b
        or del_a & pos_b
        or add_a & del_b
        or del_a & add_b
    )


def releases(a: Effects, b: Effects) -> bool:
    """Whether a step with ``a`` (another robot's drive) stays before ``b`` only because it
    frees a station ``b`` drives to."""
    pos_a, neg_a, add_a, del_a = a
    pos_b, neg_b, add_b, del_b = b
    link = add_a & pos_b
    only = not (del_a & neg_b or pos_a & del_b or neg_a & add_b or del_a & pos_b)
    no_effects = not ((add_a & del_b) - link or del_a & add_b)
    return bool(link) and only and no_effects and all(x.predicate == "station_free" for x in link)


def release_lag(leave_a: float) -> float:
    """Start of a released drive (staged: of its last leg) after the start of the drive it
    waits for [s]: once the other robot is clear of the station (``leave_a`` [s] into its
    drive)."""
    return leave_a


def stage_s(drive_s: float) -> float:
    """The last leg of a staged drive [s]: from the spot near the station where it waited."""
    return min(STAGE_S, drive_s)


def orderings(calls: Sequence[SkillCall]) -> dict[int, set[int]]:
    """For each step (0-based), every earlier step it must follow (not transitively reduced)."""
    eff = [effects(c) for c in calls]
    robots = [str(c.binding["robot"]) for c in calls]
    before: dict[int, set[int]] = {j: set() for j in range(len(calls))}
    for j in range(len(calls)):
        for i in range(j):
            if robots[i] == robots[j] or interferes(eff[i], eff[j]):
                before[j].add(i)
    return before


def _reduce(
    before: Mapping[int, set[int]], released: Mapping[int, set[int]]
) -> dict[int, tuple[int, ...]]:
    """Direct predecessors: drop i from j's set when j waits for i's end through another
    predecessor k: k waits for it to end (a released drive j: its start, staged: its drive in,
    comes after k's start, so what k's start waits for; otherwise what k's end does)."""
    starts: dict[int, set[int]] = {}  # steps that end before j starts
    ends: dict[int, set[int]] = {}  # steps that end before j ends
    for j in sorted(before):
        full = before[j] - released[j]
        starts[j] = set(full).union(*(ends[i] for i in full))
        ends[j] = starts[j].union(*(starts[i] for i in released[j]))
    out = {}
    for j, preds in before.items():
        rel = released[j]
        implied = set().union(*(ends[k] for k in preds - rel), *(starts[k] for k in rel))
        out[j] = tuple(sorted(preds - implied))
    return out


def schedule(
    world: World, calls: Sequence[SkillCall], durations: Sequence[float] | None = None
) -> Schedule:
    """Start every step as early as its orderings allow; durations [s] default to the
    estimates of :mod:`planner.planning.costs` from ``world`` (the plan's initial world);
    released drives are staged where that ends them sooner (see the module docstring)."""
    if durations is None:
        durations = plan_durations_s(world, calls)
    before = orderings(calls)
    eff = [effects(c) for c in calls]
    robots = [str(c.binding["robot"]) for c in calls]
    released = {
        j: {i for i in preds if robots[i] != robots[j] and releases(eff[i], eff[j])}
        for j, preds in before.items()
    }
    return _Plan(world, tuple(calls), robots, _reduce(before, released), released).timed(durations)


@dataclass(frozen=True)
class _Plan:
    world: World
    calls: tuple[SkillCall, ...]
    robots: list[str]
    after: dict[int, tuple[int, ...]]
    released: dict[int, set[int]]

    def timed(self, durations: Sequence[float]) -> Schedule:
        """The schedule with ``durations`` [s], the steps timed in plan order (every step's
        predecessors come earlier in the plan)."""
        world, robots = self.world, self.robots
        starts: dict[int, float] = {}
        ends: dict[int, float] = {}
        steps: list[Scheduled] = []
        for j, call in enumerate(self.calls):
            after = self.after[j]
            rel = tuple(i for i in after if i in self.released[j])
            out = [(starts[i], leave_s(world, robots[i])) for i in rel]
            lags = tuple(release_lag(lv) for _, lv in out)
            ready = max([*(ends[i] for i in after if i not in rel), 0.0])
            start = max([ready, *(t + lag for (t, _), lag in zip(out, lags, strict=True))])
            end, entry = start + durations[j], None
            leg = stage_s(durations[j])
            if rel and leg < durations[j]:
                at = max(
                    [
                        ready + durations[j] - leg,
                        *(t + g for (t, _), g in zip(out, lags, strict=True)),
                    ]
                )
                if at + leg < end - 1e-9:
                    start, end, entry = ready, at + leg, at
            starts[j], ends[j] = start, end
            steps.append(
                Scheduled(j, call, robots[j], start, end, after, rel, lags, entry, durations[j])
            )
        return Schedule(tuple(steps))


def describe(sched: Schedule) -> list[str]:
    """The steps per robot in time order, one line each (1-based step numbers)."""
    lines = [f"schedule: makespan {sched.makespan_s:.1f} s, sum of durations {sched.cost_s:.1f} s"]
    for robot, steps in sched.by_robot().items():
        lines.append(f"  {robot}:")
        for s in steps:
            waits = f"  after {', '.join(str(i + 1) for i in s.after)}" if s.after else ""
            if s.entry_s is not None:
                waits += f"  (waits near it, in at {s.entry_s:.1f} s)"
            lines.append(f"    {s.start_s:6.1f}-{s.end_s:6.1f} s  {s.index + 1}. {s.call}{waits}")
    return lines
