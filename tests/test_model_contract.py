"""The plugin contract as types, checked where it is declared: a model's column order of rows
(bound as the model declares, not as Qiskit sorts the template's parameters), its exact
reference, the builders' signatures; refusals name the plugin and what it lacks."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
import pytest
from qiskit import QuantumCircuit
from qiskit.circuit import Parameter
from qiskit.quantum_info import SparsePauliOp, Statevector

from qiskit_astar import (
    PLANNERS,
    ExactModel,
    Model,
    QuantumHeuristic,
    QuantumPlanner,
    build_graph,
    generate_scenario,
    plan,
)
from qiskit_astar.backends import get_backend
from qiskit_astar.cli import main
from qiskit_astar.exceptions import InvalidType, InvalidValue, PluginError


@dataclass(frozen=True, kw_only=True)
class TwoConfig:
    alpha: float = 0.2

    def to_dict(self):
        return asdict(self)


class TwoModel:
    """Two angles; the template uses ``theta`` first, but Qiskit sorts ``phi`` before it."""

    def __init__(self, graph, config, *, declare=True, reference=True):
        self.graph, self.config = graph, config
        self.theta, self.phi = Parameter("theta"), Parameter("phi")
        self.template = QuantumCircuit(1)
        self.template.ry(self.theta, 0)
        self.template.rz(self.phi, 0)
        self.template.ry(self.phi / 2, 0)
        if declare:
            self.parameters = (self.theta, self.phi)
        if not reference:
            self.reference_probabilities = None

    def rows(self, nodes):
        influence = self.graph.influence_of(np.asarray(nodes, dtype=np.intp))
        return np.column_stack((math.pi * np.minimum(1, influence), np.full(len(nodes), 0.3)))

    def reference_probabilities(self, rows):
        bound = [self.template.assign_parameters({self.theta: t, self.phi: f}) for t, f in rows]
        return np.array([Statevector(qc).probabilities() for qc in bound])


class TwoHeuristic(QuantumHeuristic):
    name = "two"

    def rows(self, nodes):
        return self.model.rows(nodes)

    def values(self, nodes, rows):
        z = self.backend.expectation_values(self.model.template, rows, ["Z"]).values[:, 0]
        return self._h(nodes, z)

    def exact_values(self, nodes, rows):
        p = self.model.reference_probabilities(rows)
        return self._h(nodes, p[:, 0] - p[:, 1])

    def _h(self, nodes, z):
        return self.graph.distances_to_goal(nodes) * (1 + self.config.alpha * (1 - z) / 2)


def _planner(name="two", **model_options):
    return QuantumPlanner(
        name=name,
        summary="two angles (a notebook's plugin)",
        heuristic=TwoHeuristic,
        build=lambda model, backend, *, seed, cache: TwoHeuristic(model, backend),
        config=TwoConfig,
        model=lambda graph, config: TwoModel(graph, config, **model_options),
        exact=model_options.get("reference", True),
    )


@pytest.fixture
def registry():
    PLANNERS.reload()
    yield PLANNERS
    PLANNERS.reload()


def test_rows_bind_in_the_models_declared_order_on_aer(registry):
    registry.register(_planner())
    r = plan(generate_scenario("20-17", seed=0), planner="two", backend="aer")
    assert r.stats.device_error["max"] < 1e-12 and r.stats.device_error["spread"] > 0.01


def test_declared_order_against_statevector_on_sampling_runner(registry):
    g = build_graph(generate_scenario("20-17", seed=0))
    spec = _planner()
    model = spec.checked_model(g, spec.make_config())
    rows = model.rows(np.arange(1, 9))
    oracle = [
        Statevector(model.template.assign_parameters({model.theta: t, model.phi: f}))
        .expectation_value(SparsePauliOp("Z"))
        .real
        for t, f in rows
    ]
    with get_backend("aer-shots", shots=20000, seed=3) as be:
        est = be.expectation_values(model.template, rows, ["Z"])
    assert np.allclose(est.values[:, 0], oracle, atol=5 * np.max(est.stderr))


def test_an_undeclared_order_of_several_parameters_is_refused_at_registration(registry):
    with pytest.raises(PluginError, match=r"'two'.*2 parameters \(phi, theta.*declare model.parameters"):
        registry.register(_planner(declare=False))
    assert "two" not in registry


def test_a_model_without_the_exact_reference_is_refused_naming_it(registry):
    planner = _planner(reference=False)
    strict = QuantumPlanner(**{**planner.__dict__, "exact": True})
    with pytest.raises(PluginError, match=r"'two'.*TwoModel has no reference_probabilities"):
        registry.register(strict)
    registry.register(planner)  # declared without one: it plans on circuit backends only
    env = generate_scenario("20-17", seed=0)
    assert plan(env, planner="two", backend="aer").length > 0
    with pytest.raises(InvalidValue, match="'two' has no exact reference"):
        plan(env, planner="two", backend="exact")


def _large_graphs_undeclared(graph, config):
    """Declares its order on the small probe graph only: it breaks at plan time."""
    return TwoModel(graph, config, declare=graph.num_nodes < 100)


def _fails_on_large_graphs(graph, config):
    if graph.num_nodes >= 100:
        raise ValueError("too many nodes for this model")
    return TwoModel(graph, config)


@pytest.mark.parametrize(
    ("model", "message"),
    [(_large_graphs_undeclared, "declare model.parameters"), (_fails_on_large_graphs, "too many nodes")],
)
def test_the_cli_reports_a_plugin_failing_in_a_plan_as_the_plugins_exit_2(registry, capsys, model, message):
    registry.register(QuantumPlanner(**{**_planner().__dict__, "model": model}))
    assert main(["plan", "--scenario", "20-17", "--planner", "two", "--backend", "aer"]) == 2
    err = capsys.readouterr().err
    assert "planner plugin 'two' (from module " in err and message in err
    assert "Traceback" not in err and "internal error" not in err


def test_registering_the_same_planner_twice_is_fine_and_another_needs_replace(registry):
    registry.register(_planner())
    registry.register(_planner())  # a notebook cell run again
    other = QuantumPlanner(**{**_planner().__dict__, "summary": "x", "heuristic": QuantumHeuristic})
    registry.register(other, replace=True)
    assert registry["two"].heuristic is QuantumHeuristic


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("build", lambda model: None, r"build must take \(model, backend, seed=\.\.\., cache=\.\.\.\)"),
        ("model", lambda graph: None, r"model must take \(graph, config\)"),
        ("setup", lambda: (0, ""), r"setup must take \(config\)"),
        ("config", dict, "config must be a dataclass"),
    ],
)
def test_builders_of_the_wrong_signature_are_refused_when_declared(field, value, message):
    with pytest.raises(InvalidType, match=message):
        QuantumPlanner(**{**_planner().__dict__, field: value})


def test_the_models_satisfy_the_protocols():
    g = build_graph(generate_scenario("20-17", seed=0))
    for name in ("qaoa", "cqrw"):
        spec = PLANNERS[name]
        model = spec.checked_model(g, spec.make_config())
        assert isinstance(model, Model) and isinstance(model, ExactModel)
        assert [p.name for p in model.parameters] == [p.name for p in model.template.parameters]
