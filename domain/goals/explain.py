"""What a goal text means, clause by clause, for an operator typing it (the console's goal box).

:func:`explain_goal` reads the text the way :func:`~domain.goals.parse.parse_goal` does and
reports, per clause: whether it reads, what it means ("box on press table -> any of box1, box2
on rotor_press_table"), the error when it does not read, how each name in it resolves (with the
candidates when a name is ambiguous) and the words that name nothing in the world. It never
raises for a bad goal: a half-typed goal is the normal case here.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from domain.errors import GoalError
from domain.goals.capacity import over_capacity
from domain.goals.goal import AnyOf, Clause, Goal
from domain.goals.names import Tier, entities, find, singular, words
from domain.goals.parse import parse_goal, split_clauses
from domain.goals.refusal import Refusal
from domain.goals.slots import NUMBERS
from domain.predicates import ENTITY_TYPES
from domain.world.model import World

# words of the goal grammar (verbs, relations, determiners): they never name an entity
_VERBS = (
    "put place set lay bring move take carry deliver transport fetch get send drive go navigate"
    " travel head return back pick up hold grab grasp please"
)
_RELATIONS = "to onto into on top of at in is are holding holds grasping has"
_DETERMINERS = "the a an any some one either all every each both other another of"
_FORMS = (
    "clear off clean empty unload free nothing no is are left remains stays cleared emptied or"
    " brings puts places sets lays moves takes carries delivers transports fetches gets sends"
    " drives goes navigates travels heads returns picks grabs grasps holds clears empties unloads"
    " should must will can shall"
)
GRAMMAR_WORDS = frozenset(
    w for group in (_VERBS, _RELATIONS, _DETERMINERS, _FORMS) for w in group.split()
) | frozenset(NUMBERS)
_RELATION = {"on": "on", "robot_at": "at", "holding": "holding"}


@dataclass(frozen=True)
class NameMatch:
    """How one phrase of a clause resolves: the ``ids`` it names at the best ``tier``."""

    phrase: str
    tier: Tier | None
    ids: tuple[str, ...]

    @property
    def ambiguous(self) -> bool:
        return len(self.ids) > 1


@dataclass(frozen=True)
class ClauseExplanation:
    """One clause: ``meaning`` when it reads (``literals`` its goal literals), else ``error``."""

    text: str
    ok: bool
    meaning: str = ""
    literals: tuple[str, ...] = ()
    error: str = ""
    names: tuple[NameMatch, ...] = ()
    unknown: tuple[str, ...] = ()  # words that name nothing in the world


@dataclass(frozen=True)
class GoalExplanation:
    """The whole goal: ``ok`` when it parses as one goal (``error`` says why not);
    ``refusal``: why a goal that reads cannot be met, when counting alone tells (capacity)."""

    text: str
    ok: bool
    clauses: tuple[ClauseExplanation, ...] = field(default=())
    literals: tuple[str, ...] = ()
    error: str = ""
    refusal: Refusal | None = None


def explain_goal(text: str, world: World, robot: str | None = None) -> GoalExplanation:
    """Explain goal ``text`` against ``world`` (``robot`` as for ``parse_goal``)."""
    texts = _clauses(text, world, robot)
    clauses = tuple(_explain_clause(texts, i, world, robot) for i in range(len(texts)))
    try:
        goal = parse_goal(text, world, robot)
    except GoalError as e:
        return GoalExplanation(text, False, clauses, (), str(e))
    return GoalExplanation(
        text, True, clauses, tuple(goal.literals), refusal=over_capacity(world, goal)
    )


def _clauses(text: str, world: World, robot: str | None) -> list[str]:
    """The clause texts, read as parse_goal reads them: a piece that does not read alone is
    joined with the pieces after it when that reads."""
    pieces = split_clauses(text)
    out: list[str] = []
    start = 0
    while start < len(pieces):
        end = start + 1
        if not _reads(pieces[start], world, robot):
            joined = (
                e
                for e in range(start + 2, len(pieces) + 1)
                if _reads(" and ".join(pieces[start:e]), world, robot)
            )
            end = next(joined, start + 1)
        out.append(" and ".join(pieces[start:end]))
        start = end
    return out


def _reads(clause: str, world: World, robot: str | None) -> bool:
    try:
        parse_goal(clause, world, robot)
    except GoalError:
        return False
    return True


def _explain_clause(texts: list[str], i: int, world: World, robot: str | None) -> ClauseExplanation:
    """Clause ``i`` alone, or, where it reads only after the clauses before it ("the other
    box ..."), as the part it adds to them."""
    clause = texts[i]
    names = tuple(_names(clause, world))
    unknown = tuple(_unknown_words(clause, world))
    prev: Goal | None = None
    try:
        goal = parse_goal(clause, world, robot)
    except GoalError as e:
        try:  # in context: what this clause adds to the goal of the clauses before it
            goal = parse_goal(" and ".join(texts[: i + 1]), world, robot)
            prev = parse_goal(" and ".join(texts[:i]), world, robot) if i else None
        except GoalError:
            return ClauseExplanation(clause, False, error=str(e), names=names, unknown=unknown)
    if prev is None:
        added, cleared, handlers = goal.clauses, goal.cleared, goal.handlers
        literals = tuple(goal.literals)
    else:
        added = goal.clauses[len(prev.clauses) :]
        cleared = tuple(c for c in goal.cleared if c not in prev.cleared)
        handlers = tuple(h for h in goal.handlers if h not in prev.handlers)
        literals = tuple(str(c) for c in added)
    meaning = "; ".join(
        [describe(c) for c in added]
        + [f"nothing on {s}" for s in cleared]
        + [f"by {r} only" for r in dict.fromkeys(r for _, r in handlers)]
        + (["a different one from the clauses before"] if prev is not None else [])
    )
    return ClauseExplanation(clause, True, f"{clause} -> {meaning}", literals, "", names)


def describe(clause: Clause) -> str:
    """'any of box1, box2 on rotor_press_table' for an AnyOf; 'box1 on table' for an atom."""
    atoms = clause.options if isinstance(clause, AnyOf) else (clause,)
    firsts = list(dict.fromkeys(a.args[0] for a in atoms))
    seconds = list(dict.fromkeys(a.args[1] for a in atoms))
    relation = _RELATION.get(atoms[0].predicate, atoms[0].predicate)
    return f"{_choice(firsts)} {relation} {_choice(seconds)}"


def _choice(ids: list[str]) -> str:
    return ids[0] if len(ids) == 1 else "any of " + ", ".join(ids)


def _phrases(clause: str) -> list[str]:
    """The runs of non-grammar words of a clause: the phrases that should name something."""
    runs: list[list[str]] = [[]]
    for word in clause.split():
        if word in GRAMMAR_WORDS:
            runs.append([])
        else:
            runs[-1].append(word)
    return [" ".join(r) for r in runs if r]


def _names(clause: str, world: World) -> list[NameMatch]:
    out = []
    for phrase in _phrases(clause):
        found = find(phrase, world, ENTITY_TYPES)
        out.append(NameMatch(phrase, found.tier, found.ids))
    return out


def _unknown_words(clause: str, world: World) -> list[str]:
    """Words of the clause that are no grammar word and begin no word of any entity's names."""
    known = {singular(w) for e in entities(world, ENTITY_TYPES) for n in e.names for w in words(n)}
    out = []
    for phrase in _phrases(clause):
        for word in words(phrase):
            if not any(_begins(singular(word), k) for k in known) and word not in out:
                out.append(word)
    return out


def _begins(word: str, name_word: str) -> bool:
    return name_word == word or (not word.isdigit() and name_word.startswith(word))
