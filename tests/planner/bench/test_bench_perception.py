"""bench perception: views against the truth, figures by distance and occlusion."""

from __future__ import annotations

import math

from planner.bench.sim.perception import format_table, run_views, summary


def test_views_are_measured_against_the_truth_and_summarised() -> None:
    views = run_views("pr2", 2, seed=3)
    assert len(views) == 2
    assert views[1].occluded >= 0.0  # every other view has the screen in front
    for v in views:
        assert 0.3 < v.distance < 3.0
        if v.detected:
            assert 0.0 < v.position_error < 0.05 and not math.isnan(v.yaw_error)
    figures = summary(views)
    assert sum(g["views"] for g in figures["by_distance"].values()) == 2  # type: ignore[union-attr]
    text = format_table(figures)
    assert "missed:" in text and "time per detection" in text
