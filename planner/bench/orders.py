"""Orders arriving while the fleet works, behind `skillplan bench orders`.

Arrivals: a Poisson process of ``rate`` orders a minute on the fleet's simulated clock (seeded
exponential gaps). Order k moves object ``k mod n`` (the scenario's objects in turn, so orders
in hand rarely name one object twice) to a station surface other than the one the previous
order sent it to (drawn by the seed): "LABEL on SURFACE". The same arrivals run twice on fresh
fleets: ``merged`` (:class:`planner.orders.Fleet`: every arrival planned into the running
plan) and ``batch`` (each order waits until the fleet is idle and runs alone, in arrival
order). Per mode: orders done, failed, refused (at submission: contradiction, capacity, reach),
throughput (done per hour from the first arrival to the last finish), latency p50/p95
(submitted -> done), robot utilisation (busy time of the steps over robots x that span), the
wait of arrivals before their first step, and objects lost or duplicated counted from the truth
(the physics, or the symbolic backend's ground-truth world).
"""

from __future__ import annotations

import math
import random
import tempfile
import time
from collections import Counter
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from domain.world.entities import InGripper, OnSurface
from domain.world.model import World
from planner.execution.options import RunOptions
from planner.execution.session import open_session
from planner.orders import Arrival, Fleet, OrderState, open_fleet


@dataclass(frozen=True)
class ModeResult:
    mode: str
    orders: int
    done: int
    failed: int
    cancelled: int
    refused: int
    refused_by: dict[str, int]  # contradiction (with an order in hand), capacity, reach, other
    refusals: list[str]  # the messages, in arrival order
    throughput_per_h: float
    latency_p50_s: float | None
    latency_p95_s: float | None
    utilisation: float
    first_step_wait_p95_s: float | None  # arrival -> its first step [s]
    drain_idle: float  # robot time idle while running steps finished for a merge, of all
    span_s: float
    lost: int
    duplicated: int
    robot_contacts: int
    wall_s: float

    def to_json(self) -> dict[str, Any]:
        return {k: (round(v, 3) if isinstance(v, float) else v) for k, v in asdict(self).items()}


def arrivals(scenario: str, n: int, rate_per_min: float, seed: int) -> list[Arrival]:
    """``n`` orders of a Poisson process of ``rate_per_min`` (see the module doc)."""
    world = open_session(scenario).world
    rng = random.Random(seed)
    objects = sorted(world.objects)
    tables = sorted(s.id for s in world.surfaces.values() if s.station and not s.carried_by)
    last = {o: _surface_of(world, o) for o in objects}
    out, t = [], 0.0
    for k in range(n):
        if k:
            t += rng.expovariate(rate_per_min / 60.0)
        obj = objects[k % len(objects)]
        dest = rng.choice([s for s in tables if s != last[obj]])
        last[obj] = dest
        text = f"{world.objects[obj].label} on {world.surfaces[dest].label}"
        out.append(Arrival(round(t, 3), text))
    return out


def _surface_of(world: World, obj: str) -> str | None:
    where = world.objects[obj].location
    return where.surface if isinstance(where, OnSurface) else None


def run_mode(
    scenario: str,
    items: Sequence[Arrival],
    *,
    merge: bool,
    backend: str,
    seed: int,
    folder: Path,
) -> ModeResult:
    """Run ``items`` on a fresh fleet in ``folder`` and measure it."""
    t0 = time.perf_counter()
    options = RunOptions(backend=backend, seed=seed, perception="geometric")
    fleet = open_fleet(scenario, backend=backend, folder=folder, options=options, merge=merge)
    try:
        orders = fleet.run_until_idle(items)
        lost, dup = count_lost(fleet)
        rows = fleet.schedule()
        contacts = fleet.executor.dispatcher.contacts
        robots = len(fleet.rt.acting)
        drain = fleet.drain_idle_s
        refused = len(fleet.refusals)
        refused_by = dict(Counter(refusal_kind(why) for _, why in fleet.refusals))
        said = [f"{a.goal} (at {a.at_s:.0f} s): {why}" for a, why in fleet.refusals]
    finally:
        fleet.close()
    done = [o for o in orders if o.state is OrderState.DONE]
    first = min((a.at_s for a in items), default=0.0)
    end = max((o.finished_s or 0.0 for o in orders), default=first)
    span = max(end - first, 1e-9)
    lat = sorted(o.latency_s for o in done if o.latency_s is not None)
    busy = sum(_length(r) for r in rows if r["state"] != "planned")
    waits = sorted(_first_waits(orders, rows))
    return ModeResult(
        "merged" if merge else "batch",
        len(items),
        len(done),
        sum(o.state is OrderState.FAILED for o in orders),
        sum(o.state is OrderState.CANCELLED for o in orders),
        refused,
        refused_by,
        said,
        len(done) / span * 3600.0,
        _pct(lat, 50),
        _pct(lat, 95),
        busy / (robots * span),
        _pct(waits, 95),
        drain / (robots * span),
        span,
        lost,
        dup,
        contacts,
        time.perf_counter() - t0,
    )


def refusal_kind(message: str) -> str:
    """What a refusal was for, from the fleet's message: a contradiction with an order in
    hand, a surface's capacity, a robot's reach, or other."""
    if "contradicts order" in message:
        return "contradiction"
    for kind in ("capacity", "reach"):
        if f"({kind})" in message:
            return kind
    return "other"


