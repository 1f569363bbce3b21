"""Traffic: the waits and detours of drives that meet on the floor, predicted for the schedule.

The schedule starts every step as early as its orderings allow, blind to where the robots drive.
Drives whose routes meet at the same moment (head-on in a corridor, or crossing) and robots
standing in another's route cost time in execution: navigation makes the robot with the greater
id wait, routes round robots where they stand, and drives two robots that block each other round
each other. Measured on factory_trio (``skillplan bench makespan --backend sim --bundled-only``)
such meetings made the run 28% longer than a plan blind to them. Here each drive is timed along
its route on the layout (the corners of :func:`robots.sim.base.routes.route_points`; the base
moves at an even pace over the route's estimated time, after the arm's extra at the start; a
staged drive stands near the station from where its last leg begins until its entry), and, first
meeting first:

- where two robots' footprints (rectangles along their routes) would come closer than
  :data:`CLEARANCE` while both move, one of them *gives way*: its drive starts no earlier than
  the least lag after the other's start (in :data:`LAG_STEP` steps) that lets the other pass;
- where a drive passes a robot standing (idle, docked, at its start) closer than its route keeps
  from what stands, it is timed on the route round that robot (the same route planner), or it
  gives way until that robot drives off;

of the ways round, the one with the lower makespan (a tie: the greater robot id gives way, as
navigation's rule). A drive released by the one it would meet (it enters the station that one
leaves) may come close within :data:`RELEASE_ZONE` of that station: the release times that. At
most :data:`MAX_ROUNDS` meetings are resolved.

This is a prediction of what navigation will do, not an order: the sim starts a drive that gives
way as soon as it may and navigation does the waiting (or drives round); the symbolic clock
waits the lag. Enforced in the sim (the dispatcher holding the drive back) it made runs slower,
and choosing plans by it chose a worse one (factory_trio: 101.9 s and 108.3 s executed on the
same plan, 109.5 s on the plan it chose, against 92.0 s): the timing of where a robot is,
second by second, is too rough for that. So the plan is chosen on the blind schedule and the
prediction is the estimate the chosen plan is given.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from domain.world.model import World
from planner.planning.costs import drive_route, plan_bindings
from robots.profiles import get_profile
from skills.floor import Rect
from skills.results import SkillCall

MARGIN = 0.05  # [m] clearance over the footprint (robots.sim.base.routes.MARGIN)
CLEARANCE = 0.3  # [m] between two driving footprints (the timing is rough)
DT = 0.25  # [s] between the instants two drives are compared at
LAG_STEP = 0.5  # [s] the lags tried for a robot that gives way
MAX_ROUNDS = 12  # meetings resolved per schedule
SWEEP_SLACK = 0.03  # [m] a route this much closer to a standing robot than it keeps is free
RELEASE_ZONE = 2.0  # [m] round the station a released drive enters: the release's business

DRIVE = "drive_to_station"

Zone = tuple[tuple[float, float], float]  # a floor point [m] and a radius [m]


@dataclass(frozen=True)
class Route:
    """A drive's route: corners (k, 2) [m], their arc lengths (k,) [m], and the seconds the base
    moves on it."""

    points: NDArray[np.float64]
    arc: NDArray[np.float64]
    move_s: float
    half: tuple[float, float]  # the footprint's half length and width [m]
    sweep: float  # the clearance its route keeps from what stands [m] (as navigation plans)

    def at(self, s: NDArray[np.float64]) -> NDArray[np.float64]:
        """Points (n, 2) at arc lengths ``s`` (n,)."""
        return np.stack(
            [np.interp(s, self.arc, self.points[:, 0]), np.interp(s, self.arc, self.points[:, 1])],
            axis=1,
        )

    def heading(self, s: NDArray[np.float64]) -> NDArray[np.float64]:
        """The base's heading [rad] along the route at arc lengths ``s`` (n,)."""
        seg = np.clip(np.searchsorted(self.arc, s, side="right") - 1, 0, len(self.arc) - 2)
        d = self.points[seg + 1] - self.points[seg]
        return np.arctan2(d[:, 1], d[:, 0])


