"""Which option certifies each existential clause when a ``distinct`` group asks for different
things: a matching of clauses to things by augmenting paths (Kuhn's algorithm), the clauses in
the goal's order and each clause's options in its order of preference, so that the preferred
options are kept where they do not collide and the result is the same in every process
(networkx's Hopcroft-Karp gave a clause's thing to either of two clauses by hash order)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from domain.predicates import Atom


def assign(
    candidates: Mapping[int, Sequence[Atom]], groups: Sequence[Sequence[int]]
) -> dict[int, Atom]:
    """Per clause (key of ``candidates``: its options true in the end, the preferred first) one
    option, such that the clauses of a group in ``groups`` get options about different things
    (an option's first argument), as many clauses as can; a clause that cannot have one is left
    out."""
    out: dict[int, Atom] = {}
    grouped = {k for g in groups for k in g}
    for k, options in candidates.items():
        if k not in grouped and options:
            out[k] = options[0]
    for group in groups:
        out.update(_distinct({k: candidates.get(k, ()) for k in sorted(group)}))
    return out


def _distinct(candidates: Mapping[int, Sequence[Atom]]) -> dict[int, Atom]:
    owner: dict[str, int] = {}  # thing -> the clause it certifies
    pick: dict[int, Atom] = {}

    def place(k: int, seen: set[str]) -> bool:
        for o in candidates[k]:
            thing = o.args[0]
            if thing in seen:
                continue
            seen.add(thing)
            if thing not in owner or place(owner[thing], seen):
                owner[thing], pick[k] = k, o
                return True
        return False

    for k in candidates:
        place(k, set())
    return pick
