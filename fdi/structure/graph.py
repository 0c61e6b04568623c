"""A structural model as a :mod:`networkx` bipartite graph, and back.

The graph has one node per equation (``bipartite=0``) and one per unknown (``bipartite=1``),
and an edge where an unknown appears in an equation, marked ``solvable`` when the equation
can be solved for it (``var_s``). Equation nodes keep their known variables, faults, group
and derivative link as attributes, so :func:`from_networkx` rebuilds the same model. The
graph gives a user every networkx algorithm (matchings, components, drawing); the library's
own hot loops keep their indexed integer structures.

References
----------
M. Blanke, M. Kinnaert, J. Lunze and M. Staroswiecki, *Diagnosis and Fault-Tolerant
Control*, 3rd ed., Springer, 2016 (structural analysis: the structure graph).
A. Hagberg, D. Schult and P. Swart, "Exploring network structure, dynamics, and function
using NetworkX", Proc. 7th Python in Science Conf. (SciPy), 2008.

Examples
--------
>>> from fdi.model.structural import model_from_rows
>>> m = model_from_rows([["x1"], ["x1", "x2"], ["x2"]])
>>> g = to_networkx(m)
>>> sorted(g.neighbors("e2")), g.nodes["x1"]["bipartite"]
(['x1', 'x2'], 1)
>>> from_networkx(g) == m
True
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ..errors import ModelError
from ..model.structural import Equation, StructuralModel

if TYPE_CHECKING:  # pragma: no cover
    import networkx as nx

EQUATION, UNKNOWN = 0, 1


def to_networkx(model: StructuralModel) -> nx.Graph:
    """The bipartite structure graph of ``model`` (see the module docstring)."""
    import networkx as nx

    g = nx.Graph(name=model.name)
    for eq in model.equations:
        g.add_node(
            eq.name,
            bipartite=EQUATION,
            knowns=eq.knowns,
            faults=eq.faults,
            solvable=eq.solvable,
            group=eq.group,
            derivative_of=eq.derivative_of,
        )
    g.add_nodes_from(model.unknowns, bipartite=UNKNOWN)
    for eq in model.equations:
        solvable = set(eq.solvable or ())
        g.add_edges_from((eq.name, v, {"solvable": v in solvable}) for v in eq.unknowns)
    return g


def from_networkx(graph: nx.Graph, *, name: str | None = None) -> StructuralModel:
    """The structural model of a bipartite graph built like :func:`to_networkx`'s.

    Nodes with ``bipartite=0`` are equations; their neighbours are their unknowns. Edge
    attribute ``solvable`` (default True) gives ``var_s`` (an equation node's ``solvable``
    tuple, when present, gives it in its declared order); node attributes ``knowns``,
    ``faults``, ``group`` and ``derivative_of`` are optional.

    Raises
    ------
    ModelError
        If a node has no ``bipartite`` attribute of 0 or 1, or an edge joins two nodes of the
        same side.
    """
    equations: list[Equation] = []
    for node, data in graph.nodes(data=True):
        side = data.get("bipartite")
        if side not in (EQUATION, UNKNOWN):
            raise ModelError(f"graph node {node!r}: expected attribute bipartite=0 (equation) or 1 (unknown)")
        if side != EQUATION:
            continue
        unknowns, solvable = [], []
        for v in graph.neighbors(node):
            if graph.nodes[v].get("bipartite") != UNKNOWN:
                raise ModelError(f"graph edge {node!r}-{v!r} joins two equations")
            unknowns.append(str(v))
            if graph.edges[node, v].get("solvable", True):
                solvable.append(str(v))
        if data.get("solvable") is not None:  # the declared order, as written
            solvable = [str(v) for v in data["solvable"]]
        derivative: Any = data.get("derivative_of")
        equations.append(
            Equation(
                str(node),
                tuple(unknowns),
                tuple(data.get("knowns", ())),
                tuple(data.get("faults", ())),
                solvable=tuple(solvable),
                derivative_of=tuple(derivative) if derivative is not None else None,
                group=str(data.get("group", "")),
            )
        )
    return StructuralModel(tuple(equations), name=name or str(graph.graph.get("name") or "model"))
