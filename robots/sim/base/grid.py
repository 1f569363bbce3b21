"""The route graph of the floor map and its A* search, laid out as arrays.

The graph is the one :mod:`robots.sim.base.map` describes (8-connected free cells, weights of
length times the clearance penalty), and the search is networkx's ``astar_path`` on it, step for
step: the nodes in the order networkx keeps them (as first seen at an end of an edge, the edges
added cell by cell in row-major order, four directions each), each node's neighbours in the
order its edges were added, the same weights, heuristic and tie-breaking counter. So a search
finds the path networkx finds, without building a networkx graph (a fifth of a second on a
hall's floor) or its dictionaries per step.
"""

from __future__ import annotations

import heapq
import itertools
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

STEPS = ((1, 0), (0, 1), (1, 1), (1, -1))  # the edges added from each cell, in this order


@dataclass(frozen=True, eq=False)
class Grid:
    """Nodes (free cells with a free neighbour) and their edges. ``cells`` (n, 2): each node's
    cell (i, j) in node order; ``start``/``ends``/``weights``: each node's neighbours (node
    ids) and edge weights [m] from ``start[u]`` to ``start[u + 1]``; ``res``: cell side [m].
    Shared (cached): not to be changed."""

    res: float
    cells: NDArray[np.int64]
    start: list[int]
    ends: list[int]
    weights: list[float]
    ci: list[int]  # cells[:, 0] as Python ints (the search's heuristic)
    cj: list[int]


def build(free: NDArray[np.bool_], penalty: NDArray[np.float64], res: float) -> Grid:
    """The graph of the cells ``free`` (nx, ny): an edge between every two 8-neighbours, of
    weight ``res`` * step length * the mean of their ``penalty`` (nx, ny)."""
    nx_, ny_ = free.shape
    flat_pen = penalty.ravel()
    us, vs, ws, ks = [], [], [], []
    for step, (di, dj) in enumerate(STEPS):
        i, j = np.nonzero(free)
        a, b = i + di, j + dj
        ok = (a >= 0) & (a < nx_) & (b >= 0) & (b < ny_)
        i, j, a, b = i[ok], j[ok], a[ok], b[ok]
        ok = free[a, b]
        u, v = i[ok] * ny_ + j[ok], a[ok] * ny_ + b[ok]
        us.append(u)
        vs.append(v)
        ws.append(res * math.hypot(di, dj) * 0.5 * (flat_pen[u] + flat_pen[v]))
        ks.append(np.full(len(u), step))
    u, v, w, by = (np.concatenate(x) for x in (us, vs, ws, ks))
    order = np.lexsort((by, u))  # the order the edges were added: cell by cell, step by step
    u, v, w = u[order], v[order], w[order]
    seen, first = np.unique(np.stack([u, v], axis=1).ravel(), return_index=True)
    nodes = seen[np.argsort(first)]  # flat cell indices, as first seen at an end of an edge
    node_of = np.full(nx_ * ny_, -1, dtype=np.int64)
    node_of[nodes] = np.arange(len(nodes))
    src = np.concatenate([node_of[u], node_of[v]])
    dst = np.concatenate([node_of[v], node_of[u]])
    added = np.concatenate([np.arange(len(u)), np.arange(len(u))])
    arcs = np.lexsort((added, src))  # each node's neighbours in the order its edges came
    counts = np.bincount(src, minlength=len(nodes))
    cells = np.stack([nodes // ny_, nodes % ny_], axis=1).astype(np.int64)
    return Grid(
        res,
        cells,
        np.concatenate([[0], np.cumsum(counts)]).tolist(),
        dst[arcs].tolist(),
        np.concatenate([w, w])[arcs].tolist(),
        cells[:, 0].tolist(),
        cells[:, 1].tolist(),
    )


def nearest(grid: Grid, xy: NDArray[np.float64]) -> int | None:
    """The node nearest to point ``xy`` [m] (the first in node order of the nearest), if
    within 3 cells; None otherwise."""
    nodes, res = grid.cells, grid.res
    if not len(nodes):
        return None
    d = np.hypot((nodes[:, 0] + 0.5) * res - xy[0], (nodes[:, 1] + 0.5) * res - xy[1])
    k = int(np.argmin(d))
    return k if d[k] <= 3 * res else None


def astar(grid: Grid, source: int, target: int) -> list[int] | None:
    """The nodes of a shortest path from ``source`` to ``target`` (networkx's ``astar_path``
    with the Euclidean heuristic ``res`` * cell distance), or None when there is none."""
    start, ends, weights, ci, cj, res = (
        grid.start, grid.ends, grid.weights, grid.ci, grid.cj, grid.res
    )  # fmt: skip
    ti, tj = ci[target], cj[target]
    push, pop, hypot = heapq.heappush, heapq.heappop, math.hypot
    c = itertools.count()
    queue: list[tuple[float, int, int, float, int | None]] = [(0, next(c), source, 0, None)]
    enqueued: dict[int, tuple[float, float]] = {}
    explored: dict[int, int | None] = {}
    queued_as = enqueued.get
    while queue:
        _, __, node, dist, parent = pop(queue)
        if node == target:
            return _path(explored, node, parent)
        if node in explored:
            if explored[node] is None:  # the source
                continue
            if enqueued[node][0] < dist:  # a better way to it was queued after this one
                continue
        explored[node] = parent
        a, b = start[node], start[node + 1]
        for other, w in zip(ends[a:b], weights[a:b], strict=True):
            cost = dist + w
            hit = queued_as(other)
            if hit is not None:
                if hit[0] <= cost:
                    continue
                h = hit[1]
            else:
                h = res * hypot(ci[other] - ti, cj[other] - tj)
            enqueued[other] = cost, h
            push(queue, (cost + h, next(c), other, cost, node))
    return None


def _path(explored: dict[int, int | None], node: int, parent: int | None) -> list[int]:
    path = [node]
    while parent is not None:
        path.append(parent)
        parent = explored[parent]
    path.reverse()
    return path
