"""Fixtures for the robots tests."""

from __future__ import annotations

import pytest

from domain.world import World
from tests.robots.worlds import two_robot_world


@pytest.fixture
def world() -> World:
    """A fresh world with both robots (see tests/robots/worlds.py)."""
    return two_robot_world()
