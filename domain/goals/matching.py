"""Which option certifies each existential clause when a ``distinct`` group asks for different
things: a matching of clauses to things (networkx's Hopcroft-Karp), each clause's first option
kept where that already gives every clause of the group a thing of its own."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import networkx as nx

from domain.predicates import Atom


def assign(
    candidates: Mapping[int, Sequence[Atom]], groups: Sequence[Sequence[int]]
) -> dict[int, Atom]:
    """Per clause (key of ``candidates``: its options true in the end, the preferred first) one
    option, such that the clauses of a group in ``groups`` get options about different things
    (an option's first argument); a clause that cannot have one is left out."""
    out: dict[int, Atom] = {}
    grouped = {k for g in groups for k in g}
    for k, options in candidates.items():
        if k not in grouped and options:
            out[k] = options[0]
    for group in groups:
        out.update(_distinct({k: candidates.get(k, ()) for k in group}))
    return out


def _distinct(candidates: Mapping[int, Sequence[Atom]]) -> dict[int, Atom]:
    greedy: dict[int, Atom] = {}
    taken: set[str] = set()
    for k, options in candidates.items():  # the preferred options, where they do not collide
        pick = next((o for o in options if o.args[0] not in taken), None)
        if pick is not None:
            greedy[k] = pick
            taken.add(pick.args[0])
    if len(greedy) == sum(1 for o in candidates.values() if o):
        return greedy
    graph: nx.Graph[tuple[str, object]] = nx.Graph()
    clauses = [("clause", k) for k in candidates]
    graph.add_nodes_from(clauses)
    for k, options in candidates.items():
        for o in options:
            graph.add_edge(("clause", k), ("thing", o.args[0]))
    match = nx.bipartite.hopcroft_karp_matching(graph, top_nodes=clauses)
    out: dict[int, Atom] = {}
    for k, options in candidates.items():
        thing = match.get(("clause", k))
        if thing is not None:
            out[k] = next(o for o in options if o.args[0] == thing[1])
    return out
