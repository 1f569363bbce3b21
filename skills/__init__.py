"""The skill model: Skill base class, the primitive interface, the skills, the task API."""
