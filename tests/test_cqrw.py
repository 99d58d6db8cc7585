from __future__ import annotations

import networkx as nx
import numpy as np
import pytest
import shapely
from qiskit import QuantumCircuit
from scipy.sparse import csr_matrix
from scipy.sparse.linalg import expm_multiply

from qiskit_astar import (
    SCENARIOS,
    BackendError,
    GraphConfig,
    GraphError,
    build_graph,
    generate_scenario,
    plan,
)
from qiskit_astar.backends import ExactBackend, get_backend
from qiskit_astar.circuits.cqrw import cqrw_template, even_y_paulis
from qiskit_astar.heuristics import CQRWHeuristic
from qiskit_astar.models import CQRWConfig, CQRWModel


@pytest.fixture(scope="module")
def model():
    return CQRWModel(build_graph(generate_scenario("20-30", seed=0)), CQRWConfig())


def test_aer_equals_the_exact_product_formula_on_every_node(model):
    rows = model.rows(np.arange(model.graph.num_nodes))
    aer = get_backend("aer", disk_cache=False)
    probs = aer.probabilities(model.template, rows).values
    assert aer.usage.jobs == 1
    np.testing.assert_allclose(probs, model.product_formula_probabilities(rows), atol=1e-8)
    np.testing.assert_allclose(probs.sum(axis=1), 1, atol=1e-10)


def test_hamiltonian_hermitian_and_ideal_walk_matches_expm_multiply(model):
    nodes = np.arange(0, model.graph.num_nodes, 7)
    hams, _ = model.hamiltonians(nodes)
    np.testing.assert_array_equal(hams, hams.transpose(0, 2, 1))
    ideal = model.reference_probabilities(model.rows(nodes))
    start = np.eye(model.size)[0].astype(complex)
    for h, p in zip(hams, ideal, strict=True):
        ref = np.abs(expm_multiply(-1j * model.config.time * csr_matrix(h), start)) ** 2
        np.testing.assert_allclose(p, ref, atol=1e-12)
    np.testing.assert_allclose(ideal.sum(axis=1), 1, atol=1e-12)


def test_laplacian_weights_follow_eq_29(model):
    g, cfg = model.graph, model.config
    node = 40
    hams, (loc,) = model.hamiltonians([node])
    lap = -hams[0] / cfg.gamma
    np.testing.assert_allclose(lap.sum(axis=1), 0, atol=1e-12)  # L = D - A has zero row sums
    i, j = np.argwhere(np.triu(-lap, 1) > 0)[0]
    u, v = loc[i], loc[j]
    dist = np.hypot(*(g.points[u] - g.points[v]))
    dg = g.distances_to_goal([u, v])
    d = g.env.obstacle_distances(g.points[[u, v]])
    infl = np.sum(1 / d**2, axis=1)  # eq 12, straight from the geometry
    expected = (1 + cfg.beta * abs(dg[0] - dg[1]) / dist) / (1 + cfg.lam * infl.sum() / 2) / dist
    assert -lap[i, j] == pytest.approx(expected)


def test_local_subgraph_is_the_nearest_by_hops(model):
    g = model.graph
    G = g.to_networkx()
    for node in (0, 55, g.start):
        loc = model.local_nodes(node)
        assert loc[0] == node and len(loc) == 16 and len(set(loc.tolist())) == 16
        hops = nx.single_source_shortest_path_length(G, node)
        worst_in = max(hops[int(v)] for v in loc)
        assert sum(1 for h in hops.values() if h < worst_in) <= 16  # no closer node left out


def test_aer_shots_within_five_standard_errors(model):
    rows = model.rows(np.arange(30))
    est = get_backend("aer-shots", shots=8000, seed=2).probabilities(model.template, rows)
    true = model.product_formula_probabilities(rows)
    big = true * 8000 >= 20
    z = np.abs(est.values - true)[big] / np.sqrt(true * (1 - true) / 8000)[big]
    assert z.max() < 5


@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_defaults_keep_trotter_error_below_one_percent(name):
    env = generate_scenario(name, seed=0)
    r = plan(env, planner="cqrw", backend="exact")
    assert r.stats.trotter_error <= 0.01
    g = build_graph(env)
    pts = np.asarray(r.path)
    segs = shapely.linestrings(np.stack((pts[:-1], pts[1:]), axis=1))
    assert not shapely.intersects(segs, env.union).any()  # collision-free
    assert r.length >= r.optimal_length - 1e-9 and r.optimal_length == pytest.approx(g.optimal_length())


def test_cqrw_plan_on_aer_counts_jobs():
    r = plan(generate_scenario("20-17", seed=1), planner="cqrw", backend="aer", schedule="eager")
    assert r.jobs == 1 and r.circuits == r.heuristic_evaluations - 1  # the goal needs no circuit
    f = plan(generate_scenario("20-17", seed=1), planner="cqrw", backend="aer")  # frontier: one job a batch
    assert f.schedule == "frontier" and f.jobs == f.heuristic_batches and f.path == r.path
    lazy = plan(
        generate_scenario("20-17", seed=1),
        planner="cqrw",
        schedule="lazy",
        backend="exact",
    )
    assert lazy.heuristic_batches > 1 and lazy.length == pytest.approx(r.length)


