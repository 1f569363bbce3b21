"""The duration figures a physics run measured: each robot model's ``SkillDurations`` figures
(robots/profiles.py) as the run's steps took them.

A step whose duration model rests on one measured figure (a pick from a table on ``pick_s``, a
drive from a station on ``drive_extra_s`` on top of its route estimate, ...) measures that
figure as the figure plus the time the step took beyond its model: the figure the model would
have needed to time the step exactly. Which figure a call rests on is found by asking its model
again with each of the skill's figures one second longer (``Skill.figures``); a call resting on
none or on more than one (a park: ``leave_s`` and ``drive_extra_s``) measures none. The table
gives, per robot model and figure, the profile's value against the mean and the median of the
calls: plans add durations along each robot's chain, so the mean of a skewed figure is what
keeps a makespan's estimate unbiased, the median what a single call most often takes.
"""

from __future__ import annotations

import statistics
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from domain.world.model import World
    from planner.execution.executor import RunResult
    from skills.durations import RouteModel, SkillDurations
    from skills.profile import RobotProfile
    from skills.results import SkillCall

Sample = tuple[str, str, float]  # robot model, figure, measured seconds [s]
PROBE_S = 1.0  # [s] a figure is lengthened by this to see whether a call's model rests on it


def resolved(d: SkillDurations) -> SkillDurations:
    """``d`` with every figure left unmeasured (None) set to the figure it is taken as, so
    that lengthening one figure lengthens only the calls that rest on it."""
    from skills.durations import FIGURES

    for name in FIGURES:
        d = d.with_figure(name, d.figure(name))
    return d


def samples(
    world: World,
    run: RunResult,
    routes: RouteModel,
    profiles: Mapping[str, RobotProfile],
) -> list[Sample]:
    """The figures measured by the succeeded steps of ``run`` from ``world`` (the world its
    first plan started from), with the robot ``profiles`` (by model name) it was planned with."""
    from planner.planning.costs import Durations
    from skills.library import SKILLS

    base = {m: replace(p, durations=resolved(p.durations)) for m, p in profiles.items()}
    timed = Durations(world, routes, base)
    out: list[Sample] = []
    for step in run.steps:
        call = step.result.call
        skill = SKILLS.get(call.skill)
        robot = str(call.binding.get("robot", ""))
        if step.start_s is None or step.end_s is None or skill is None or not step.result.ok:
            continue
        if robot not in world.robots:
            continue
        model = world.robot(robot).model
        if model not in base:
            continue
        modelled = timed.of(call.skill, call.binding)
        figure = _rests_on(world, routes, base, model, skill.figures, call, modelled)
        if figure is not None:
            value = base[model].durations.figure(figure)
            out.append((model, figure, value + (step.end_s - step.start_s) - modelled))
    return out


def _rests_on(
    world: World,
    routes: RouteModel,
    base: Mapping[str, RobotProfile],
    model: str,
    figures: Iterable[str],
    call: SkillCall,
    modelled: float,
) -> str | None:
    from planner.planning.costs import Durations

    on: list[str] = []
    prof = base[model]
    for name in figures:
        longer = prof.durations.with_figure(name, prof.durations.figure(name) + PROBE_S)
        probe = Durations(world, routes, {**base, model: replace(prof, durations=longer)})
        seconds = probe.of(call.skill, call.binding)
        if abs(seconds - modelled - PROBE_S) < 1e-6:
            on.append(name)
        elif abs(seconds - modelled) > 1e-6:
            return None  # the call rests on the figure, but not one to one
    return on[0] if len(on) == 1 else None


def format_figures(measured: Sequence[Sample], profiles: Mapping[str, RobotProfile]) -> list[str]:
    """Per robot model and figure: the profile's value, the calls, their mean and median."""
    from skills.durations import FIGURES

    per: dict[tuple[str, str], list[float]] = {}
    for model, figure, seconds in measured:
        per.setdefault((model, figure), []).append(seconds)
    lines = [
        f"{'robot model':<14} {'figure':<17} {'profile [s]':>11} {'calls':>5} "
        f"{'mean [s]':>8} {'median [s]':>10}"
    ]
    for (model, figure), xs in sorted(
        per.items(), key=lambda kv: (kv[0][0], FIGURES.index(kv[0][1]))
    ):
        value = profiles[model].durations.figure(figure)
        lines.append(
            f"{model:<14} {figure:<17} {value:>11.2f} {len(xs):>5} {statistics.mean(xs):>8.2f} "
            f"{statistics.median(xs):>10.2f}"
        )
    return lines
