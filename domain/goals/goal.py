"""Operator goals as typed literals over world ids.

A :class:`Goal` is a conjunction of clauses. A clause is a ground :class:`~domain.predicates.Atom`
or an :class:`AnyOf`: an existential choice ("box on press table" when several boxes match), of
which one alternative must hold. Universal phrases ("all boxes on ...") and collective subjects
("box1 and box2 on ...") expand to several atoms; a choice of places ("on table 1 or table 2")
is an AnyOf. Three goal-wide constraints come with the clauses:

- ``distinct``: groups of clause indices whose chosen options must be about pairwise different
  things (their first argument): a count ("two boxes on table 2") is that many AnyOf clauses in
  one group, and "the other box" joins the earlier clause about a box;
- ``cleared``: surfaces on which nothing may rest at the end and nothing is put during the plan
  ("clear the press table", "nothing on the platform"); each object on one of them when the goal
  was said gets an AnyOf of the places it may go to;
- ``handlers``: (object, robot) pairs: a clause addressed to a robot ("pr2: put box1 on table 2")
  is done by that robot only (the other robots may not pick those objects up).

Text parsing lives in domain/goals/parse.py.
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Sequence
from dataclasses import dataclass

from domain.predicates import Atom
from domain.world.entities import OnSurface
from domain.world.model import World


@dataclass(frozen=True)
class AnyOf:
    """One of ``options`` must hold (atoms, usually of one predicate)."""

    options: tuple[Atom, ...]
    phrase: str = ""

    def holds(self, world: World) -> bool:
        return any(a.holds(world) for a in self.options)

    def __str__(self) -> str:
        return "any of (" + " | ".join(str(a) for a in self.options) + ")"


Clause = Atom | AnyOf
_Truth = Callable[[Atom], bool]


def options_of(clause: Clause) -> tuple[Atom, ...]:
    """The atoms one of which makes ``clause`` true (an atom is its own only option)."""
    return clause.options if isinstance(clause, AnyOf) else (clause,)


@dataclass(frozen=True)
class Goal:
    clauses: tuple[Clause, ...]
    text: str = ""
    distinct: tuple[tuple[int, ...], ...] = ()
    cleared: tuple[str, ...] = ()
    handlers: tuple[tuple[str, str], ...] = ()

    @property
    def plain(self) -> bool:
        """Only clauses: no distinctness, cleared surface or addressed robot."""
        return not (self.distinct or self.cleared or self.handlers)

    def holds(self, world: World) -> bool:
        rest = {o.id for o in world.objects.values() if _on_cleared(o.location, self.cleared)}
        return not rest and self.satisfied(lambda a: a.holds(world))

    def holds_in(self, state: Collection[Atom]) -> bool:
        """Whether the goal holds in a symbolic state (the true positive atoms)."""
        if any(a.predicate == "on" and a.args[1] in self.cleared for a in state):
            return False
        return self.satisfied(lambda a: (Atom(a.predicate, a.args) in state) == a.positive)

    def satisfied(self, true: _Truth) -> bool:
        """Whether every clause has a true option, the ``distinct`` groups by pairwise
        different things (``true``: an atom's truth)."""
        open_ = [tuple(o for o in options_of(c) if true(o)) for c in self.clauses]
        if not all(open_):
            return False
        return all(_distinct_choice([open_[k] for k in group]) for group in self.distinct)

    def unmet(self, world: World) -> tuple[Clause, ...]:
        return tuple(c for c in self.clauses if not c.holds(world))

    @property
    def literals(self) -> list[str]:
        """The clauses as strings, for reports and JSON (then the goal-wide constraints)."""
        out = [str(c) for c in self.clauses]
        out += [f"nothing on {s}" for s in self.cleared]
        out += [f"{o} moved only by {r}" for o, r in self.handlers]
        out += [f"different objects for clauses {', '.join(map(str, g))}" for g in self.distinct]
        return out


def _on_cleared(location: object, cleared: Sequence[str]) -> bool:
    return isinstance(location, OnSurface) and location.surface in cleared


def _distinct_choice(options: Sequence[Sequence[Atom]]) -> bool:
    """Whether one option per entry can be chosen with pairwise different first arguments."""
    order = sorted(range(len(options)), key=lambda k: len(options[k]))

    def extend(k: int, used: frozenset[str]) -> bool:
        if k == len(order):
            return True
        return any(
            extend(k + 1, used | {o.args[0]}) for o in options[order[k]] if o.args[0] not in used
        )

    return extend(0, frozenset())