def test_shot_floor_keeps_h_finite():
    g = build_graph(generate_scenario("20-17", seed=0))
    h = CQRWHeuristic(CQRWModel(g, CQRWConfig()), get_backend("aer-shots", shots=64))
    values = h.evaluate(range(g.num_nodes))
    assert np.isfinite(values).all() and values[g.goal] == 0
    assert values.max() <= 0.2 * 2 * 64 + 0.8 * g.distances_to_goal().max() + 1e-9


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"qubits": 0}, r"CQRWConfig.qubits must be an integer in \[1, 6\], got 0"),
        ({"qubits": 7}, r"CQRWConfig.qubits must be an integer in \[1, 6\], got 7"),
        ({"time": 0}, r"CQRWConfig.time must be in \(0, 1e\+06\], got 0"),
        ({"time": -1.0}, r"CQRWConfig.time must be in \(0, 1e\+06\], got -1.0"),
        ({"steps": 0}, r"CQRWConfig.steps must be an integer in \[1, 64\], got 0"),
        ({"steps": 65}, r"CQRWConfig.steps must be an integer in \[1, 64\], got 65"),
        ({"gamma": float("nan")}, r"CQRWConfig.gamma must be in \(0, 1e\+06\], got nan"),
        ({"formula": "rk4"}, r"CQRWConfig.formula must be one of lie, suzuki2, got 'rk4'"),
        ({"alpha": 2}, r"CQRWConfig.alpha must be in \[0, 1\], got 2"),
    ],
)
def test_bad_settings(kwargs, match):
    with pytest.raises(ValueError, match=match):
        CQRWConfig(**kwargs)


def test_template_shape():
    assert len(even_y_paulis(4)) == 135  # real symmetric 16x16: 136 strings, identity dropped
    qc = cqrw_template(4, 2, "lie")
    assert qc.num_qubits == 4 and qc.num_parameters == 135
    # rows are built without the circuit: their columns must be its parameters in order
    assert [p.index for p in qc.parameters] == list(range(135))


def test_trotter_error_is_computed_once_per_plan_not_per_batch(model, monkeypatch):
    calls = []
    real = CQRWModel.product_formula_probabilities
    monkeypatch.setattr(
        CQRWModel,
        "product_formula_probabilities",
        lambda self, rows: calls.append(len(rows)) or real(self, rows),
    )
    h = CQRWHeuristic(model, ExactBackend(model))
    for chunk in np.array_split(np.arange(60), 6):  # six batches, as lazy A* makes them
        h.evaluate(chunk)
    assert calls == []
    first = h.stats().trotter_error
    assert h.stats().trotter_error == first and calls == [60]
    rows = model.rows(np.arange(60))
    expected = 0.5 * np.abs(
        model.product_formula_probabilities(rows) - model.reference_probabilities(rows)
    ).sum(1)
    assert first == pytest.approx(expected.max())


def test_vertices_graph_is_refused_with_a_message():
    g = build_graph(generate_scenario("20-17", seed=0), GraphConfig(kind="vertices"))
    with pytest.raises(
        GraphError, match="CQRW-A\\* uses the obstacle influence of eq 12, undefined on the vertices"
    ):
        CQRWModel(g, CQRWConfig())


def test_exact_backend_refuses_another_circuit(model):
    with pytest.raises(BackendError, match="cannot run the circuit 'other'"):
        ExactBackend(model).probabilities(QuantumCircuit(4, name="other"), np.zeros((1, 0)))


@pytest.mark.parametrize(("qubits", "formula"), [(2, "lie"), (3, "suzuki2")])
def test_pauli_product_rotations_are_the_ladders_unitary(qubits, formula):
    """Regression: the same unitary whichever way each rotation is written."""
    from qiskit.quantum_info import Operator

    ladder = cqrw_template(qubits, 2, formula, "ladder")
    ppr = cqrw_template(qubits, 2, formula, "ppr")
    values = np.random.default_rng(qubits).uniform(-1, 1, ladder.num_parameters)
    u = Operator(ladder.assign_parameters(values)).data
    np.testing.assert_allclose(Operator(ppr.assign_parameters(values)).data, u, atol=1e-12)


@pytest.mark.parametrize("preset", ["default", "hardware"])
def test_each_preset_uses_the_smaller_rotations_on_fake_fez(preset):
    from qiskit.transpiler import generate_preset_pass_manager
    from qiskit_ibm_runtime.fake_provider import FakeFez

    from qiskit_astar.planner import get_planner

    config = get_planner("cqrw").make_config(preset)
    pm = generate_preset_pass_manager(optimization_level=2, backend=FakeFez(), seed_transpiler=0)

    def two_qubit_gates(rotations):
        qc = cqrw_template(config.qubits, config.steps, config.formula, rotations).copy()
        qc.measure_all()
        return sum(1 for i in pm.run(qc).data if len(i.qubits) == 2 and i.operation.name != "barrier")

    other = "ladder" if config.rotations.value == "ppr" else "ppr"
    assert two_qubit_gates(config.rotations) < two_qubit_gates(other)
