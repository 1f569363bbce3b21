"""Action schemas: the symbolic declaration of a skill, as data.

A skill declares one or more :class:`ActionSchema` variants (e.g. pick from a station's table, pick
from the robot's own platform). The same objects are exported to PDDL (domain/pddl.py) and
grounded into :class:`~domain.predicates.Atom` s that are checked at run time.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Literal

from domain.predicates import PREDICATES, Atom, EntityType

ParamType = EntityType | Literal["number"]
Role = Literal["input", "context"]


@dataclass(frozen=True)
class Param:
    """A skill parameter. ``context`` parameters (where the robot stands, which surface the object
    rests on) are bound from the world when a task script calls the skill."""

    name: str
    type: ParamType
    role: Role = "input"
    doc: str = ""


@dataclass(frozen=True)
class Lit:
    """A literal over parameter names: ``on(object, surface)``."""

    predicate: str
    args: tuple[str, ...]
    positive: bool = True
    name: str = field(default="", compare=False)  # the paper's wording, e.g. "gripper empty"

    def __post_init__(self) -> None:
        if self.predicate not in PREDICATES:
            raise ValueError(f"unknown predicate {self.predicate!r}; known: {sorted(PREDICATES)}")
        if len(self.args) != len(PREDICATES[self.predicate].params):
            raise ValueError(
                f"{self.predicate} takes {len(PREDICATES[self.predicate].params)} args"
            )

    @property
    def label(self) -> str:
        return self.name or str(self)

    def ground(self, binding: Mapping[str, object]) -> Atom:
        return Atom(self.predicate, tuple(str(binding[a]) for a in self.args), self.positive)

    def __str__(self) -> str:
        s = f"{self.predicate}({', '.join(self.args)})"
        return s if self.positive else f"not {s}"


@dataclass(frozen=True)
class ActionSchema:
    """One symbolic variant of a skill: typed parameters, preconditions, effects.

    Only entity-typed parameters take part in PDDL; ``number`` parameters (x, y on a surface) are
    bound at run time (by the task script or the placement sampler).
    """

    name: str
    skill: str
    params: tuple[Param, ...]
    pre: tuple[Lit, ...]
    effects: tuple[Lit, ...]
    chain: tuple[str, str] | None = None
    """(from, to) parameters by which two consecutive calls compose into one: a(from=x, to=y)
    then a(from=y, to=z) is a(from=x, to=z) (a drive via a detour)."""

    def __post_init__(self) -> None:
        names = {p.name for p in self.params}
        for lit in (*self.pre, *self.effects):
            missing = set(lit.args) - names
            if missing:
                raise ValueError(f"schema {self.name}: {lit} uses undeclared {sorted(missing)}")
            declared = tuple(self.param(a).type for a in lit.args)
            if declared != PREDICATES[lit.predicate].params:
                raise ValueError(f"schema {self.name}: {lit} has argument types {declared}")

    def param(self, name: str) -> Param:
        for p in self.params:
            if p.name == name:
                return p
        raise KeyError(name)

    @property
    def entity_params(self) -> tuple[Param, ...]:
        return tuple(p for p in self.params if p.type != "number")

    def preconditions(self, binding: Mapping[str, object]) -> tuple[Atom, ...]:
        return tuple(lit.ground(binding) for lit in self.pre)

    def postconditions(self, binding: Mapping[str, object]) -> tuple[Atom, ...]:
        return tuple(lit.ground(binding) for lit in self.effects)
