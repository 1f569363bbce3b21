"""The root error type and the domain's input errors.

Every exception skillplan raises on purpose derives from :class:`SkillplanError`. Its message
names the bad value and tells the user what to do next; ``exit_code`` is what the CLI exits with.
"""

from __future__ import annotations


class SkillplanError(Exception):
    """Root of every deliberate skillplan error."""

    exit_code: int = 2


class BadInputError(SkillplanError):
    """Input a user gave (a file, a goal, an option) is not usable. Exit code 2."""

    exit_code = 2


class WorldError(BadInputError):
    """A world update or query names something that does not exist or breaks a relation."""


class StoreError(BadInputError):
    """A world store file is corrupt, foreign, or from another version."""


class GoalError(BadInputError):
    """An operator goal cannot be parsed or its names cannot be resolved."""


class UnreachableError(SkillplanError):
    """A goal cannot be reached or execution failed. Exit code 3."""

    exit_code = 3


class NoRoomError(UnreachableError):
    """No free spot on a surface within a robot's reach for the object it would place there
    (found when a plan's place is bound to a spot). Planning takes the pair as ``may_place``
    false and plans again; when no plan is left, the goal is unreachable."""

    def __init__(self, robot: str, surface: str, obj: str, surface_label: str = "") -> None:
        self.robot, self.surface, self.object = robot, surface, obj
        where = surface_label or surface
        super().__init__(
            f"no free spot on {where} within {robot}'s reach for {obj}: "
            f"clear room on {where}, or choose another surface"
        )


def closest(name: str, candidates: list[str] | tuple[str, ...], n: int = 3) -> list[str]:
    """The ``n`` candidates most similar to ``name`` (for 'did you mean' messages)."""
    import difflib

    return difflib.get_close_matches(name, list(candidates), n=n, cutoff=0.3)
