"""Random goals on random layouts in the physics, behind `skillplan bench layouts`.

One job per layout seed: draw a layout (:mod:`scenarios.layouts`; a layout its checks reject is
counted as rejected, not run), draw a goal of one or two "part on table" clauses among the parts
and tables that the geometric check before planning (reach, IK and a way to drive there,
planner.execution.feasibility) gives to one robot (a layout with none is rejected too), run it on the
sim backend with the executor (monitoring, recovery, replanning), and audit the *truth*: every
object must, in the physics, rest on a surface or be held by a gripper (else it is lost), and the
belief must have it where the physics has it (else it is duplicated: believed in one place while
it is in another). Every failure is classified by its cause.
"""

from __future__ import annotations

import csv
import random
import statistics
import time
from collections import Counter
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

FIELDS = (
    "seed",
    "accepted",
    "layout",
    "goal",
    "ok",
    "status",
    "cause",
    "replans",
    "steps",
    "lost",
    "duplicated",
    "sim_s",
    "wall_s",
    "message",
)


@dataclass(frozen=True)
class LayoutJob:
    seed: int
    accepted: bool
    layout: str  # the layout's summary, or why it was rejected
    goal: str
    ok: bool
    status: str  # succeeded / unreachable / failed / rejected / crashed
    cause: str  # "" when ok; else the failure's cause (skill and step, or planner)
    replans: int
    steps: int
    lost: int
    duplicated: int
    sim_s: float
    wall_s: float
    message: str


def run_job(seed: int, out_dir: str | None = None, concurrency: str = "parallel") -> LayoutJob:
    """One layout, its robots dispatched with ``concurrency`` ("parallel", as `skillplan run`
    does by default, or "sequential"); a crash is this job's result (cause ``crash: ...``), not
    the run's end."""
    try:
        return _job(seed, out_dir, concurrency)
    except Exception as e:  # a crash is a result of this benchmark
        msg = f"{type(e).__name__}: {e}"
        return LayoutJob(seed, True, "", "", False, "crashed", f"crash: {type(e).__name__}",
                         0, 0, 0, 0, 0.0, 0.0, msg)  # fmt: skip


def _job(seed: int, out_dir: str | None, concurrency: str) -> LayoutJob:
    from domain.goals.parse import parse_goal
    from planner.execution.backends import BackendOptions, make_backend
    from planner.execution.dispatch import CONCURRENCY
    from planner.execution.executor import Executor
    from planner.execution.session import MODELS, SKILL_PROFILES
    from scenarios.layouts import Rejected, goals, random_layout, to_toml
    from skills.faults import FaultPlan

    try:
        layout = random_layout(seed, MODELS)
    except Rejected as e:
        return LayoutJob(seed, False, str(e), "", False, "rejected", "rejected layout",
                         0, 0, 0, 0, 0.0, 0.0, str(e))  # fmt: skip
    if out_dir is not None:
        Path(out_dir, f"layout-{seed}.toml").write_text(to_toml(layout), encoding="utf-8")
    rng = random.Random(seed)
    world = layout.world.copy()
    backend = make_backend("sim", world.copy(), SKILL_PROFILES, BackendOptions(FaultPlan(), seed))
    text = " and ".join(goals(layout, rng, rng.choice((1, 2)), one_robot_feasible(world, backend)))
    if not text:
        why = "no part that one robot can both pick and place on another table (the reach, sight, IK and drive check)"
        return LayoutJob(seed, False, f"{layout.summary}: {why}", "", False, "rejected",
                         "rejected layout", 0, 0, 0, 0, 0.0, 0.0, why)  # fmt: skip
    start = time.perf_counter()
    mode = next(c for c in CONCURRENCY if c == concurrency)
    executor = Executor(world, backend, SKILL_PROFILES, seed=seed, concurrency=mode)
    result = executor.run(parse_goal(text, world))
    wall = time.perf_counter() - start
    lost, dup = audit(world, backend)
    cause = "" if result.ok else failure_cause(result)
    if result.ok and (lost or dup):
        cause = "objects lost or duplicated"
    return LayoutJob(
        seed,
        True,
        layout.summary,
        text,
        result.ok and not (lost or dup),
        result.status.value,
        cause,
        result.replans,
        len(result.steps),
        lost,
        dup,
        backend.sim_time(),
        wall,
        result.message,
    )


def one_robot_feasible(world: Any, backend: Any) -> Any:
    """(object, table) -> whether some robot may both pick the object and place it on the
    table, by the geometric check the executor runs before planning (reach, sight, IK and a way
    to drive there). One robot: a goal that needs a hand-over between two robots (through a table
    both reach) is not drawn."""
    from planner.execution.feasibility import Feasibility
    from planner.execution.session import SKILL_PROFILES

    probe = world.copy()
    robots = sorted(probe.robots)
    Feasibility(SKILL_PROFILES, backend.reach_ik, backend.sight).apply(probe, robots)

    def ok(obj: str, table: str) -> bool:
        return any(
            (r, obj) not in probe.out_of_reach and (r, table) not in probe.cannot_place
            for r in robots
        )

    return ok


