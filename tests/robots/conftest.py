"""Fixtures for the robots tests."""

from __future__ import annotations

import pytest
from worlds import two_robot_world

from domain.world.model import World


@pytest.fixture
def world() -> World:
    """A fresh world with both robots (see tests/robots/worlds.py)."""
    return two_robot_world()
