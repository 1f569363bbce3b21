"""Operator goals as typed literals over world ids.

A :class:`Goal` is a conjunction of clauses. A clause is a ground :class:`~domain.predicates.Atom`
or an :class:`AnyOf`: an existential choice ("box on press table" when several boxes match), of
which one alternative must hold. Universal phrases ("all boxes on ...") expand to several atoms.
Text parsing lives in domain/goal_parse.py.
"""

from __future__ import annotations

from dataclasses import dataclass

from domain.predicates import Atom
from domain.world.model import World


@dataclass(frozen=True)
class AnyOf:
    """One of ``options`` must hold (options are atoms of one predicate)."""

    options: tuple[Atom, ...]
    phrase: str = ""

    def holds(self, world: World) -> bool:
        return any(a.holds(world) for a in self.options)

    def __str__(self) -> str:
        return "any of (" + " | ".join(str(a) for a in self.options) + ")"


Clause = Atom | AnyOf


@dataclass(frozen=True)
class Goal:
    clauses: tuple[Clause, ...]
    text: str = ""

    def holds(self, world: World) -> bool:
        return all(c.holds(world) for c in self.clauses)

    def unmet(self, world: World) -> tuple[Clause, ...]:
        return tuple(c for c in self.clauses if not c.holds(world))

    @property
    def literals(self) -> list[str]:
        """The clauses as strings, for reports and JSON."""
        return [str(c) for c in self.clauses]
