"""The route graph as arrays: the same graph and the same A* path as networkx builds and finds
(the reference below builds the graph edge by edge, as navigation did), on random floors."""

from __future__ import annotations

import itertools
import math

import networkx as nx
import numpy as np
import pytest

from domain.world.pose import Pose
from robots.sim.base import grid
from robots.sim.base import map as nav_map
from skills.floor import FloorMap, Rect

RES = 0.1


def _reference(free: np.ndarray, penalty: np.ndarray) -> nx.Graph:
    g: nx.Graph = nx.Graph()
    for i, j in zip(*np.nonzero(free), strict=True):
        for di, dj in grid.STEPS:
            a, b = i + di, j + dj
            if 0 <= a < free.shape[0] and 0 <= b < free.shape[1] and free[a, b]:
                w = RES * math.hypot(di, dj) * 0.5 * (penalty[i, j] + penalty[a, b])
                g.add_edge((int(i), int(j)), (int(a), int(b)), weight=w)
    return g


def _floor(seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    rects = tuple(
        Rect(f"r{k}", *rng.uniform(0.0, 6.0, 2), rng.uniform(-3, 3), *rng.uniform(0.1, 0.8, 2))
        for k in range(int(rng.integers(3, 25)))
    )
    fmap = FloorMap((6.0, 5.0), rects)
    cells = (np.arange(60) + 0.5) * RES, (np.arange(50) + 0.5) * RES
    gx, gy = np.meshgrid(*cells, indexing="ij")
    clear = fmap.clearance(np.stack([gx.ravel(), gy.ravel()], axis=1)).reshape(60, 50)
    radius = float(rng.uniform(0.2, 0.45))
    return clear >= radius, 1.0 + np.clip((radius + 0.3 - clear) / 0.3, 0.0, 1.0)


@pytest.mark.parametrize("seed", range(6))
def test_the_graph_has_networkx_nodes_neighbours_and_weights_in_its_order(seed: int) -> None:
    free, penalty = _floor(seed)
    ref, g = _reference(free, penalty), grid.build(free, penalty, RES)
    assert [tuple(c) for c in g.cells.tolist()] == list(ref.nodes)
    for n, cell in enumerate(ref.nodes):
        mine = [(tuple(g.cells[g.ends[e]].tolist()), g.weights[e]) for e in range(g.start[n], g.start[n + 1])]  # fmt: skip
        assert mine == [(v, d["weight"]) for v, d in ref[cell].items()]


@pytest.mark.parametrize("seed", range(6))
def test_a_search_finds_the_path_networkx_finds(seed: int) -> None:
    free, penalty = _floor(seed)
    ref, g = _reference(free, penalty), grid.build(free, penalty, RES)
    rng = np.random.default_rng(100 + seed)
    nodes = list(ref.nodes)

    def h(u: tuple[int, int], v: tuple[int, int]) -> float:
        return RES * math.hypot(u[0] - v[0], u[1] - v[1])

    for _ in range(15):
        a, b = (int(k) for k in rng.integers(0, len(nodes), 2))
        try:
            expected = nx.astar_path(ref, nodes[a], nodes[b], heuristic=h, weight="weight")
        except nx.NetworkXNoPath:
            expected = None
        found = grid.astar(g, a, b)
        assert (None if found is None else [nodes[n] for n in found]) == expected


def test_a_route_goes_round_a_wall_with_its_clearance() -> None:
    fmap = FloorMap((8.0, 6.0), (Rect("wall", 4.0, 2.0, 0.0, 0.1, 2.0),))
    a, b = (Pose.from_xyz_yaw(x, 1.0, 0.0, 0.0) for x in (2.0, 6.0))
    route = nav_map.plan_route(fmap, a, b, 0.4)
    assert route is not None and len(route) >= 3
    assert np.allclose(route[0], a.t[:2]) and np.allclose(route[-1], b.t[:2])
    for p, q in itertools.pairwise(route):
        assert nav_map.segment_free(fmap, p, q, 0.4 * 0.98)
    assert max(p[1] for p in route) >= 4.0 + 0.4 - 0.1  # over the top of the wall


def test_no_route_to_a_floor_cut_in_two() -> None:
    fmap = FloorMap((8.0, 6.0), (Rect("wall", 4.0, 3.0, 0.0, 0.1, 3.0),))
    a, b = (Pose.from_xyz_yaw(x, 1.0, 0.0, 0.0) for x in (2.0, 6.0))
    assert nav_map.plan_route(fmap, a, b, 0.4) is None
