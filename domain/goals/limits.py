"""Limits on operator goal text, checked before it is parsed.

- At most :data:`MAX_GOAL_CHARS` characters (a long goal is a pasted file or a runaway script,
  not an operator's sentence; longer lists of clauses belong in several goals or a task script).
- No name made of one word repeated ("box box box on press table"): a word said twice in a row
  is refused unless the world has a name with that repetition in it.
"""

from __future__ import annotations

import itertools
import re

from domain.errors import GoalError
from domain.world.model import World

MAX_GOAL_CHARS = 2000
"""The longest goal text accepted [characters]."""

_WORD = re.compile(r"\w+(?:[.\-'’/]\w+)*")


def check_goal_text(text: str, world: World) -> None:
    """Raise :class:`GoalError` when ``text`` is over the length limit or repeats a word."""
    if len(text) > MAX_GOAL_CHARS:
        raise GoalError(
            f"the goal is {len(text)} characters long; at most {MAX_GOAL_CHARS} are accepted."
            " Split it into several goals (one run each) or write a task script"
        )
    words = _WORD.findall(text.lower())
    for a, b in itertools.pairwise(words):
        if a == b and not _named_with(world, f"{a} {b}"):
            raise GoalError(
                f"the goal says {a!r} twice in a row ('{a} {b}'), which names nothing;"
                f" name each thing once, e.g. '{a} on ...' instead of '{a} {b} on ...'"
            )


def _named_with(world: World, words: str) -> bool:
    """Whether some name in ``world`` (id, label or kind) contains ``words``."""
    tables = (world.objects, world.surfaces, world.stations, world.robots)
    names = (n for t in tables for e in t.values() for n in (e.id, e.label, getattr(e, "kind", "")))
    return any(words in " ".join(_WORD.findall(n.lower())) for n in names)
