"""No import cycles between skillplan's modules: every import, those under TYPE_CHECKING
included, runs one way (the layers of pyproject.toml's import-linter contracts say which)."""

from __future__ import annotations

import grimp
import networkx as nx

PACKAGES = ("domain", "skills", "robots", "planner", "scenarios")


def _module_graph(*packages: str) -> nx.DiGraph:
    graph = grimp.build_graph(*packages, exclude_type_checking_imports=False)
    out = nx.DiGraph()
    for module in graph.modules:
        out.add_node(module)
        for imported in graph.find_modules_directly_imported_by(module):
            out.add_edge(module, imported)
    return out


def _cycles(graph: nx.DiGraph) -> list[list[str]]:
    """The strongly connected groups of more than one module, each sorted."""
    return sorted(sorted(c) for c in nx.strongly_connected_components(graph) if len(c) > 1)


def test_no_module_imports_itself_back() -> None:
    cycles = _cycles(_module_graph(*PACKAGES))
    assert cycles == [], "import cycles (break each with a Protocol or by moving code down): " + (
        "; ".join(" <-> ".join(c) for c in cycles)
    )


def test_the_cycle_finder_sees_a_type_checking_import() -> None:
    # the graph of a package of this repository is built with its TYPE_CHECKING imports
    planner = _module_graph("planner")
    assert planner.has_edge("planner", "planner.execution.session")  # under TYPE_CHECKING
    graph = nx.DiGraph([("a", "b"), ("b", "c"), ("c", "a"), ("c", "d")])
    assert _cycles(graph) == [["a", "b", "c"]]
