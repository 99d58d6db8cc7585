from __future__ import annotations

import json

import numpy as np
import pytest
from qiskit.circuit.library import DiagonalGate
from qiskit.quantum_info import Statevector, partial_trace

from qiskit_astar import SCENARIOS, Environment, build_graph, generate_scenario, plan
from qiskit_astar.backends import get_backend
from qiskit_astar.circuits.qaoa import NUM_QUBITS, QAOAConfig, QAOAModel, qaoa_template
from qiskit_astar.graph import GraphConfig
from qiskit_astar.heuristics import QAOAHeuristic


@pytest.fixture(scope="module")
def model():
    return QAOAModel(build_graph(generate_scenario("20-30", seed=0)), QAOAConfig(p=2))


GAMMA, BETA = np.array([0.8, 1.9]), np.array([0.4, 2.2])


def test_aer_equals_exact_on_every_node(model):
    nodes = np.arange(model.graph.num_nodes)
    rows = model.rows(nodes, GAMMA, BETA)
    aer = get_backend("aer", no_disk_cache=True)
    z = aer.expectation_values(model.template, rows, model.observables).values
    assert aer.usage.jobs == 1
    np.testing.assert_allclose(z, model.exact_z(rows), atol=1e-8)
    probs = aer.probabilities(model.template, rows).values
    np.testing.assert_allclose(probs, model.exact_probabilities(rows), atol=1e-8)


def test_aer_shots_within_five_standard_errors(model):
    rows = model.rows(np.arange(40), GAMMA, BETA)
    est = get_backend("aer-shots", shots=4000, seed=5).expectation_values(
        model.template, rows, model.observables
    )
    z = np.abs(est.values - model.exact_z(rows)) / np.maximum(est.stderr, 1e-9)
    assert z.max() < 5


def _rx0(a):
    return np.array([np.cos(a / 2), -1j * np.sin(a / 2)])


def _ry0(a):
    return np.array([np.cos(a / 2), np.sin(a / 2)])


def test_encoding_layer_gives_the_single_qubit_states_of_eq_19_21(model):
    node = 17
    rows = model.rows([node], np.zeros(2), np.zeros(2))  # no problem or mixer rotation
    state = Statevector(model.template.assign_parameters(rows[0]))
    g = model.graph
    (x, y), goal = g.points[node], g.points[g.goal]
    xmin, ymin, xmax, ymax = g.env.bounds
    xt, yt = (x - xmin) / (xmax - xmin), (y - ymin) / (ymax - ymin)
    theta = (np.arctan2(goal[1] - y, goal[0] - x) / (2 * np.pi)) % 1
    dist = np.hypot(*(goal - (x, y))) / np.hypot(xmax - xmin, ymax - ymin)
    expected = [
        _ry0(np.pi * xt),
        _rx0(np.pi * xt),
        _ry0(np.pi * yt),
        _rx0(np.pi * yt),
        _ry0(np.pi * theta),
        np.array([1, 0]),
        _ry0(np.pi * dist),
        np.array([1, 0]),
    ]
    for q, vec in enumerate(expected):
        rho = partial_trace(state, [k for k in range(NUM_QUBITS) if k != q]).data
        np.testing.assert_allclose(rho, np.outer(vec, vec.conj()), atol=1e-12)


def test_phase_layer_is_exp_minus_i_gamma_hp(model):
    """Against qiskit's DiagonalGate built straight from the cost diagonal (eq 15)."""
    node = np.array([23])
    cfg = QAOAModel(model.graph, QAOAConfig(p=1))
    rows = cfg.rows(node, [0.9], [0.0])
    ours = Statevector(cfg.template.assign_parameters(rows[0]))
    enc = cfg.template.copy_empty_like()
    for inst in cfg.template.data[:NUM_QUBITS]:
        enc.append(inst)
    ref = enc.assign_parameters({p: rows[0][list(cfg.template.parameters).index(p)] for p in enc.parameters})
    ref.append(DiagonalGate(list(np.exp(-1j * 0.9 * cfg.cost_diagonals(node)[0]))), range(8))
    assert ours.equiv(Statevector(ref))


