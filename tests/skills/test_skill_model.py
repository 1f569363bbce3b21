"""The skill model's rules: run() is the template method, declarations are consistent data."""

from __future__ import annotations

from domain.predicates import PREDICATES
from skills.library import SKILLS, planning_schemas
from skills.skill import Skill


def test_no_skill_overrides_run() -> None:
    for skill in SKILLS.values():
        assert type(skill).run is Skill.run, skill.name


def test_every_schema_speaks_in_known_predicates_with_the_papers_names() -> None:
    for schema in planning_schemas():
        for lit in (*schema.pre, *schema.effects):
            assert lit.predicate in PREDICATES
            assert lit.name, f"{schema.name}: {lit} has no readable name"


def test_paper_conditions_are_declared() -> None:
    pick, place, drive = (SKILLS[n] for n in ("pick", "place", "drive_to_station"))
    pick_names = {lit.name for s in pick.schemas for lit in s.pre} | {
        c.name for c in pick.pre_checks
    }
    assert {"object known in world model", "object within reach", "gripper empty"} <= pick_names
    place_pre = {lit.name for s in place.schemas for lit in s.pre} | {
        c.name for c in place.pre_checks
    }
    assert {
        "surface known in world model",
        "place location within reach",
        "object in gripper",
        "place location empty",
    } <= place_pre
    place_post = {lit.name for s in place.schemas for lit in s.effects} | {
        c.name for c in place.post_checks
    }
    assert {
        "gripper empty",
        "object at correct location",
        "gripper is away from object",
    } <= place_post
    assert "robot at station" in {lit.name for s in drive.schemas for lit in s.effects}


def test_skill_code_names_no_robot() -> None:
    from pathlib import Path

    skills_dir = Path(__file__).parents[2] / "skills"
    for path in skills_dir.glob("*.py"):
        text = path.read_text().lower()
        for name in ("pr2", "little_helper", "little helper", "kuka", "wsg"):
            assert name not in text, f"{path.name} names {name!r}"