@dataclass(frozen=True)
class Motion:
    """When a drive's robot moves: arc length [m] along its route against time [s], as knots
    (it moves between two knots whose arc lengths differ, stands between two that do not)."""

    index: int
    robot: str
    route: Route
    knots_t: tuple[float, ...]
    knots_s: tuple[float, ...]

    @property
    def t0(self) -> float:
        return self.knots_t[0]

    @property
    def t1(self) -> float:
        return self.knots_t[-1]

    def sample(
        self, shift: float = 0.0
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Instants (on the :data:`DT` grid) the robot moves at, shifted by ``shift`` [s] (a
        multiple of :data:`DT`), and its positions and headings then: (n,), (n, 2), (n,)."""
        t, p, h = self._samples
        return t + shift, p, h

    @functools.cached_property
    def _samples(self) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        kt, ks = np.asarray(self.knots_t), np.asarray(self.knots_s)
        grid = np.arange(np.ceil(kt[0] / DT) * DT, kt[-1] + 1e-9, DT)
        s = np.interp(grid, kt, ks)
        seg = np.clip(np.searchsorted(kt, grid, side="right") - 1, 0, len(kt) - 2)
        moving = ks[seg + 1] - ks[seg] > 1e-9
        return grid[moving], self.route.at(s[moving]), self.route.heading(s[moving])


def routes_of(
    world: World,
    calls: Sequence[SkillCall],
    around: Mapping[int, Sequence[Rect]] | None = None,
) -> dict[int, Route]:
    """The station-to-station drives' routes, by step index (round ``around`` [step])."""
    out = {}
    for k, (c, b) in enumerate(zip(calls, plan_bindings(world, calls), strict=True)):
        route = route_of(world, b, (around or {}).get(k, ())) if c.skill == DRIVE else None
        if route is not None:
            out[k] = route
    return out


def route_of(
    world: World, binding: Mapping[str, object], around: Sequence[Rect] = ()
) -> Route | None:
    """A station-to-station drive's route (its binding as a step of the plan:
    :func:`planner.planning.costs.plan_bindings`), round ``around``; None for other drives."""
    found = drive_route(world, binding, around)
    if found is None or len(found[0]) < 2:
        return None
    pts = np.asarray(found[0], dtype=float)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
    if arc[-1] < 1e-6:
        return None
    prof = get_profile(world.robot(str(binding["robot"])).model)
    sweep = max(prof.footprint_radius, prof.skill.turn_radius) + MARGIN
    half = (prof.footprint[0] / 2, prof.footprint[1] / 2)
    return Route(pts, arc, found[1], half, sweep)


@dataclass(frozen=True)
class Stand:
    """A robot standing at ``rect`` from ``t0`` until ``t1`` [s], when drive ``until`` (a step
    index; None: it stands to the end) moves it."""

    robot: str
    rect: Rect
    t0: float
    t1: float
    until: int | None


def blocks(a: Motion, st: Stand, shift: float = 0.0, near: Zone | None = None) -> float | None:
    """The first instant [s] ``a`` (shifted by ``shift``) drives past ``st`` closer than its
    route keeps from what stands, while it stands; None if never."""
    if a.t1 + shift <= st.t0 or st.t1 <= a.t0 + shift:
        return None
    t, p, _ = a.sample(shift)
    keep = (t >= st.t0) & (t < st.t1)
    t, p = t[keep], p[keep]
    close = st.rect.distance(p) < a.route.sweep - SWEEP_SLACK
    if near is not None:
        close &= np.linalg.norm(p - np.asarray(near[0]), axis=1) > near[1]
    hit = np.flatnonzero(close)
    return float(t[hit[0]]) if len(hit) else None


def motion(
    index: int,
    robot: str,
    route: Route,
    start_s: float,
    end_s: float,
    estimate_s: float,
    entry_s: float | None,
    leg_s: float,
) -> Motion:
    """The drive's motion (see the module docstring); ``leg_s``: a staged drive's last leg."""
    move = min(route.move_s, estimate_s)
    t0, length = start_s + (estimate_s - move), float(route.arc[-1])
    if entry_s is None or move <= leg_s:
        return Motion(index, robot, route, (t0, max(end_s, t0 + 1e-6)), (0.0, length))
    near = length * (move - leg_s) / move
    reach = t0 + move - leg_s
    knots_t = (t0, reach, max(entry_s, reach + 1e-6), max(end_s, entry_s + 2e-6))
    return Motion(index, robot, route, knots_t, (0.0, near, near, length))


def meets(a: Motion, b: Motion, shift_b: float = 0.0, near: Zone | None = None) -> float | None:
    """The first instant [s] ``a`` and ``b`` (shifted by ``shift_b``) are too close while both
    move, not counting where either is in ``near``; None if never."""
    if a.t1 <= b.t0 + shift_b or b.t1 + shift_b <= a.t0:
        return None
    ta, pa, ha = a.sample()
    tb, pb, hb = b.sample(shift_b)
    common, ia, ib = np.intersect1d(np.round(ta / DT), np.round(tb / DT), return_indices=True)
    if not len(common):
        return None
    pa, pb = pa[ia], pb[ib]
    gap = np.minimum(
        _gap(pa, ha[ia], a.route.half, pb, hb[ib], b.route.half),
        _gap(pb, hb[ib], b.route.half, pa, ha[ia], a.route.half),
    )
    close = gap < CLEARANCE
    if near is not None:
        at, r = np.asarray(near[0]), near[1]
        close &= (np.linalg.norm(pa - at, axis=1) > r) & (np.linalg.norm(pb - at, axis=1) > r)
    hit = np.flatnonzero(close)
    return float(common[hit[0]] * DT) if len(hit) else None


def _gap(
    pa: NDArray[np.float64],
    ha: NDArray[np.float64],
    half_a: tuple[float, float],
    pb: NDArray[np.float64],
    hb: NDArray[np.float64],
    half_b: tuple[float, float],
) -> NDArray[np.float64]:
    """Per instant, the least distance [m] from footprint a's corners and edge midpoints to
    footprint b (0 inside): (n,)."""
    u = np.array([-1.0, 0.0, 1.0])
    ex, ey = np.meshgrid(u * half_a[0], u * half_a[1])
    keep = (ex != 0) | (ey != 0)
    local = np.stack([ex[keep], ey[keep]], axis=1)  # (8, 2)
    c, s = np.cos(ha)[:, None], np.sin(ha)[:, None]
    wx = pa[:, None, 0] + c * local[None, :, 0] - s * local[None, :, 1]
    wy = pa[:, None, 1] + s * local[None, :, 0] + c * local[None, :, 1]
    dx, dy = wx - pb[:, None, 0], wy - pb[:, None, 1]
    cb, sb = np.cos(hb)[:, None], np.sin(hb)[:, None]
    lx, ly = cb * dx + sb * dy, -sb * dx + cb * dy
    qx = np.maximum(np.abs(lx) - half_b[0], 0.0)
    qy = np.maximum(np.abs(ly) - half_b[1], 0.0)
    out: NDArray[np.float64] = np.hypot(qx, qy).min(axis=1)
    return out


def least_shift(in_way: Callable[[float], bool], start: float, until: float) -> float:
    """The least delay [s] (in :data:`LAG_STEP` steps) of a motion that starts at ``start``
    [s] for which ``in_way(delay)`` is false; at worst the one that starts it at ``until``."""
    shift = 0.0
    while in_way(shift) and start + shift < until:
        shift += LAG_STEP
    return shift


def shift_s(first: Motion, second: Motion, near: Zone | None = None) -> float:
    """The least delay [s] of ``second`` (its motion shifted as a whole) that lets ``first``
    pass: at worst until ``first`` stops."""

    def in_way(shift: float) -> bool:
        return meets(first, second, shift, near) is not None

    return least_shift(in_way, second.t0, first.t1)
