"""Navigation's transitions: a robot in the way is waited for, then driven round (within the
budget); a way that clears lets the route go on; a shorter way is taken on the way, and so is a
way round the way of a robot coming head on (within the budget, else it is waited for); the legs
done, the base settles and is done; anything that halts the base ends the navigation."""

from __future__ import annotations

import itertools

import pytest

from domain.errors import SkillplanError
from robots.sim.base.phases import Event, Limits, Phase, Used, transition

LIMITS = Limits(waits=4, reroutes=2, shortcuts=4, retries=2, sidesteps=2)
NONE_USED = Used()


def _run(phase: Phase, *events: Event, used: Used = NONE_USED) -> tuple[list[Phase], Used]:
    """The phases after each of ``events``, from ``phase``, and the budget used at the end."""
    out = []
    for event in events:
        phase, used = transition(phase, event, used, LIMITS)
        out.append(phase)
    return out, used


def test_a_robot_in_the_way_is_waited_for_then_driven_round_when_it_stays() -> None:
    phases, used = _run(Phase.DRIVE, Event.ROBOT_IN_WAY, Event.STANDS_STILL, Event.ROUTE_FOUND)
    assert phases == [Phase.WAIT, Phase.REROUTE, Phase.DRIVE]
    assert used == Used(reroutes=1)


def test_a_wait_that_runs_out_reroutes_as_well() -> None:
    phases, _ = _run(Phase.DRIVE, Event.ROBOT_IN_WAY, Event.WAIT_OVER)
    assert phases == [Phase.WAIT, Phase.REROUTE]


def test_the_route_goes_on_once_the_way_ahead_clears() -> None:
    phases, used = _run(Phase.DRIVE, Event.ROBOT_IN_WAY, Event.WAY_CLEAR)
    assert phases == [Phase.WAIT, Phase.DRIVE]
    assert used == Used(waits=1)


def test_after_the_last_wait_that_cleared_a_robot_in_the_way_is_driven_round_at_once() -> None:
    phases, _ = _run(Phase.DRIVE, Event.ROBOT_IN_WAY, used=Used(waits=LIMITS.waits))
    assert phases == [Phase.REROUTE]


def test_after_the_last_reroute_a_robot_that_stays_in_the_way_fails_the_navigation() -> None:
    spent = Used(reroutes=LIMITS.reroutes)
    assert _run(Phase.WAIT, Event.STANDS_STILL, used=spent)[0] == [Phase.FAILED]
    spent = Used(waits=LIMITS.waits, reroutes=LIMITS.reroutes)
    assert _run(Phase.DRIVE, Event.ROBOT_IN_WAY, used=spent)[0] == [Phase.FAILED]


def test_a_way_round_the_way_of_a_robot_coming_head_on_is_taken_on_the_move() -> None:
    phases, used = _run(Phase.DRIVE, Event.SIDESTEP, Event.TAKEN)
    assert phases == [Phase.SHORTCUT, Phase.DRIVE]  # not at rest: it drives on
    assert used == Used(sidesteps=1)


def test_after_the_last_sidestep_a_robot_coming_head_on_is_waited_for() -> None:
    spent = Used(sidesteps=LIMITS.sidesteps)
    assert _run(Phase.DRIVE, Event.SIDESTEP, used=spent)[0] == [Phase.WAIT]


def test_no_route_round_it_fails_the_navigation() -> None:
    assert _run(Phase.REROUTE, Event.NO_ROUTE)[0] == [Phase.FAILED]


def test_no_route_round_it_while_others_move_waits_for_a_way() -> None:
    phases = _run(Phase.REROUTE, Event.NO_ROUTE_YET, Event.GOING_ON, Event.ROUTE_FOUND)[0]
    assert phases == [Phase.WAIT_FOR_WAY, Phase.WAIT_FOR_WAY, Phase.DRIVE]


def test_a_shorter_way_is_taken_and_driven() -> None:
    phases, used = _run(Phase.DRIVE, Event.SHORTER_WAY, Event.TAKEN)
    assert phases == [Phase.SHORTCUT, Phase.DRIVE]
    assert used == Used(shortcuts=1)


def test_no_shorter_way_is_taken_beyond_the_budget() -> None:
    with pytest.raises(SkillplanError, match="no transition from drive on shorter_way"):
        _run(Phase.DRIVE, Event.SHORTER_WAY, used=Used(shortcuts=LIMITS.shortcuts))


def test_the_legs_done_the_base_settles_and_is_done() -> None:
    phases, _ = _run(Phase.DRIVE, Event.GOING_ON, Event.LEGS_DONE, Event.GOING_ON, Event.SETTLED)
    assert phases == [Phase.DRIVE, Phase.SETTLE, Phase.SETTLE, Phase.DONE]


def test_settled_beside_the_goal_it_approaches_again_within_the_retries() -> None:
    phases, used = _run(Phase.SETTLE, Event.OFF_THE_LINE, Event.LEGS_DONE, Event.OFF_THE_LINE)
    assert phases == [Phase.DRIVE, Phase.SETTLE, Phase.DRIVE]
    assert used == Used(retries=2)
    assert _run(Phase.SETTLE, Event.OFF_THE_LINE, used=used)[0] == [Phase.DONE]


def test_waiting_for_a_way_drives_once_one_opens_and_fails_when_none_does() -> None:
    assert _run(Phase.WAIT_FOR_WAY, Event.GOING_ON, Event.ROUTE_FOUND)[0] == [
        Phase.WAIT_FOR_WAY,
        Phase.DRIVE,
    ]
    assert _run(Phase.WAIT_FOR_WAY, Event.NO_ROUTE)[0] == [Phase.FAILED]


@pytest.mark.parametrize("phase", [p for p in Phase if not p.final])
def test_a_halt_fails_the_navigation_from_any_phase(phase: Phase) -> None:
    assert _run(phase, Event.HALTED)[0] == [Phase.FAILED]


def test_the_end_stays_the_end() -> None:
    for phase in (Phase.DONE, Phase.FAILED):
        assert _run(phase, Event.FINISHED)[0] == [phase]


def test_every_pair_either_has_a_transition_or_is_refused_by_name() -> None:
    for phase, event in itertools.product(Phase, Event):
        try:
            nxt, _ = transition(phase, event, NONE_USED, LIMITS)
        except SkillplanError as exc:
            assert phase.value in str(exc) and event.value in str(exc)
        else:
            assert isinstance(nxt, Phase)


def test_waiting_rerouting_and_the_end_begin_at_rest() -> None:
    assert {p for p in Phase if p.at_rest} == {
        Phase.WAIT,
        Phase.REROUTE,
        Phase.DONE,
        Phase.FAILED,
    }


def test_of_two_robots_waiting_for_each_other_the_greater_id_waits_on() -> None:
    from robots.sim.base.obstacles import wait_for, yields_to

    scene = object()  # the waits are kept per scene
    wait_for(scene, "pr2_4", "little_helper_3")  # type: ignore[arg-type]
    assert not yields_to(scene, "pr2_4", "little_helper_3")  # type: ignore[arg-type]
    wait_for(scene, "little_helper_3", "pr2_4")  # type: ignore[arg-type]
    assert yields_to(scene, "pr2_4", "little_helper_3")  # type: ignore[arg-type]
    assert not yields_to(scene, "little_helper_3", "pr2_4")  # type: ignore[arg-type]
    wait_for(scene, "little_helper_3", None)  # type: ignore[arg-type]
    assert not yields_to(scene, "pr2_4", "little_helper_3")  # type: ignore[arg-type]
    wait_for(scene, "pr2_4", None)  # type: ignore[arg-type]