def test_costs_scaled_with_empty_slots_at_one(model):
    costs = model.costs(np.arange(model.graph.num_nodes))
    assert costs.min() == 0 and costs.max() == 1
    degrees = np.diff(model.graph.adjacency.indptr)
    low = int(np.argmin(degrees))
    assert np.all(costs[low, degrees[low] :] == 1)


@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_path_within_the_bound_on_six_scenarios(name, tmp_path):
    r = plan(
        generate_scenario(name, seed=0),
        planner="qaoa",
        options={"backend": "exact", "cache_dir": str(tmp_path), "alpha": 0.5},
    )
    assert r.length <= (1 + 0.5 * 8) * r.optimal_length + 1e-9
    assert r.optimal_length <= r.length and r.extra["bound"] == 5.0


def test_second_plan_hits_the_cache(tmp_path):
    env = generate_scenario("20-17", seed=2)
    opts = {"backend": "aer", "cache_dir": str(tmp_path)}
    first = plan(env, planner="qaoa", options=opts)
    second = plan(env, planner="qaoa", options=opts)
    assert first.extra["cache"] == "miss" and first.extra["optimizer_evaluations"] > 0
    assert second.extra["cache"] == "hit" and second.extra["optimizer_evaluations"] == 0
    assert second.path == first.path
    other = plan(env, planner="qaoa", options={**opts, "p": 2})
    assert other.extra["cache"] == "miss"
    off = plan(env, planner="qaoa", options={**opts, "cache": False})
    assert off.extra["cache"] == "off"


def test_corrupt_parameter_cache_is_recomputed(tmp_path):
    g = build_graph(generate_scenario("20-17", seed=3))
    QAOAHeuristic(g, backend="exact", cache_dir=str(tmp_path))
    (entry,) = (tmp_path / "qaoa").glob("*.json")
    entry.write_text('{"gamma": [0.1')
    with pytest.warns(RuntimeWarning, match="ignoring corrupt QAOA parameter cache entry"):
        h = QAOAHeuristic(g, backend="exact", cache_dir=str(tmp_path))
    assert h.cache_status == "miss"
    assert json.loads(entry.read_text())["evaluations"] == h.optimizer_evaluations
    assert QAOAHeuristic(g, backend="exact", cache_dir=str(tmp_path)).cache_status == "hit"


def test_heuristic_is_zero_at_goal_and_within_bound(tmp_path):
    g = build_graph(generate_scenario("20-35", seed=1))
    h = QAOAHeuristic(g, backend="exact", alpha=0.3, cache_dir=str(tmp_path))
    values = h.evaluate(range(g.num_nodes))
    d = g.distances_to_goal()
    assert values[g.goal] == 0
    assert np.all(values >= d - 1e-12) and np.all(values <= (1 + 0.3 * 8) * d + 1e-12)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"p": 0}, r"QAOAConfig.p must be an integer >= 1, got 0"),
        ({"alpha": 10.5}, r"QAOAConfig.alpha must be in \[0, 10\], got 10.5"),
        ({"alpha": -1}, r"QAOAConfig.alpha must be in \[0, 10\], got -1"),
    ],
)
def test_bad_settings(kwargs, match):
    with pytest.raises(ValueError, match=match):
        QAOAConfig(**kwargs)


def test_too_many_neighbours_for_the_register():
    env = Environment(bounds=(0, 0, 20, 20), start=(0, 0), goal=(20, 20))
    g = build_graph(env, GraphConfig(k=300))
    with pytest.raises(ValueError, match=r"has \d+ neighbours, more than the 256 basis states"):
        QAOAModel(g, QAOAConfig())


def test_one_template_for_any_slot_count():
    a, b = qaoa_template(2, 8), qaoa_template(2, 20)
    assert a.num_parameters == b.num_parameters == 8 + 2 * 255 + 2
