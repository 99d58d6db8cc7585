"""The three schedules: with the same values, the same search; frontier in few batches."""

from __future__ import annotations

import json

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from shapely.geometry import box

from qiskit_astar import (
    SCENARIOS,
    Environment,
    GraphConfig,
    build_graph,
    generate_scenario,
    load_movingai_map,
    plan,
)
from qiskit_astar.cli import main
from qiskit_astar.heuristics import HeuristicStats
from qiskit_astar.result import References
from qiskit_astar.search import astar


@pytest.mark.parametrize("planner", ["qaoa", "cqrw"])
@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_frontier_searches_as_lazy_does(name, planner, tmp_path):
    env = generate_scenario(name, seed=0)
    graph = build_graph(env)
    runs = {  # a device's batch size (48): the one whose rows cost QPU time
        s: plan(
            env,
            planner=planner,
            graph=graph,
            backend="exact",
            schedule=s,
            batch_rows=48 if s == "frontier" else None,
            cache_dir=str(tmp_path),
        )
        for s in ("lazy", "frontier", "eager")
    }
    lazy, frontier = runs["lazy"], runs["frontier"]
    for r in runs.values():
        assert (r.path, r.expansions, r.reopenings) == (lazy.path, lazy.expansions, lazy.reopenings)
    assert frontier.heuristic_batches <= max(lazy.heuristic_batches / 4, 4)
    assert frontier.heuristic_evaluations <= min(2 * lazy.heuristic_evaluations, len(graph.reachable))


def test_frontier_on_aer_jobs_and_rows(tmp_path):
    """30-35 seed 0, QAOA-A* on aer: lazy's path in at most a fifth of its jobs, <= 2x its rows."""
    env = generate_scenario("30-35", seed=0)
    graph = build_graph(env)
    lazy = plan(env, planner="qaoa", graph=graph, backend="aer", schedule="lazy", cache_dir=str(tmp_path))
    front = plan(env, planner="qaoa", graph=graph, backend="aer", batch_rows=48, cache_dir=str(tmp_path))
    assert front.schedule == "frontier" and front.path == lazy.path and front.expansions == lazy.expansions
    assert front.jobs == front.heuristic_batches <= max(lazy.jobs / 5, 3)
    assert front.circuits <= 2 * lazy.circuits


class _Wobbly:
    """Inadmissible and inconsistent, deterministic: d(n, g) times a per-node factor in [1, 3]."""

    name = "wobbly"
    default_schedule = "lazy"

    def __init__(self, g, seed):
        self.values = g.distances_to_goal() * np.random.default_rng(seed).uniform(1, 3, g.num_nodes)
        self.calls = 0

    def evaluate(self, nodes):
        self.calls += 1
        return self.values[np.asarray(nodes, dtype=int)]

    def stats(self):
        return HeuristicStats()


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    size=st.integers(5, 14),
    boxes=st.lists(
        st.tuples(
            st.floats(0, 12, allow_subnormal=False),
            st.floats(0, 12, allow_subnormal=False),
            st.floats(0.3, 4),
            st.floats(0.3, 4),
        ),
        max_size=5,
    ),
    seed=st.integers(0, 1000),
    rows=st.integers(1, 64),
    kind=st.sampled_from(["knn", "grid8"]),
)
def test_property_same_path_and_expansions_on_random_graphs(size, boxes, seed, rows, kind):
    obstacles = [box(x, y, x + w, y + h) for x, y, w, h in boxes]
    union = shapely.union_all(obstacles) if obstacles else shapely.Polygon()
    assume(not union.intersects(shapely.Point(0, 0)) and not union.intersects(shapely.Point(size, size)))
    env = Environment(bounds=(0, 0, size, size), obstacles=obstacles, start=(0, 0), goal=(size, size))
    g = build_graph(env, GraphConfig(kind=kind))
    assume(g.connected())
    lazy = astar(g, _Wobbly(g, seed), schedule="lazy")
    front = astar(g, _Wobbly(g, seed), schedule="frontier", batch_rows=rows)
    assert front.path == lazy.path and front.cost == lazy.cost
    assert front.stats.expansions == lazy.stats.expansions and front.stats.reopenings == lazy.stats.reopenings
    assert front.stats.heuristic_batches <= lazy.stats.heuristic_batches
    assert front.stats.heuristic_evaluations <= len(g.reachable)


def test_frontier_evaluates_a_fraction_of_maze512(movingai):
    """The eager schedule evaluated all 253,792 reachable nodes of maze512 (4-5 minutes)."""
    env = load_movingai_map(movingai / "maze512-32-9.map", start=(417, 203), goal=(452, 413))
    g = build_graph(env, GraphConfig(kind="grid8"))
    refs = References(optimal_length=g.optimal_length(), exact_length=None, seconds=0.0)
    r = plan(env, planner="qaoa", graph=g, refs=refs, backend="exact", use_cache=False)
    assert r.schedule == "frontier" and r.heuristic_evaluations < len(g.reachable) / 5
    assert r.optimal_length == pytest.approx(700.2863, abs=1e-3)  # the published optimum
    assert r.optimal_length <= r.length <= (1 + 8 * 0.1) * r.optimal_length


def test_scen_with_a_quantum_planner_reports_ratios(capsys, movingai):
    code = main(
        [
            "scen",
            str(movingai / "arena.map"),
            str(movingai / "arena.map.scen"),
            "--graph",
            "grid8",
            "--planner",
            "qaoa",
            "--backend",
            "exact",
            "--limit",
            "10",
            "--json",
        ]
    )
    d = json.loads(capsys.readouterr().out)
    assert code == 0 and d["problems"] == 10 and d["planner"] == "qaoa"
    assert 1 - 1e-6 <= d["mean_ratio"] <= d["worst_ratio"] <= 1.8  # published lengths have 8 decimals
    assert d["jobs"] == 0 and d["heuristic_evaluations"] > 10  # exact: no circuits, a row per node


def test_job_plan_of_the_frontier_is_the_exact_search(monkeypatch):
    from qiskit_astar import get_backend
    from qiskit_astar.planner import get_planner

    env = generate_scenario("20-17", seed=0)
    graph = build_graph(env)
    cqrw = get_planner("cqrw")
    config = cqrw.make_config("hardware")
    device = get_backend("fake:FakeManilaV2", shots=100)
    jp = cqrw.job_plan(graph, config, device, schedule="frontier")
    jp_rows = device.frontier_rows  # the device's batch size, 48
    ideal = plan(env, planner="cqrw", graph=graph, config=config, backend="aer", batch_rows=jp_rows)
    assert (jp.heuristic_jobs, jp.rows) == (ideal.jobs, ideal.circuits)  # the goal is never sent
    assert jp.max_rows == len(graph.reachable) - 1 and jp.max_qpu_seconds >= jp.estimated_qpu_seconds


def test_frontier_batch_size_is_the_backends():
    env = generate_scenario("30-35", seed=0)
    graph = build_graph(env)
    sim = plan(env, planner="cqrw", graph=graph, backend="exact")
    device = plan(env, planner="cqrw", graph=graph, backend="exact", batch_rows=48)
    assert (sim.batch_rows, device.batch_rows) == (256, 48)
    assert sim.path == device.path and sim.expansions == device.expansions  # the same search
    assert sim.heuristic_batches < device.heuristic_batches  # fewer jobs where a job costs more than a row
    from qiskit_astar import get_backend

    assert get_backend("fake:FakeManilaV2").frontier_rows == 48 and get_backend("aer").frontier_rows == 256
    assert plan(env, graph=graph).batch_rows is None  # eager: no batches to size
