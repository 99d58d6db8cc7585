"""The exact optimum without all-pairs visibility, against an all-pairs oracle."""

from __future__ import annotations

import math

import networkx as nx
import numpy as np
import pytest
import shapely
from shapely.geometry import box

from qiskit_astar import SCENARIOS, Environment, GraphError, build_graph, generate_scenario, plan
from qiskit_astar.graph import GraphConfig
from qiskit_astar.visibility import exact_shortest_path, free_space, visible


def _oracle_length(env: Environment) -> float:
    """Dijkstra (networkx) over corners + start + goal, every pair tested with shapely's
    covered_by against the closed free space and refused through a pinch point."""
    space = free_space(env)
    pts = np.vstack((space.corners, env.start, env.goal))
    g = nx.Graph()
    for i in range(len(pts)):
        for j in range(i + 1, len(pts)):
            seg = shapely.LineString([pts[i], pts[j]])
            if shapely.covered_by(seg, space.region) and not (
                len(space.pinch) and seg.intersects(shapely.MultiPoint(space.pinch))
            ):
                g.add_edge(i, j, weight=math.dist(pts[i], pts[j]))
    return nx.dijkstra_path_length(g, len(pts) - 2, len(pts) - 1)


def _length(path: np.ndarray) -> float:
    return float(np.hypot(*np.diff(path, axis=0).T).sum())


def _squares(size: int, seed: int) -> Environment:
    rng = np.random.default_rng([seed, size])
    obstacles = []
    while len(obstacles) < size:
        s = float(rng.integers(1, 4))
        x, y = rng.uniform(0, size - s, 2).round()
        if min(math.dist((x, y), (1, 1)), math.dist((x + s, y + s), (size - 1, size - 1))) > 2:
            obstacles.append(box(x, y, x + s, y + s))  # squares that share edges and corners
    return Environment(
        bounds=(0, 0, size, size), obstacles=obstacles, start=(1, 1), goal=(size - 1, size - 1)
    )


SCENES = [generate_scenario(n, seed=s) for n in SCENARIOS for s in (0, 1)] + [
    _squares(16, s) for s in range(4)
]


@pytest.mark.parametrize("env", SCENES, ids=lambda e: e.name or "squares")
def test_exact_path_has_the_oracles_length_and_is_free(env):
    g = build_graph(env)
    for through in (None, g.points[g.shortest_path()]):  # with and without the ellipse bound
        path = exact_shortest_path(env, through=through)
        assert _length(path) == pytest.approx(_oracle_length(env), abs=1e-9)
        assert tuple(path[0]) == env.start and tuple(path[-1]) == env.goal
        segs = shapely.linestrings(np.stack((path[:-1], path[1:]), axis=1))
        assert shapely.covered_by(segs, free_space(env).region).all()
    assert build_graph(env, GraphConfig(kind="vertices")).optimal_length() == pytest.approx(_length(path))


def test_plan_reports_the_exact_optimum():
    env = generate_scenario("30-35", seed=0)
    assert plan(env).exact_length == pytest.approx(_oracle_length(env), abs=1e-9)


def test_visible_agrees_with_covered_by_on_random_segments():
    env = _squares(16, 0)
    space = free_space(env)
    rng = np.random.default_rng(1)
    corners = space.corners
    a, b = corners[rng.integers(0, len(corners), 400)], corners[rng.integers(0, len(corners), 400)]
    keep = np.any(a != b, axis=1)
    a, b = a[keep], b[keep]
    segs = shapely.linestrings(np.stack((a, b), axis=1))
    expected = shapely.covered_by(segs, space.region) & ~shapely.intersects(
        segs, shapely.multipoints(space.pinch)
    )
    assert (visible(space, a, b) == expected).all()
    assert expected.any() and not expected.all()


def test_zero_width_passage_and_unreachable_goal():
    env = Environment(
        bounds=(0, 0, 4, 4), obstacles=[box(1, 1, 2, 2), box(2, 2, 3, 3)], start=(1, 3), goal=(3, 1)
    )
    assert _length(exact_shortest_path(env)) > math.dist((1, 3), (3, 1)) + 0.1
    wall = Environment(bounds=(0, 0, 10, 10), obstacles=[box(4, 0, 6, 10)], start=(1, 1), goal=(9, 1))
    with pytest.raises(GraphError, match="cannot be reached"):
        exact_shortest_path(wall)
    free = Environment(bounds=(0, 0, 5, 5), obstacles=[], start=(1, 1), goal=(4, 5))
    assert exact_shortest_path(free).tolist() == [[1.0, 1.0], [4.0, 5.0]]
