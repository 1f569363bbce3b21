"""bench reliability: an episode whose fault is recoverable reaches its goal."""

from __future__ import annotations

import pytest

from planner.bench.sim.reliability import draw, run_episode


@pytest.mark.sim
def test_a_detection_missed_at_the_pr2s_pick_is_recovered() -> None:
    # seed 7: the PR2's camera misses box1 at its pick on factory_small (an injected, passing
    # miss): the recovery scan finds it and the replan picks it, by the same robot if need be
    assert draw(7) == ("factory_small", "full rotor box on assembly table", "detection_miss@pick")
    episode = run_episode(7)
    assert episode.ok, episode.message
    assert episode.replans >= 1
    assert (episode.lost, episode.duplicated) == (0, 0)
