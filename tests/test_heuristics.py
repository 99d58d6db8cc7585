from __future__ import annotations

import numpy as np
import pytest

from qiskit_astar import build_graph, generate_scenario, plan
from qiskit_astar.heuristics import EuclideanHeuristic, InfluenceHeuristic, OctileHeuristic, bounded


def test_influence_is_inadmissible_on_a_concrete_case():
    env = generate_scenario("30-35", seed=0)
    g = build_graph(env)
    true = g.shortest_lengths(g.goal)
    h = InfluenceHeuristic(g).evaluate(range(g.num_nodes))
    over = np.flatnonzero(h > true + 1e-9)
    assert len(over) > 0  # somewhere it claims more than the true remaining cost
    r = plan(env, planner="influence", graph=g)
    assert r.length > r.optimal_length + 1  # and A* pays for it: 46.63 against 40.57 here


@pytest.mark.parametrize("w", [1.0, 1.1, 1.5, 3.0])
@pytest.mark.parametrize("seed", range(3))
def test_bounded_stays_within_w_times_optimal(w, seed):
    env = generate_scenario("30-35", seed=seed)
    r = plan(env, planner="influence", bound=w)
    assert r.length <= w * r.optimal_length + 1e-9
    if w == 1.0:
        assert r.length == pytest.approx(r.optimal_length)


def test_octile_needs_grid8():
    g = build_graph(generate_scenario("20-17", seed=0))
    with pytest.raises(ValueError, match="octile heuristic is admissible on grid8 graphs only"):
        OctileHeuristic(g)


def test_bad_bound():
    g = build_graph(generate_scenario("20-17", seed=0))
    with pytest.raises(ValueError, match="the bound w must be a number >= 1, got 0.5"):
        bounded(EuclideanHeuristic(g), 0.5)


def test_a_heuristic_that_returns_complex_values_is_refused_naming_it():
    """Its imaginary parts were dropped silently."""
    from qiskit_astar import build_graph, generate_scenario
    from qiskit_astar.exceptions import HeuristicError
    from qiskit_astar.search import astar

    class Complex:
        name = "complex"
        default_schedule = "eager"

        def evaluate(self, nodes):
            return np.zeros(len(nodes)) + 1j

        def stats(self):
            raise AssertionError("never reached")

    with pytest.raises(HeuristicError, match="heuristic 'complex' returned values of dtype complex128"):
        astar(build_graph(generate_scenario("20-17", seed=0)), Complex())


def test_octile_is_the_free_grids_shortest_path_length_to_the_goal():
    """On a grid8 graph with no obstacles the octile distance is exact: networkx's Dijkstra
    from the goal is the oracle, for every node and for any subset asked in any order."""
    import networkx as nx

    from qiskit_astar import Environment
    from qiskit_astar.exceptions import InvalidValue
    from qiskit_astar.graph import GraphConfig

    env = Environment(bounds=(3.0, -2.0, 10.0, 4.0), obstacles=(), start=(3.0, -2.0), goal=(8.0, 3.0))
    g = build_graph(env, GraphConfig(kind="grid8"))
    nxg = nx.Graph()
    nxg.add_weighted_edges_from(
        (int(u), int(v), float(w)) for (u, v), w in zip(g.edges, g.weights, strict=True)
    )
    exact = nx.single_source_dijkstra_path_length(nxg, g.goal)
    h = OctileHeuristic(g)
    every = np.arange(g.num_nodes)
    np.testing.assert_allclose(h.evaluate(every), [exact[int(n)] for n in every], rtol=1e-12, atol=1e-12)
    some = np.array([5, 0, g.goal, 17, 5])
    np.testing.assert_array_equal(h.evaluate(some), h.evaluate(every)[some])
    with pytest.raises(InvalidValue, match=r"grid8 graphs only, got knn; use euclidean\.$"):
        OctileHeuristic(build_graph(env))
