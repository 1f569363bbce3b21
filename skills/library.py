"""The skill library: an explicit registry of skills by name."""

from __future__ import annotations

from domain.actions import ActionSchema
from domain.errors import BadInputError
from skills.drive import DriveToStation
from skills.parking import MoveAside
from skills.pick import Pick
from skills.place import Place
from skills.scan import Scan
from skills.skill import Skill

SKILLS: dict[str, Skill] = {
    s.name: s for s in (DriveToStation(), Pick(), Place(), Scan(), MoveAside())
}


def get_skill(name: str) -> Skill:
    if name not in SKILLS:
        raise BadInputError(f"unknown skill {name!r}; known skills: {', '.join(SKILLS)}")
    return SKILLS[name]


def planning_schemas() -> tuple[ActionSchema, ...]:
    """Every schema with a symbolic effect (what a planner may choose)."""
    return tuple(s for skill in SKILLS.values() for s in skill.schemas if s.effects)
