"""Fixtures shared by the tests: the bundled scenarios opened with the real robot profiles."""

from __future__ import annotations

import pytest

from planner.execution.session import Session, open_session


@pytest.fixture
def rotor() -> Session:
    return open_session("rotor_press")


@pytest.fixture
def rotor_pr2() -> Session:
    return open_session("rotor_press", "pr2")


@pytest.fixture
def tabletop() -> Session:
    return open_session("pr2_tabletop")


@pytest.fixture
def factory() -> Session:
    return open_session("factory_small")
