from __future__ import annotations

import json
import math

import networkx as nx
import numpy as np
import pytest
import shapely
from shapely.geometry import box

from qiskit_astar import Environment, GraphError, generate_scenario
from qiskit_astar.exceptions import InputError
from qiskit_astar.graph import GraphConfig, GraphKind, build_graph


def test_knn_unit_lattice_is_the_eight_moves():
    env = Environment(bounds=(0, 0, 10, 10), start=(1, 1), goal=(9, 9))
    g = build_graph(env, GraphConfig(kind="knn", k=8))
    # away from the border (border vertices have farther k-th neighbours, and edges are a union)
    interior = [i for i, (x, y) in enumerate(g.points) if 3 <= x <= 7 and 3 <= y <= 7]
    for i in interior:
        d = np.sort(np.hypot(*(g.points[g.neighbors(i)] - g.points[i]).T))
        np.testing.assert_allclose(d, [1, 1, 1, 1, math.sqrt(2)] + [math.sqrt(2)] * 3)


def test_knn_includes_ties():
    # k = 5 on a unit lattice: the 5th nearest is at sqrt 2, so all four diagonals join in
    env = Environment(bounds=(0, 0, 4, 4), start=(0, 0), goal=(4, 4))
    g = build_graph(env, GraphConfig(kind="knn", k=5))
    centre = int(np.flatnonzero((g.points == [2, 2]).all(axis=1))[0])
    assert len(g.neighbors(centre)) == 8


def test_knn_adds_off_lattice_start_and_goal():
    env = Environment(bounds=(0, 0, 5, 5), start=(0.5, 0.5), goal=(4.5, 4.5))
    g = build_graph(env)
    assert tuple(g.points[g.start]) == (0.5, 0.5) and tuple(g.points[g.goal]) == (4.5, 4.5)
    with pytest.raises(GraphError, match=r"start \(0.5, 0.5\) is not a point of the grid8 lattice"):
        build_graph(env, GraphConfig(kind="grid8"))


@pytest.mark.parametrize("kind", ["knn", "grid8"])
def test_edges_never_touch_obstacles(kind):
    env = generate_scenario("30-35", seed=2)
    g = build_graph(env, GraphConfig(kind=kind))
    segs = shapely.linestrings(g.points[g.edges])
    assert not shapely.intersects(segs, env.union).any()
    assert not shapely.intersects(shapely.points(g.points), env.union).any()


def test_corner_touching_obstacles_close_the_diagonal():
    # two squares touching at (2, 2): the zero-width passage between them is closed
    env = Environment(
        bounds=(0, 0, 4, 4), obstacles=[box(1, 1, 2, 2), box(2, 2, 3, 3)], start=(1, 3), goal=(3, 1)
    )
    for kind in ("knn", "grid8", "vertices"):
        g = build_graph(env, GraphConfig(kind=kind))
        through = shapely.linestrings(g.points[g.edges]).tolist()
        assert not any(s.intersects(shapely.Point(2, 2)) for s in through), kind
    exact = build_graph(env, GraphConfig(kind="vertices")).optimal_length()
    assert exact > math.dist((1, 3), (3, 1)) + 0.1


def test_vertices_graph_goes_along_edges_and_is_exact():
    env = Environment(bounds=(0, 0, 10, 10), obstacles=[box(4, 0, 6, 8)], start=(1, 1), goal=(9, 1))
    g = build_graph(env, GraphConfig(kind="vertices"))
    expected = 2 * math.dist((1, 1), (4, 8)) + 2  # up to a corner, along the top, down
    assert g.optimal_length() == pytest.approx(expected)


def test_obstacle_touching_domain_edge_closes_passage():
    env = Environment(bounds=(0, 0, 10, 10), obstacles=[box(4, 0, 6, 10)], start=(1, 1), goal=(9, 1))
    for kind in ("knn", "grid8", "vertices"):
        assert not build_graph(env, GraphConfig(kind=kind)).connected(), kind


