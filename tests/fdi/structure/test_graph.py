"""The model as a networkx graph: a lossless round trip, and networkx as an independent
oracle for the maximum matching and the Dulmage-Mendelsohn parts."""

from __future__ import annotations

import networkx as nx
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fdi.errors import ModelError
from fdi.model import load_model
from fdi.model.structural import StructuralModel, model_from_rows
from fdi.structure import dulmage_mendelsohn, from_networkx, structural_rank, to_networkx


@pytest.fixture(scope="module")
def uav() -> StructuralModel:
    return load_model("fixed_wing_uav")


def test_round_trip_keeps_everything(uav: StructuralModel) -> None:
    g = to_networkx(uav)
    assert nx.is_bipartite(g)
    eqs = {n for n, d in g.nodes(data=True) if d["bipartite"] == 0}
    assert eqs == set(uav.equation_names) and len(g) == uav.n_equations + uav.n_unknowns
    back = from_networkx(g)
    assert back == uav and back.name == uav.name
    assert back.derivatives == uav.derivatives and back.faults == uav.faults


def test_networkx_matching_agrees_on_the_uav(uav: StructuralModel) -> None:
    g = to_networkx(uav)
    matching = nx.bipartite.hopcroft_karp_matching(g, top_nodes=list(uav.equation_names))
    assert len(matching) // 2 == structural_rank(uav)


rows = st.lists(
    st.lists(st.sampled_from([f"x{i}" for i in range(8)]), min_size=1, max_size=4, unique=True),
    min_size=1,
    max_size=12,
)


@settings(max_examples=60, deadline=None, derandomize=True)
@given(rows)
def test_dm_parts_agree_with_networkx(structure: list[list[str]]) -> None:
    """G+ = equations reachable from an unmatched equation by alternating paths (Dulmage and
    Mendelsohn 1958), checked against a matching networkx computes on its own."""
    m = model_from_rows(structure)
    g = to_networkx(m)
    top = list(m.equation_names)
    mate = nx.bipartite.hopcroft_karp_matching(g, top_nodes=top)
    assert len(mate) // 2 == structural_rank(m)
    over, frontier = set(), [e for e in top if e not in mate]
    while frontier:  # equation -> any unknown -> the equation matched to it
        e = frontier.pop()
        if e in over:
            continue
        over.add(e)
        frontier += [mate[v] for v in g.neighbors(e) if v in mate]
    dm = dulmage_mendelsohn(m)
    assert set(dm.over.equations) == over
    assert dm.redundancy == len(over) - len({v for e in over for v in g.neighbors(e)})


def test_a_graph_without_sides_is_a_clear_error() -> None:
    g = nx.Graph([("e1", "x")])
    with pytest.raises(ModelError, match="bipartite=0"):
        from_networkx(g)
