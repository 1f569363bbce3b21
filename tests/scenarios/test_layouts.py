"""Random layouts: within the stated ranges, accepted by the load-time checks, written as
scenario files that load back to the same layout."""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from domain.world.entities import OnSurface
from planner.execution.session import MODELS
from scenarios.layouts import HEIGHTS, goals, random_layout, to_toml
from scenarios.loader import load_world


@pytest.mark.parametrize("seed", range(8))
def test_layouts_are_in_range_and_round_trip(tmp_path: Path, seed: int) -> None:
    layout = random_layout(seed, MODELS)
    w = layout.world
    assert 2 <= len(w.stations) <= 6
    tables = [s for s in w.surfaces.values() if s.carried_by is None]
    assert all(HEIGHTS[0] <= s.height <= HEIGHTS[1] for s in tables)
    models = [r.model for r in w.robots.values()]
    assert 1 <= len(models) <= 3 and (len(models) == 1 or set(models) == {"pr2", "little_helper"})
    assert all(max(o.size[:2]) <= 0.14 and min(o.size[:2]) <= 0.075 for o in w.objects.values())
    path = tmp_path / "layout.toml"
    path.write_text(to_toml(layout))
    again = load_world(path, MODELS)  # the load-time checks pass
    for oid in w.objects:
        assert again.object_pose(oid).distance(w.object_pose(oid)) < 1e-5
    text = goals(layout, random.Random(seed), 2)
    assert 1 <= len(text) <= 2
    for g in text:
        part, table = g.split(" on ")
        loc = w.object(part).location
        assert isinstance(loc, OnSurface) and w.surface(loc.surface).label != table
