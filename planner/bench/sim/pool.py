"""Seeded episodes in worker processes (spawned: each has its own MuJoCo and planner state)."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from typing import TypeVar

T = TypeVar("T")


def in_processes(
    fn: Callable[..., T], args: Iterable[tuple[object, ...]], jobs: int
) -> Iterator[T]:
    """``fn(*a)`` for every ``a`` in ``args``, in order, on ``jobs`` worker processes."""
    columns = list(zip(*args, strict=True))
    if not columns:
        return
    with ProcessPoolExecutor(max_workers=max(1, jobs), mp_context=get_context("spawn")) as pool:
        yield from pool.map(fn, *columns)
