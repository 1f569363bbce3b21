"""The skill library: an explicit registry of skills by name.

Every skill a planner may choose (a schema with a symbolic effect) declares its duration model:
the library refuses to load without one (:func:`check_duration_models`).
"""

from __future__ import annotations

from collections.abc import Mapping

from domain.actions import ActionSchema
from domain.errors import BadInputError, SkillplanError
from skills.drive import DriveToStation
from skills.durations import FIGURES
from skills.parking import MoveAside
from skills.pick import Pick
from skills.place import Place
from skills.scan import Scan
from skills.skill import Skill


def check_duration_models(skills: Mapping[str, Skill]) -> Mapping[str, Skill]:
    """``skills`` as they are, once every planned one declares a duration model resting on
    known measured figures; raises SkillplanError naming the skill and what to add."""
    for name, skill in skills.items():
        if any(s.effects for s in skill.schemas) and type(skill).duration_s is Skill.duration_s:
            raise SkillplanError(
                f"skill {name!r} may be planned but has no duration model: give it a "
                "duration_s method and the measured figures it rests on (Skill.figures)"
            )
        unknown = [f for f in skill.figures if f not in FIGURES]
        if unknown:
            raise SkillplanError(
                f"skill {name!r} rests on unknown figures {unknown}; known: {', '.join(FIGURES)}"
            )
    return skills


SKILLS: dict[str, Skill] = dict(
    check_duration_models(
        {s.name: s for s in (DriveToStation(), Pick(), Place(), Scan(), MoveAside())}
    )
)


def get_skill(name: str) -> Skill:
    if name not in SKILLS:
        raise BadInputError(f"unknown skill {name!r}; known skills: {', '.join(SKILLS)}")
    return SKILLS[name]


def planning_schemas() -> tuple[ActionSchema, ...]:
    """Every schema with a symbolic effect (what a planner may choose)."""
    return tuple(s for skill in SKILLS.values() for s in skill.schemas if s.effects)