def _length(row: dict[str, object]) -> float:
    start, end = row["start_s"], row["end_s"]
    assert isinstance(start, float | int) and isinstance(end, float | int)
    return float(end) - float(start)


def _first_waits(orders: Sequence[Any], rows: Sequence[dict[str, object]]) -> list[float]:
    starts: dict[str, float] = {}
    for r in rows:
        for oid in r["orders"]:  # type: ignore[attr-defined]
            starts[oid] = min(starts.get(oid, math.inf), float(r["start_s"]))  # type: ignore[arg-type]
    return [starts[o.id] - o.submitted_s for o in orders if o.id in starts]


def _pct(values: Sequence[float], q: float) -> float | None:
    """The ``q``-th percentile (nearest rank) of sorted ``values``; None when empty."""
    if not values:
        return None
    k = max(0, math.ceil(q / 100.0 * len(values)) - 1)
    return values[k]


def count_lost(fleet: Fleet) -> tuple[int, int]:
    """(lost, duplicated) objects, from the truth: the physics (sim) or the symbolic backend's
    ground-truth world against the belief."""
    backend = fleet.rt.backend
    belief = fleet.executor.world
    if backend.name == "sim":
        from planner.bench.sim.layouts import audit

        return audit(belief, backend)
    truth: World = backend.truth  # type: ignore[attr-defined]
    lost = sum(not isinstance(o.location, OnSurface | InGripper) for o in truth.objects.values())
    lost += len(set(belief.objects) - set(truth.objects))
    dup = sum(
        _place(truth, oid) != _place(belief, oid) for oid in truth.objects if oid in belief.objects
    )
    return lost, dup + abs(len(belief.objects) - len(truth.objects))


def _place(world: World, oid: str) -> str:
    where = world.objects[oid].location
    if isinstance(where, OnSurface):
        return where.surface
    return f"gripper:{where.robot}" if isinstance(where, InGripper) else "?"


def bench(
    scenario: str, n: int, rate_per_min: float, backend: str, seed: int, out: Path | None = None
) -> dict[str, Any]:
    """Both modes on the same arrivals; the JSON `bench orders --json` prints."""
    items = arrivals(scenario, n, rate_per_min, seed)
    base = Path(tempfile.mkdtemp(prefix="bench-orders-")) if out is None else out
    merged = run_mode(
        scenario, items, merge=True, backend=backend, seed=seed, folder=base / "merged"
    )
    batch = run_mode(
        scenario, items, merge=False, backend=backend, seed=seed, folder=base / "batch"
    )
    return summary(scenario, rate_per_min, backend, seed, merged, batch, base)


def summary(
    scenario: str,
    rate: float,
    backend: str,
    seed: int,
    merged: ModeResult,
    batch: ModeResult,
    folder: Path,
) -> dict[str, Any]:
    def ratio(a: float | None, b: float | None) -> float | None:
        return None if a is None or not b else round(a / b, 3)

    return {
        "scenario": scenario,
        "backend": backend,
        "rate_per_min": rate,
        "seed": seed,
        "orders": merged.orders,
        "done": merged.done,
        "failed": merged.failed,
        "refused": merged.refused,
        "refused_by": merged.refused_by,
        "throughput_per_h": round(merged.throughput_per_h, 2),
        "batch_throughput_per_h": round(batch.throughput_per_h, 2),
        "throughput_ratio": ratio(merged.throughput_per_h, batch.throughput_per_h),
        "latency_p50_s": merged.latency_p50_s,
        "latency_p95_s": merged.latency_p95_s,
        "batch_latency_p50_s": batch.latency_p50_s,
        "batch_latency_p95_s": batch.latency_p95_s,
        "latency_p95_ratio": ratio(merged.latency_p95_s, batch.latency_p95_s),
        "utilisation": round(merged.utilisation, 3),
        "batch_utilisation": round(batch.utilisation, 3),
        "drain_idle": round(merged.drain_idle, 3),
        "lost": merged.lost + batch.lost,
        "duplicated": merged.duplicated + batch.duplicated,
        "robot_contacts": merged.robot_contacts + batch.robot_contacts,
        "merged": merged.to_json(),
        "batch": batch.to_json(),
        "run_dirs": str(folder),
    }


def format_table(s: dict[str, Any]) -> str:
    """The two modes side by side, with the ratios."""
    keys = (
        "done", "failed", "refused", "throughput_per_h", "latency_p50_s", "latency_p95_s",
        "utilisation", "first_step_wait_p95_s", "drain_idle", "span_s", "lost", "duplicated",
        "robot_contacts", "wall_s",
    )  # fmt: skip
    lines = [
        f"bench orders: {s['scenario']}, {s['orders']} orders at {s['rate_per_min']}/min,"
        f" {s['backend']}, seed {s['seed']}",
        f"{'':24}{'merged':>12}{'batch':>12}",
    ]
    for k in keys:
        a, b = s["merged"][k], s["batch"][k]
        lines.append(f"{k:24}{_cell(a):>12}{_cell(b):>12}")
    lines.append(
        f"throughput merged/batch {s['throughput_ratio']}, latency p95 merged/batch"
        f" {s['latency_p95_ratio']}"
    )
    return "\n".join(lines)


def _cell(v: object) -> str:
    if v is None:
        return "-"
    return f"{v:.2f}" if isinstance(v, float) else str(v)
