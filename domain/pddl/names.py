"""Sanitized, reversible PDDL names for world ids and labels ("box.1" -> "box_1")."""

from __future__ import annotations

import re
from dataclasses import dataclass, field

_RESERVED = {
    "and", "or", "not", "imply", "forall", "exists", "when", "either", "object", "define",
    "domain", "problem", "requirements", "types", "constants", "predicates", "action",
    "parameters", "precondition", "effect", "objects", "init", "goal", "increase", "decrease",
    "robot", "station", "surface", "item", "number",
    "acting", "finish", "finished",
}  # fmt: skip
ACTING, FINISHED, FINISH = "acting", "finished", "finish"
"""The final phase of existential goals (domain/pddl.py): fluents and the action between."""
GOAL_FLAG = "goal_"
"""Prefix of the flag fluents of existential clauses (``goal_0``, ...); world names that start
with it get a trailing ``_``."""
TOKEN = "goal_t"
"""Prefix of the token fluents of ``distinct`` goal groups (``goal_t0_1``: group 0, thing 1)."""


@dataclass
class NameMap:
    """A bijection between world ids and PDDL names."""

    to_pddl: dict[str, str] = field(default_factory=dict)
    from_pddl: dict[str, str] = field(default_factory=dict)
    taken: frozenset[str] = frozenset()  # the domain's own names (predicates, actions): avoided

    def add(self, ident: str) -> str:
        if ident in self.to_pddl:
            return self.to_pddl[ident]
        base = sanitize(ident)
        if base in self.taken:
            base += "_"
        name, n = base, 1
        while name in self.from_pddl:
            n += 1
            name = f"{base}_{n}"
        self.to_pddl[ident] = name
        self.from_pddl[name] = ident
        return name

    def pddl(self, ident: str) -> str:
        return self.to_pddl[ident]

    def ident(self, name: str) -> str:
        """The world id of a PDDL name (case-insensitive, as PDDL is)."""
        return self.from_pddl[name.lower()]


def sanitize(text: str) -> str:
    """A lower-case PDDL identifier: letters, digits, '_' and '-', starting with a letter."""
    name = re.sub(r"[^a-z0-9_-]+", "_", text.strip().lower()).strip("_") or "x"
    if not name[0].isalpha():
        name = "n_" + name
    if name in _RESERVED or re.fullmatch(rf"(achieve_)?{GOAL_FLAG}t?[0-9_]+", name):
        name += "_"
    return name
