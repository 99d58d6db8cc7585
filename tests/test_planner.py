from __future__ import annotations

import math

import pytest
from _contract import PLAN_JSON_KEYS
from shapely.geometry import box

from qiskit_astar import (
    BackendConfig,
    CQRWConfig,
    Environment,
    QAOAConfig,
    generate_scenario,
    get_backend,
    plan,
)
from qiskit_astar.planner import PLANNERS, get_planner


@pytest.mark.parametrize("name", ["20-17", "20-30", "30-35"])
def test_plan_reports_optima(name):
    env = generate_scenario(name, seed=1)
    r = plan(env, planner="euclidean")
    assert r.length == pytest.approx(r.optimal_length)
    assert r.exact_length <= r.optimal_length + 1e-9
    assert r.exact_length >= math.dist(env.start, env.goal) - 1e-9
    d = r.to_dict()
    assert set(PLAN_JSON_KEYS) <= set(d)
    assert set(d["seconds"]) >= {"graph", "heuristic", "search", "total"}


def test_unknown_planner():
    with pytest.raises(ValueError, match="unknown planner 'dfs'; choose one of zero, euclidean"):
        plan(generate_scenario("20-17", seed=0), planner="dfs")


def test_registry_is_the_one_list_of_planners():
    ours = [n for n, p in PLANNERS.items() if p.origin == "qiskit-astar"]  # plugins come after
    assert ours == ["zero", "euclidean", "octile", "influence", "qaoa", "cqrw"] == list(PLANNERS)[:6]
    assert [n for n in ours if PLANNERS[n].quantum] == ["qaoa", "cqrw"]
    assert PLANNERS["qaoa"].config is QAOAConfig and PLANNERS["cqrw"].config is CQRWConfig


def test_presets_under_settings():
    cqrw = get_planner("cqrw")
    hw = cqrw.make_config("hardware")
    assert (hw.qubits, hw.steps, hw.formula.value) == (2, 1, "lie")
    assert cqrw.make_config("hardware", steps=2).steps == 2  # a given setting wins over the preset
    assert cqrw.make_config().qubits == CQRWConfig().qubits
    with pytest.raises(ValueError, match="p is no setting of cqrw; its settings are alpha, beta"):
        cqrw.make_config(p=2)
    with pytest.raises(ValueError, match="preset must be one of default, hardware for cqrw, got 'fast'"):
        cqrw.make_config("fast")
    with pytest.raises(ValueError, match="planner 'euclidean' takes no settings, got p"):
        get_planner("euclidean").make_config(p=2)


def test_plan_takes_a_config_object_or_a_mapping(tmp_path):
    env = generate_scenario("20-17", seed=0)
    a = plan(env, planner="cqrw", backend="exact", config=CQRWConfig(qubits=3))
    b = plan(env, planner="cqrw", backend="exact", config={"qubits": 3})
    assert a.path == b.path and a.stats.cqrw["qubits"] == 3
    with pytest.raises(TypeError, match="config of cqrw must be a CQRWConfig or a mapping, got QAOAConfig"):
        plan(env, planner="cqrw", backend="exact", config=QAOAConfig())


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"env": "20-17"}, "plan\\(\\) env must be an Environment, got str"),
        ({"planner": 3}, "planner must be a str, got int"),
        ({"graph": "knn"}, "plan\\(\\) graph must be a Graph or GraphConfig, got str"),
        (
            {"planner": "qaoa", "backend": 7},
            "plan\\(\\) backend must be a name, a BackendConfig, a Runner, .* got int",
        ),
    ],
)
def test_python_api_type_errors_name_the_argument(kwargs, match):
    args = {"env": generate_scenario("20-17", seed=0), **kwargs}
    with pytest.raises(TypeError, match=match):
        plan(**args)


def test_plan_leaves_a_given_backend_open_and_counts_its_jobs():
    env = Environment(bounds=(0, 0, 6, 6), obstacles=[box(2.5, 1, 3.5, 5)], start=(1, 3), goal=(5, 3))
    backend = get_backend("aer", disk_cache=False)
    first = plan(env, planner="cqrw", preset="hardware", backend=backend)
    second = plan(env, planner="cqrw", preset="hardware", backend=backend)
    assert first.jobs == 1 and backend.usage.jobs == 2 and second.path == first.path
    made = plan(env, planner="cqrw", preset="hardware", backend=BackendConfig(name="aer", disk_cache=False))
    assert made.path == first.path and made.jobs == 1
    assert first.length >= first.optimal_length and math.isclose(made.length, first.length)


def test_plan_takes_a_heuristic_built_for_the_graph():
    from qiskit_astar import build_graph, generate_scenario
    from qiskit_astar.heuristics import AffineHeuristic, EuclideanHeuristic

    env = generate_scenario("20-30", seed=0)
    g = build_graph(env)
    same = plan(env, planner=AffineHeuristic(g, weight=1.0), graph=g)
    euclid = plan(env, planner="euclidean", graph=g)
    assert (same.length, same.expansions, same.path) == (euclid.length, euclid.expansions, euclid.path)
    assert plan(env, planner=AffineHeuristic(g, weight=1.0, name="w1"), graph=g).planner == "w1"
    with pytest.raises(TypeError, match="must be a heuristic built for the Graph passed as graph="):
        plan(env, planner=EuclideanHeuristic(g))  # no graph= : which graph would it be?
