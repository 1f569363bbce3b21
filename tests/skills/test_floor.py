"""The floor map: its clearance is the distance to the nearest rectangle or floor edge, however
many points are asked at once; the cached grids are the map's own."""

from __future__ import annotations

import numpy as np

from skills import floor
from skills.floor import FloorMap, Rect


def _map(n: int, seed: int = 0) -> FloorMap:
    rng = np.random.default_rng(seed)
    rects = tuple(
        Rect(f"r{i}", *rng.uniform(0.0, 12.0, 2), rng.uniform(-3.0, 3.0), *rng.uniform(0.2, 1.5, 2))
        for i in range(n)
    )
    return FloorMap((12.0, 10.0), rects)


def _by_hand(fmap: FloorMap, pts: np.ndarray) -> np.ndarray:
    edge = np.minimum.reduce([pts[:, 0], pts[:, 1], 12.0 - pts[:, 0], 10.0 - pts[:, 1]])
    return np.minimum(edge, np.min([r.distance(pts) for r in fmap.rects], axis=0))


def test_clearance_is_the_distance_to_the_nearest_rectangle_or_edge() -> None:
    fmap = _map(20)
    pts = np.random.default_rng(1).uniform(0.0, 10.0, (7, 2))
    assert np.array_equal(fmap.clearance(pts), _by_hand(fmap, pts))
    assert fmap.clearance(pts[:1])[0] == _by_hand(fmap, pts[:1])[0]


def test_clearance_of_many_points_is_that_of_each() -> None:
    fmap = _map(20)
    pts = np.random.default_rng(2).uniform(0.0, 10.0, (floor.BROADCAST // 20 + 50, 2))
    many = fmap.clearance(pts)
    assert np.array_equal(many, _by_hand(fmap, pts))
    assert np.array_equal(many[:40], np.concatenate([fmap.clearance(p[None, :]) for p in pts[:40]]))


def test_regions_with_a_rectangle_are_those_of_the_map_that_has_it() -> None:
    fmap, extra = _map(8), Rect("x", 6.0, 5.0, 0.3, 0.4, 2.5)
    radius = 0.4
    with_it = floor.regions(fmap.with_rects([extra]), radius)
    free = floor.clearance_grid(fmap) >= radius
    there = floor.rect_grid(extra, fmap.size) >= radius
    assert np.array_equal(floor.label(free & there, radius).labels, with_it.labels)


def test_the_cells_clear_of_a_rectangle_are_those_its_full_grid_of_distances_gives() -> None:
    """rect_clear computes distances only near the rectangle: the same cells as rect_grid,
    rectangles anywhere on the floor, at its edges and off it, of any heading and disc."""
    rng = np.random.default_rng(3)
    size = (12.0, 10.0)
    for _ in range(60):
        rect = Rect(
            "r", *rng.uniform(-1.0, 13.0, 2), rng.uniform(-3.0, 3.0), *rng.uniform(0.1, 1.5, 2)
        )
        wide = float(rng.uniform(0.1, 1.0))
        assert np.array_equal(
            floor.rect_clear(rect, size, wide), floor.rect_grid(rect, size) >= wide
        )
