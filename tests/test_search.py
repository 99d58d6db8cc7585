from __future__ import annotations

import math

import networkx as nx
import numpy as np
import pytest
import shapely
from _reference_search import reference_astar
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from shapely.geometry import box

from qiskit_astar import Environment, NoPathError, astar, build_graph, generate_scenario
from qiskit_astar.exceptions import EnvironmentError_
from qiskit_astar.graph import GraphConfig
from qiskit_astar.heuristics import (
    EuclideanHeuristic,
    HeuristicStats,
    OctileHeuristic,
    ZeroHeuristic,
)


@st.composite
def scenes(draw):
    size = draw(st.integers(6, 14))
    n = draw(st.integers(0, 6))
    obstacles = []
    for _ in range(n):
        x, y = draw(st.floats(0, size - 1)), draw(st.floats(0, size - 1))
        w, h = draw(st.floats(0.3, size / 3)), draw(st.floats(0.3, size / 3))
        angle = draw(st.floats(0, 90))
        obstacles.append(shapely.affinity.rotate(box(x, y, x + w, y + h), angle))
    free = shapely.union_all(obstacles) if obstacles else shapely.Polygon()
    cells = [
        (float(i), float(j))
        for i in range(size + 1)
        for j in range(size + 1)
        if not free.intersects(shapely.Point(i, j))
    ]
    if len(cells) < 2:
        return None
    a, b = draw(st.sampled_from(cells)), draw(st.sampled_from(cells))
    if a == b:
        return None
    try:
        return Environment(bounds=(0, 0, size, size), obstacles=obstacles, start=a, goal=b)
    except EnvironmentError_:  # an end on an obstacle by the graphs' own test (GEOS's union)
        return None


def _dijkstra(g):
    try:
        return nx.dijkstra_path_length(g.to_networkx(), g.start, g.goal)
    except nx.NetworkXNoPath:
        return math.inf


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    env=scenes(),
    kind=st.sampled_from(["knn", "grid8"]),
    schedule=st.sampled_from(["lazy", "eager", "frontier"]),
)
def test_admissible_astar_equals_networkx_dijkstra(env, kind, schedule):
    assume(env is not None)
    g = build_graph(env, GraphConfig(kind=kind))
    expected = _dijkstra(g)
    heuristics = [ZeroHeuristic(g), EuclideanHeuristic(g)]
    if kind == "grid8":
        heuristics.append(OctileHeuristic(g))
    for h in heuristics:
        if math.isinf(expected):
            with pytest.raises(NoPathError, match="no path from start"):
                astar(g, h, schedule=schedule, batch_rows=7)
            continue
        r = astar(g, h, schedule=schedule, batch_rows=7)
        assert r.cost == pytest.approx(expected, abs=1e-9), h.name
        assert r.path[0] == g.start and r.path[-1] == g.goal
        assert g.path_length(r.path) == pytest.approx(r.cost)
        # the path is collision-free: no segment touches an obstacle
        segs = shapely.linestrings(
            np.stack((g.points[list(r.path[:-1])], g.points[list(r.path[1:])]), axis=1)
        )
        assert not (env.obstacles and shapely.intersects(segs, env.union).any())


class _Recording:
    """A heuristic from a fixed table of values, recording every batch it is asked for."""

    name = "recording"
    default_schedule = "lazy"

    def __init__(self, values):
        self.values, self.batches = np.asarray(values, dtype=float), []

    def evaluate(self, nodes):
        self.batches.append([int(v) for v in nodes])
        return self.values[np.asarray(nodes, dtype=np.intp)]

    def stats(self):
        return HeuristicStats()


def test_lazy_batches_are_the_new_neighbours():
    g = build_graph(generate_scenario("20-30", seed=0))
    h = _Recording(g.distances_to_goal())
    r = astar(g, h, schedule="lazy")
    # the start alone, then per expansion that meets unevaluated nodes exactly those neighbours
    assert h.batches[0] == [g.start]
    seen = {g.start}
    for batch in h.batches[1:]:
        # the unevaluated neighbours, in adjacency order, of some node whose neighbour was seen
        unseen = {u: [v for v in g.neighbors(u).tolist() if v not in seen] for u in seen}
        assert batch in unseen.values(), batch
        seen |= set(batch)
    assert len(h.batches) == r.stats.heuristic_batches
    assert sum(map(len, h.batches)) == r.stats.heuristic_evaluations
    e = astar(g, EuclideanHeuristic(g), schedule="eager")
    assert e.stats.heuristic_batches == 1 and e.cost == pytest.approx(r.cost)


