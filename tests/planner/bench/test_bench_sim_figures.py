"""The duration figures a run measured (planner/bench/sim/figures.py): a step that takes its
modelled time measures its figure as the profile has it, a step that takes longer measures its
figure that much longer, and a call resting on two figures (a park) measures neither."""

from __future__ import annotations

from dataclasses import replace

import pytest

from domain.predicates import OFF_STATION
from domain.world.model import World
from planner.bench.sim.figures import format_figures, samples
from planner.execution.executor import RunResult, StepRecord
from planner.execution.session import ROUTES, SKILL_PROFILES, open_session
from skills.results import Outcome, SkillCall, SkillResult


@pytest.fixture(scope="module")
def run() -> tuple[World, RunResult]:
    session = open_session("factory_small")
    world = session.world.copy()
    result = session.run("rotor_box on packing_table", backend="symbolic")
    assert result.ok, result.message
    return world, result


def test_steps_taking_their_modelled_time_measure_the_profiles_figures(
    run: tuple[World, RunResult],
) -> None:
    world, result = run
    measured = samples(world, result, ROUTES, SKILL_PROFILES)
    assert [(m, f) for m, f, _ in measured] == [
        ("pr2", "start_extra_s"),
        ("pr2", "pick_s"),
        ("pr2", "drive_extra_s"),
        ("pr2", "place_s"),
    ]
    for model, figure, seconds in measured:
        assert seconds == pytest.approx(SKILL_PROFILES[model].durations.figure(figure))


def test_a_step_taking_longer_measures_its_figure_that_much_longer(
    run: tuple[World, RunResult],
) -> None:
    world, result = run
    steps = list(result.steps)
    pick = next(k for k, s in enumerate(steps) if s.result.call.skill == "pick")
    assert steps[pick].end_s is not None
    steps[pick] = replace(steps[pick], end_s=steps[pick].end_s + 2.0)
    measured = samples(world, replace(result, steps=tuple(steps)), ROUTES, SKILL_PROFILES)
    figures = {f: s for _, f, s in measured}
    assert figures["pick_s"] == pytest.approx(SKILL_PROFILES["pr2"].durations.pick_s + 2.0)
    assert figures["place_s"] == pytest.approx(SKILL_PROFILES["pr2"].durations.place_s)
    table = "\n".join(format_figures(measured, SKILL_PROFILES))
    assert "pick_s" in table and "mean [s]" in table


def test_a_park_rests_on_two_figures_and_a_failed_step_on_none(
    run: tuple[World, RunResult],
) -> None:
    world, result = run
    park = SkillCall.make(
        "drive_to_station", "park", {"robot": "pr2", "station": OFF_STATION, "origin": "packing"}
    )
    failed = replace(result.steps[1].result, outcome=Outcome.EXECUTION_FAILED)
    steps = (
        StepRecord(1, 0, SkillResult(park, Outcome.SUCCEEDED), 0.0, 12.0),
        StepRecord(2, 0, failed, 12.0, 30.0),
    )
    assert samples(world, replace(result, steps=steps), ROUTES, SKILL_PROFILES) == []
