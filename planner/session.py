"""Kept for code written against skillplan 0.1: the session now lives in planner.execution.session
(and ``from planner import open_session`` is the short form)."""

from planner.execution.session import (
    MODELS,
    SKILL_PROFILES,
    Session,
    choose_robot,
    load_scenario_world,
    open_session,
)

__all__ = [
    "MODELS",
    "SKILL_PROFILES",
    "Session",
    "choose_robot",
    "load_scenario_world",
    "open_session",
]