def _table(g, kind, seed):
    """Heuristic values that exercise ties, re-openings and inadmissible guidance."""
    rng = np.random.default_rng(seed)
    d = g.distances_to_goal()
    if kind == "ties":
        return np.floor(d)  # many equal f values: the insertion order decides
    if kind == "inconsistent":
        return np.where(rng.random(g.num_nodes) < 0.5, g.shortest_lengths(g.goal), 0.0)
    return d * rng.uniform(0.5, 3.0, g.num_nodes)  # inadmissible, as QAOA-A*'s and CQRW-A*'s


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    env=scenes(),
    kind=st.sampled_from(["knn", "grid8"]),
    schedule=st.sampled_from(["lazy", "eager", "frontier"]),
    values=st.sampled_from(["ties", "inconsistent", "inadmissible"]),
    rows=st.integers(1, 40),
    seed=st.integers(0, 10_000),
)
def test_compiled_engine_equals_the_python_reference(env, kind, schedule, values, rows, seed):
    """Same batches (in order, with the same nodes), path, cost and statistics as the
    pure-Python engine the compiled one replaced."""
    assume(env is not None)
    g = build_graph(env, GraphConfig(kind=kind))
    table = _table(g, values, seed)
    ours, ref = _Recording(table), _Recording(table)
    try:
        expected = reference_astar(g, ref, schedule=schedule, batch_rows=rows)
    except NoPathError:
        with pytest.raises(NoPathError, match="no path from start"):
            astar(g, ours, schedule=schedule, batch_rows=rows)
        assert ours.batches == ref.batches
        return
    got = astar(g, ours, schedule=schedule, batch_rows=rows)
    assert ours.batches == ref.batches
    assert got.path == expected.path and got.cost == expected.cost
    for field in ("expansions", "generated", "reopenings", "heuristic_evaluations", "heuristic_batches"):
        assert getattr(got.stats, field) == getattr(expected.stats, field), field


@pytest.mark.parametrize("schedule", ["eager", "lazy", "frontier"])
def test_compiled_engine_equals_the_reference_on_a_maze(movingai, schedule):
    """A large heap (it grows several times) and long searches, against the reference."""
    from qiskit_astar import load_movingai_map

    env = load_movingai_map(movingai / "arena.map", start=(3, 3), goal=(45, 40))
    g = build_graph(env, GraphConfig(kind="grid8"))
    table = _table(g, "inadmissible", 7)
    ours, ref = _Recording(table), _Recording(table)
    got = astar(g, ours, schedule=schedule, batch_rows=48)
    expected = reference_astar(g, ref, schedule=schedule, batch_rows=48)
    assert ours.batches == ref.batches and got.path == expected.path
    assert got.stats.expansions == expected.stats.expansions > 100


class _Counting:
    name = "counting"
    default_schedule = "lazy"

    def __init__(self, g):
        self.g, self.seen = g, []

    def evaluate(self, nodes):
        self.seen.extend(nodes)
        return self.g.distances_to_goal(nodes)

    def stats(self):
        return HeuristicStats()


def test_memoised_each_node_once():
    g = build_graph(generate_scenario("30-35", seed=0))
    h = _Counting(g)
    astar(g, h, schedule="lazy")
    assert len(h.seen) == len(set(h.seen))


class _Inconsistent:
    """Admissible but inconsistent: the true distance on even nodes, 0 on odd ones."""

    name = "inconsistent"
    default_schedule = "lazy"

    def __init__(self, g):
        d = g.shortest_lengths(g.goal)
        self.values = np.where(np.arange(g.num_nodes) % 2 == 0, d, 0.0)

    def evaluate(self, nodes):
        return self.values[list(nodes)]

    def stats(self):
        return HeuristicStats()


@pytest.mark.parametrize("seed", range(5))
def test_reopening_keeps_admissible_inconsistent_optimal(seed):
    g = build_graph(generate_scenario("20-35", seed=seed))
    r = astar(g, _Inconsistent(g))
    assert r.cost == pytest.approx(g.optimal_length())