@pytest.mark.parametrize("seed", range(4))
def test_exact_is_a_lower_bound(seed):
    env = generate_scenario("20-35", seed=seed)
    exact = build_graph(env, GraphConfig(kind="vertices")).optimal_length()
    for kind in ("knn", "grid8"):
        assert exact <= build_graph(env, GraphConfig(kind=kind)).optimal_length() + 1e-9
    assert exact >= math.dist(env.start, env.goal) - 1e-9


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"k": 0}, r"GraphConfig.k must be an integer in \[1, 4096\], got 0"),
        ({"resolution": 0}, r"GraphConfig.resolution must be in \(0, 1e\+06\], got 0"),
        ({"resolution": -1.0}, r"GraphConfig.resolution must be in \(0, 1e\+06\], got -1.0"),
        ({"kind": "hex"}, r"GraphConfig.kind must be one of knn, grid8, vertices, got 'hex'"),
    ],
)
def test_bad_config(kwargs, match):
    with pytest.raises(ValueError, match=match):
        GraphConfig(**kwargs)


def test_grid_too_large():
    env = Environment(bounds=(0, 0, 1000, 1000), start=(0, 0), goal=(1, 1))
    with pytest.raises(GraphError, match=r"100,020,001 points at resolution 0.1 exceeds the limit"):
        build_graph(env, GraphConfig(resolution=0.1))


def test_networkx_view_matches():
    g = build_graph(generate_scenario("20-17", seed=1))
    G = g.to_networkx()
    assert G.number_of_nodes() == g.num_nodes and G.number_of_edges() == len(g.edges)
    assert nx.dijkstra_path_length(G, g.start, g.goal) == pytest.approx(g.optimal_length())


def test_with_endpoints_shares_edges():
    g = build_graph(generate_scenario("20-17", seed=1), GraphConfig(kind=GraphKind.GRID8))
    h = g.with_endpoints((3, 3), (15, 4))
    assert h.edges is g.edges and tuple(h.points[h.start]) == (3, 3)
    with pytest.raises(GraphError, match="not a vertex"):
        g.with_endpoints((3.5, 3), (15, 4))


@pytest.mark.parametrize("scenario", ["20-17", "30-35"])
def test_shortest_path_is_dijkstras(scenario):
    g = build_graph(generate_scenario(scenario, seed=0))
    path = g.shortest_path()
    assert path[0] == g.start and path[-1] == g.goal
    assert g.path_length(path) == pytest.approx(
        nx.dijkstra_path_length(g.to_networkx(), g.start, g.goal, weight="weight")
    )


def _wall(f: float) -> Environment:
    """The 20 x 20 scene with a wall from the bottom edge, every length times ``f``."""
    return Environment(
        bounds=(0, 0, 20 * f, 20 * f),
        obstacles=[box(9 * f, 0, 11 * f, 16 * f)],
        start=(2 * f, 2 * f),
        goal=(18 * f, 2 * f),
        name="wall",
    )


@pytest.mark.parametrize("kind", ["knn", "grid8"])
@pytest.mark.parametrize("f", [1e-12, 1e-6, 1e6])
def test_a_scaled_scene_gives_the_same_graph_and_the_same_paths_scaled(kind, f):
    """Geometry has no scale: every tolerance is relative to the domain (at 1e-10 the absolute
    ones planned through the wall, at 1e-11 merged start and goal, at 1e-13 joined everything)."""
    from qiskit_astar import plan

    results = []
    for scale in (1.0, f):
        env = _wall(scale)
        g = build_graph(env, GraphConfig(kind=kind, resolution=scale))
        r = plan(env, graph=g, planner="euclidean")
        results.append(
            (g.num_nodes, len(g.edges), r.length / scale, r.optimal_length / scale, r.exact_length / scale)
        )
    (n1, e1, *lengths1), (n2, e2, *lengths2) = results
    assert (n1, e1) == (n2, e2)
    assert lengths2 == pytest.approx(lengths1, rel=1e-9)
    assert lengths1[0] > 2 * 16  # around the wall: never through it (the straight line is 16)


@pytest.mark.parametrize("side", [1e-300, 1e-101, 1e101])
def test_a_domain_whose_size_a_float_cannot_compute_with_is_refused(tmp_path, side):
    from qiskit_astar.io import load_geojson

    path = tmp_path / "tiny.geojson"
    path.write_text(json.dumps({"type": "FeatureCollection", "bbox": [0, 0, side, side], "features": []}))
    with pytest.raises(InputError, match=r"must each lie in \[1e-100, 1e\+100\]"):
        load_geojson(path, start=(0, 0), goal=(side / 2, side / 2))