def failure_cause(result: Any) -> str:
    """The cause of a failed run: the last failed step (skill: step or condition), or the
    planner's verdict when no step failed."""
    failed = [s.result for s in result.steps if not s.result.ok]
    if not failed:
        return f"{result.status.value}: {result.message.split(';')[0]}"
    last = failed[-1]
    what = last.failed_step or ", ".join(c.name for c in last.failed_conditions) or "?"
    return f"{last.call.skill}: {what}"


def audit(world: Any, backend: Any) -> tuple[int, int]:
    """(lost, duplicated) objects, counted from the physics (the truth)."""
    from domain.world.entities import InGripper, OnSurface
    from robots.sim.disturbances import resting

    scene, layout = backend.scene, backend.layout
    held = {rid: p.gripper_state().holding for rid, p in backend.prims.items()}
    lost = dup = 0
    for oid in layout.objects:
        rest = resting(layout, scene, oid)
        holder = _holder(backend, oid) if rest is None else None
        if rest is None and holder is None:
            lost += 1
        loc = world.objects[oid].location if oid in world.objects else None
        if (isinstance(loc, OnSurface) and (rest is None or rest[0] != loc.surface)) or (
            isinstance(loc, InGripper) and (holder != loc.robot or not held[loc.robot])
        ):
            dup += 1
    return lost, dup + abs(len(world.objects) - len(layout.objects))


def _holder(backend: Any, oid: str) -> str | None:
    """The robot whose closed gripper has the object between its fingers, in the physics."""
    pose = backend.scene.object_pose(oid)
    for rid, prims in backend.prims.items():
        if prims.gripper_state().holding and prims.tool_pose().distance(pose) < 0.12:
            return str(rid)
    return None


def passed(jobs: Sequence[LayoutJob]) -> bool:
    """The targets: >= 95% of accepted layouts' goals reached, nothing lost or duplicated."""
    good = [j for j in jobs if j.accepted]
    rate = sum(j.ok for j in good) / max(1, len(good))
    return rate >= 0.95 and all(j.lost == 0 and j.duplicated == 0 for j in jobs)


def format_table(jobs: Sequence[LayoutJob]) -> str:
    acc = [j for j in jobs if j.accepted]
    ok = sum(j.ok for j in acc)
    lines = [
        f"{'layouts':>7} {'accepted':>8} {'goals reached':>14} {'rate':>6} {'replans/goal':>12} "
        f"{'lost':>5} {'dup':>4} {'sim/goal [s]':>12} {'wall/goal [s]':>13}"
    ]
    med = lambda xs: statistics.median(xs) if xs else 0.0  # noqa: E731
    lines.append(
        f"{len(jobs):>7} {len(acc):>8} {ok:>7}/{len(acc):<6} {ok / max(1, len(acc)):>6.1%} "
        f"{statistics.mean(j.replans for j in acc) if acc else 0:>12.2f} "
        f"{sum(j.lost for j in jobs):>5} {sum(j.duplicated for j in jobs):>4} "
        f"{med([j.sim_s for j in acc]):>12.1f} {med([j.wall_s for j in acc]):>13.1f}"
    )
    by_robots = Counter(j.layout.split(", ")[1].split(" (")[0] for j in acc if ", " in j.layout)
    if by_robots:
        parts = []
        for robots in sorted(by_robots):
            sub = [j for j in acc if f", {robots} (" in j.layout]
            parts.append(f"{robots}: {sum(j.ok for j in sub)}/{len(sub)}")
        lines.append("by robots: " + ", ".join(parts))
    causes = Counter(j.cause for j in jobs if not j.ok)
    if causes:
        lines += ["", f"{'failures by cause':<60} {'count':>5}"]
        lines += [f"{c:<60} {n:>5}" for c, n in causes.most_common()]
        lines += ["", "failed goals:"] + [
            f"  seed {j.seed} '{j.goal}' ({j.layout}): {j.cause}: {j.message}"
            for j in jobs
            if not j.ok
        ]
    lines.append(
        "targets: >= 95% of the goals on accepted layouts reached; 0 lost, 0 duplicated "
        "(counted in the physics)"
    )
    return "\n".join(lines)


def write_csv(jobs: Sequence[LayoutJob], path: Path) -> None:
    with path.open("w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS)
        w.writeheader()
        for j in jobs:
            w.writerow(
                {k: (round(v, 3) if isinstance(v, float) else v) for k, v in asdict(j).items()}
            )
