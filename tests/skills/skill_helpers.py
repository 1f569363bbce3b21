"""Helpers of the skill tests."""

from __future__ import annotations

from planner.execution.session import SKILL_PROFILES, Session
from skills.context import SkillContext
from skills.symbolic import SymbolicBackend


def symbolic_ctx(session: Session, robot: str | None = None, **backend_kw: object) -> SkillContext:
    robot = robot or next(iter(session.world.robots))
    backend = SymbolicBackend(session.world.copy(), SKILL_PROFILES, **backend_kw)
    return SkillContext(
        session.world, robot, SKILL_PROFILES[session.world.robot(robot).model], backend
    )
