"""The `sim` mark is kept true: a test that steps MuJoCo physics in this process without the mark
fails (`pytest -m "not sim"` must stay free of physics)."""

from __future__ import annotations

from collections.abc import Generator
from typing import Any

import pytest

try:
    import mujoco
except ImportError:  # the symbolic tests run without it
    mujoco = None


@pytest.hookimpl(wrapper=True)
def pytest_runtest_call(item: pytest.Item) -> Generator[None, None, None]:
    if mujoco is None or item.get_closest_marker("sim") is not None:
        return (yield)
    steps = 0
    original = mujoco.mj_step

    def counted(*args: Any, **kwargs: Any) -> None:
        nonlocal steps
        steps += 1
        original(*args, **kwargs)

    mujoco.mj_step = counted
    try:
        result = yield
    finally:
        mujoco.mj_step = original
    if steps:
        pytest.fail(f"{item.nodeid} steps MuJoCo physics: mark it @pytest.mark.sim", pytrace=False)
    return result
