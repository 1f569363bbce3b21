"""Fault specs: by name and step or skill; errors name the bad part and the valid ones."""

from __future__ import annotations

import pytest

from domain.errors import BadInputError
from skills.faults import FAULTS, parse_faults


def test_parses_step_and_skill_triggers() -> None:
    plan = parse_faults("grasp_slip@2,object_displaced@pick")
    assert [(f.kind, f.step, f.skill) for f in plan.faults] == [
        ("grasp_slip", 2, None),
        ("object_displaced", None, "pick"),
    ]


def test_a_fault_fires_at_the_first_applicable_step_at_or_after_its_step() -> None:
    (fault,) = parse_faults("grasp_slip@2").faults
    assert not fault.due(1, "pick")
    assert not fault.due(2, "drive_to_station")
    assert fault.due(3, "pick")


def test_untriggered_faults_draw_their_step_from_the_seed() -> None:
    first = parse_faults("grasp_slip", seed=7).faults[0].step
    assert first == parse_faults("grasp_slip", seed=7).faults[0].step
    assert first is not None and 1 <= first <= 6


def test_unknown_kind_lists_the_known_ones() -> None:
    with pytest.raises(BadInputError) as e:
        parse_faults("gravity_off@2")
    assert "gravity_off" in str(e.value)
    assert all(kind in str(e.value) for kind in FAULTS)


def test_bad_trigger_says_what_is_accepted() -> None:
    with pytest.raises(BadInputError, match="step number >= 1 or a skill name"):
        parse_faults("grasp_slip@soon")
