"""A user's BaseSamplerV2 or BaseEstimatorV2 as the backend: against the exact model, Qiskit's
Statevector and the primitive's own standard errors."""

from __future__ import annotations

import numpy as np
import pytest
from _oracles import assert_within_shot_noise, small_circuit
from qiskit import QuantumCircuit
from qiskit.primitives import StatevectorEstimator, StatevectorSampler
from qiskit.quantum_info import SparsePauliOp, Statevector
from qiskit_aer.primitives import EstimatorV2 as AerEstimator

from qiskit_astar import GraphConfig, build_graph, generate_scenario, get_backend, plan
from qiskit_astar.backends.provenance import object_options
from qiskit_astar.heuristics import ParameterCache, find_parameters
from qiskit_astar.models import QAOAModel
from qiskit_astar.planner import PLANNERS

ENV = generate_scenario("20-17", seed=0)
COARSE = build_graph(
    ENV, GraphConfig(resolution=2.5)
)  # 68 nodes: StatevectorEstimator runs rows x observables


def test_estimator_probabilities_through_z_strings_equal_statevector():
    qc = small_circuit()
    rows = np.random.default_rng(0).uniform(-3, 3, (5, 6))
    est = get_backend(StatevectorEstimator()).probabilities(qc, rows)
    ref = np.array([Statevector(qc.assign_parameters(r)).probabilities() for r in rows])
    np.testing.assert_allclose(est.values, ref, atol=1e-12)
    assert est.stderr is None and est.shots is None  # exact estimator: exact values


def test_sampler_values_lie_within_its_standard_errors():
    qc = small_circuit()
    rows = np.random.default_rng(1).uniform(-3, 3, (40, 6))
    obs = [SparsePauliOp("IIZ"), SparsePauliOp("ZZI")]
    runner = get_backend(StatevectorSampler(seed=7, default_shots=4000))
    est = runner.expectation_values(qc, rows, obs)
    assert est.shots == 4000 and runner.usage.shots == 40 * 4000 and runner.usage.jobs == 1
    assert_within_shot_noise(qc, rows, obs, est)


@pytest.mark.parametrize("planner,preset,graph", [("qaoa", "default", COARSE), ("cqrw", "hardware", None)])
def test_statevector_estimator_plans_the_exact_path(planner, preset, graph):
    exact = plan(ENV, planner=planner, preset=preset, graph=graph, backend="exact")
    est = StatevectorEstimator()
    r = plan(ENV, planner=planner, preset=preset, graph=graph, backend=est)
    assert r.path_nodes == exact.path_nodes and r.expansions == exact.expansions
    assert r.stats.device_error["max"] < 1e-9
    assert r.backend == "estimator:StatevectorEstimator" and r.shots == 0
    assert r.stats.backend_settings["primitive"]["class"].endswith("StatevectorEstimator")
    # the caller's object is still usable, and still has its own settings
    assert est.default_precision == 0.0
    (res,) = est.run([(QuantumCircuit(1), SparsePauliOp("Z"))]).result()
    assert float(res.data.evs) == pytest.approx(1.0)


@pytest.mark.parametrize("planner,preset,graph", [("qaoa", "default", COARSE), ("cqrw", "hardware", None)])
def test_seeded_sampler_plans_within_its_shot_noise(planner, preset, graph):
    exact = plan(ENV, planner=planner, preset=preset, graph=graph, backend="exact")
    r = plan(ENV, planner=planner, preset=preset, graph=graph, backend=StatevectorSampler(seed=11))
    assert r.path_nodes == exact.path_nodes  # seeded: this run's noise does not reorder the nodes
    assert r.shots == 1024 * r.circuits  # the sampler's own default shots, as returned
    again = plan(ENV, planner=planner, preset=preset, graph=graph, backend=StatevectorSampler(seed=11))
    assert again.stats.device_error == r.stats.device_error  # seeded: reproducible


def test_sampler_shots_go_into_the_pub_not_into_its_options():
    sampler = StatevectorSampler(seed=1)
    before = object_options(sampler)
    r = plan(ENV, planner="cqrw", preset="hardware", backend=get_backend(sampler, shots=100))
    assert r.shots == 100 * r.circuits and object_options(sampler) == before


def test_estimator_refuses_qaoa_backend_optimisation_naming_what_to_pass():
    with pytest.raises(
        ValueError, match=r"qaoa with optimize_on='backend' .* pass a BaseSamplerV2 or a BackendV2"
    ):
        plan(ENV, planner="qaoa", config={"optimize_on": "backend"}, backend=StatevectorEstimator())


def test_settings_that_a_primitive_keeps_itself_are_refused():
    with pytest.raises(ValueError, match="twirling applies to .*, not to StatevectorSampler"):
        get_backend(StatevectorSampler(), twirling=True)
    with pytest.raises(
        ValueError, match="shots applies to sampling backends .*, not to StatevectorEstimator"
    ):
        get_backend(StatevectorEstimator(), shots=100)
    for seed in (3, 0):  # 0 is a seed too: refused, never ignored
        with pytest.raises(
            ValueError, match="seed applies to backends we seed .*, not to StatevectorSampler"
        ):
            get_backend(StatevectorSampler(), seed=seed)
    with pytest.raises(TypeError, match="unknown settings colour"):
        get_backend(StatevectorSampler(), colour=1)


def test_two_samplers_never_share_a_qaoa_parameter_cache_entry(tmp_path):
    model = QAOAModel(COARSE, PLANNERS["qaoa"].make_config(optimize_on="backend"))
    cache = ParameterCache(tmp_path)
    first, status1 = find_parameters(model, get_backend(StatevectorSampler(seed=1)), cache=cache)
    again, status2 = find_parameters(model, get_backend(StatevectorSampler(seed=1)), cache=cache)
    other, status3 = find_parameters(model, get_backend(StatevectorSampler(seed=2)), cache=cache)
    assert (status1, status2, status3) == ("miss", "hit", "miss")
    assert again == first and other != first
    assert len(list((tmp_path / "qaoa").glob("*.json"))) == 2


def test_aer_estimator_options_are_recorded():
    est = AerEstimator(options={"default_precision": 0.01, "run_options": {"seed": 5}})
    described = get_backend(est).describe()
    assert described["options"]["options"]["default_precision"] == 0.01
    assert described["options"]["options"]["run_options"] == {"seed": 5}
    other = get_backend(AerEstimator(options={"default_precision": 0.02})).describe()
    assert other != described
