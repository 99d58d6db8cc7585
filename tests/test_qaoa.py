from __future__ import annotations

import json

import networkx as nx
import numpy as np
import pytest
from qiskit.circuit.library import DiagonalGate
from qiskit.quantum_info import Operator, Statevector, partial_trace
from scipy.optimize import minimize

from qiskit_astar import (
    SCENARIOS,
    BackendConfig,
    Environment,
    GraphError,
    build_graph,
    generate_scenario,
    plan,
)
from qiskit_astar.backends import ExactBackend, get_backend
from qiskit_astar.circuits.qaoa import qaoa_template
from qiskit_astar.circuits.shape import NUM_QUBITS
from qiskit_astar.graph import GraphConfig
from qiskit_astar.heuristics import ParameterCache, QAOAHeuristic, find_parameters
from qiskit_astar.heuristics.qaoa_parameters import ParameterSource
from qiskit_astar.models import QAOAConfig, QAOAModel


def _heuristic(graph, cache_dir, **config):
    """The QAOA-A* heuristic on the exact backend, parameters from the cache in ``cache_dir``."""
    model = QAOAModel(graph, QAOAConfig(**config))
    backend = ExactBackend(model)
    params, status = find_parameters(model, backend, cache=ParameterCache(cache_dir))
    return QAOAHeuristic(model, backend, params, provenance=status)


@pytest.fixture(scope="module")
def model():
    return QAOAModel(build_graph(generate_scenario("20-30", seed=0)), QAOAConfig(p=2, synthesis="gray"))


GAMMA, BETA = np.array([0.8, 1.9]), np.array([0.4, 2.2])


def test_aer_equals_exact_on_every_node(model):
    nodes = np.arange(model.graph.num_nodes)
    rows = model.rows(nodes, GAMMA, BETA)
    aer = get_backend("aer", disk_cache=False)
    z = aer.expectation_values(model.template, rows, model.observables).values
    assert aer.usage.jobs == 1
    np.testing.assert_allclose(z, model.exact_z(rows), atol=1e-8)
    probs = aer.probabilities(model.template, rows).values
    np.testing.assert_allclose(probs, model.reference_probabilities(rows), atol=1e-8)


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
    cfg = QAOAModel(model.graph, QAOAConfig(p=1, synthesis="gray"))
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


@pytest.mark.parametrize("alpha", [0.1, 0.5])
@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_path_within_the_bound_on_six_scenarios(name, alpha, tmp_path):
    """d <= h <= (1 + 8 alpha) d at every node, so the path is within 1 + 8 alpha of Dijkstra's."""
    env = generate_scenario(name, seed=0)
    r = plan(env, planner="qaoa", backend="exact", cache_dir=str(tmp_path), config={"alpha": alpha})
    assert r.length <= (1 + 8 * alpha) * r.optimal_length + 1e-9 and r.stats.bound == 1 + 8 * alpha
    assert 1 - 1e-12 <= r.mean_h_over_d <= 1 + 8 * alpha
    G = build_graph(env).to_networkx()
    g = build_graph(env)
    dijkstra = nx.dijkstra_path_length(G, g.start, g.goal)
    assert r.optimal_length == pytest.approx(dijkstra) and r.length >= dijkstra - 1e-9
    clipped = plan(
        env, planner="qaoa", backend="exact", cache_dir=str(tmp_path), config={"alpha": alpha}, bound=1
    )
    assert clipped.length == pytest.approx(dijkstra)  # bounded(h, 1) is admissible


def test_second_plan_hits_the_cache(tmp_path):
    env = generate_scenario("20-17", seed=2)
    opts = {"backend": "aer", "cache_dir": str(tmp_path)}
    first = plan(env, planner="qaoa", **opts)
    second = plan(env, planner="qaoa", **opts)
    assert first.stats.cache == "miss" and first.stats.optimizer_evaluations > 0
    assert second.stats.cache == "hit" and second.stats.optimizer_evaluations == 0
    assert second.path == first.path
    other = plan(env, planner="qaoa", config={"p": 2}, **opts)
    assert other.stats.cache == "miss"
    off = plan(env, planner="qaoa", use_cache=False, **opts)
    assert off.stats.cache == "off"


def test_corrupt_parameter_cache_is_recomputed(tmp_path):
    g = build_graph(generate_scenario("20-17", seed=3))
    _heuristic(g, tmp_path)
    (entry,) = (tmp_path / "qaoa").glob("*.json")
    entry.write_text('{"gamma": [0.1')
    with pytest.warns(RuntimeWarning, match="ignoring corrupt QAOA parameter cache entry"):
        h = _heuristic(g, tmp_path)
    assert h.stats().cache == "miss"
    assert json.loads(entry.read_text())["evaluations"] == h.stats().optimizer_evaluations
    assert _heuristic(g, tmp_path).stats().cache == "hit"


@pytest.mark.parametrize(
    ("damage", "why"),
    [
        (lambda d: {**d, "gamma": [0.1, 0.2]}, "gamma has 2 items; it must be a list of 1 items"),
        (lambda d: {**d, "beta": [float("nan")]}, "NaN is not a JSON number"),
        (lambda d: {**d, "key_fields": {**d["key_fields"], "start": [9, 9]}}, "another problem"),
        (lambda d: [d], "must be an object with keys gamma"),
        (lambda d: {**d, "gamma": ["0.5"]}, r"gamma\[0\] must be a finite number"),
        (lambda d: {**d, "gamma": [True]}, r"gamma\[0\] must be a finite number"),
        (lambda d: {**d, "evaluations": -3}, "evaluations must be an integer in"),
        (lambda d: {**d, "energy": 1.5}, "energy must be a finite number in"),
        (lambda d: {**d, "colour": 1}, "unknown keys 'colour'"),
    ],
)
def test_parameter_cache_entry_that_does_not_match_is_recomputed(tmp_path, damage, why):
    g = build_graph(generate_scenario("20-17", seed=3))
    first = _heuristic(g, tmp_path)
    (entry,) = (tmp_path / "qaoa").glob("*.json")
    entry.write_text(json.dumps(damage(json.loads(entry.read_text()))))
    with pytest.warns(RuntimeWarning, match=why):
        again = _heuristic(g, tmp_path)
    assert again.stats().cache == "miss" and again.parameters == first.parameters


def test_entry_of_another_scene_copied_over_a_key_is_not_a_hit(tmp_path):
    """Regression: a valid entry of 20-30 under 20-17's key planned 23.799 instead of 22.627."""
    a = build_graph(generate_scenario("20-17", seed=0))
    b = build_graph(generate_scenario("20-30", seed=0))
    _heuristic(a, tmp_path / "a")
    _heuristic(b, tmp_path / "b")
    (ea,) = (tmp_path / "a" / "qaoa").glob("*.json")
    (eb,) = (tmp_path / "b" / "qaoa").glob("*.json")
    ea.write_text(eb.read_text())
    with pytest.warns(RuntimeWarning, match="another problem"):
        h = _heuristic(a, tmp_path / "a")
    assert h.stats().cache == "miss"


def test_heuristic_is_zero_at_goal_and_within_bound(tmp_path):
    g = build_graph(generate_scenario("20-35", seed=1))
    h = _heuristic(g, tmp_path, alpha=0.3)
    values = h.evaluate(range(g.num_nodes))
    d = g.distances_to_goal()
    assert values[g.goal] == 0
    assert np.all(values >= d - 1e-12) and np.all(values <= (1 + 0.3 * 8) * d + 1e-12)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"p": 0}, r"QAOAConfig.p must be an integer in \[1, 16\], got 0"),
        ({"p": 17}, r"QAOAConfig.p must be an integer in \[1, 16\], got 17"),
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


def test_vertices_graph_is_refused_with_a_message():
    """Regression: obstacle corners have infinite influence; before, rows were NaN."""
    g = build_graph(generate_scenario("20-17", seed=0), GraphConfig(kind="vertices"))
    with pytest.raises(GraphError, match="QAOA-A\\* uses the obstacle influence of eq 12"):
        QAOAModel(g, QAOAConfig())


def test_optimised_on_the_exact_model_by_default(tmp_path):
    """Regression: no set-up jobs on the backend; the optimum serves every backend."""
    env = generate_scenario("20-17", seed=2)
    shots = BackendConfig(name="aer-shots", shots=256, disk_cache=False)
    r = plan(env, planner="qaoa", backend=shots, cache_dir=str(tmp_path))
    assert r.stats.optimized_on == "exact" and r.stats.cache == "miss"
    assert r.jobs == r.heuristic_batches  # every job is a heuristic batch
    exact = plan(env, planner="qaoa", backend="exact", cache_dir=str(tmp_path))
    assert exact.stats.cache == "hit" and exact.stats.qaoa_gamma == r.stats.qaoa_gamma
    through = plan(env, planner="qaoa", backend=shots, config={"optimize_on": "backend"}, use_cache=False)
    assert through.stats.optimized_on == "backend"
    assert through.jobs == through.heuristic_batches + through.stats.optimizer_evaluations


@pytest.mark.parametrize("planner", ["qaoa", "cqrw"])
def test_device_error_against_the_exact_backend(planner):
    """Regression: |h_backend - h_exact| / d(n, g), CQRW against its exact product formula."""
    from qiskit_astar.heuristics import CQRWHeuristic, OptimizedParameters
    from qiskit_astar.models import CQRWConfig, CQRWModel

    g = build_graph(generate_scenario("20-17", seed=0))
    nodes = np.arange(0, g.num_nodes, 5)
    if planner == "qaoa":
        model = QAOAModel(g, QAOAConfig())
        params = OptimizedParameters(gamma=(0.7,), beta=(0.3,), energy=0.0, evaluations=0)
        make = lambda backend: QAOAHeuristic(model, backend, params)  # noqa: E731
        exact = make(ExactBackend(model)).evaluate(nodes)
    else:
        model = CQRWModel(g, CQRWConfig(qubits=2, steps=1, formula="lie"))
        make = lambda backend: CQRWHeuristic(model, backend)  # noqa: E731
        exact = make(get_backend("aer", disk_cache=False)).evaluate(nodes)  # = the product formula
    assert make(ExactBackend(model)).stats().device_error is None
    aer = make(get_backend("aer", disk_cache=False))
    aer.evaluate(nodes)
    assert aer.stats().device_error["max"] < 1e-9  # a statevector: the exact values
    noisy = make(get_backend("aer-shots", shots=200, seed=1, disk_cache=False))
    values = noisy.evaluate(nodes)
    d = g.distances_to_goal(nodes)
    err = np.abs(values - exact)[d > 0] / d[d > 0]
    spread = np.std(exact[d > 0] / d[d > 0])  # the exact heuristic's own variation
    expected = {"max": err.max(), "mean": err.mean(), "spread": spread}
    assert noisy.stats().device_error == pytest.approx(expected)
    assert err.max() > 0


@pytest.mark.parametrize("graph", [GraphConfig(), GraphConfig(kind="grid8")], ids=["knn-m5", "grid8-m3"])
def test_flag_and_gray_syntheses_are_one_unitary(graph):
    """Regression: the same 8-qubit unitary (up to a global phase), ancillas back to |0>."""
    g = build_graph(generate_scenario("30-35", seed=0), graph)
    gray = QAOAModel(g, QAOAConfig(p=2, synthesis="gray"))
    flag = QAOAModel(g, QAOAConfig(p=2, synthesis="flag"))
    m = (gray.slots - 1).bit_length()
    assert flag.template.num_qubits == 8 + 7 - m and gray.template.num_qubits == 8
    for node in (g.start, 11):
        ug = Operator(gray.template.assign_parameters(gray.rows([node], GAMMA, BETA)[0])).data
        bound = flag.template.assign_parameters(flag.rows([node], GAMMA, BETA)[0])
        if bound.num_qubits <= 10:
            uf = Operator(bound).data[:, :256]
        else:  # its columns for the 256 inputs with |0> ancillas: the whole Operator took a minute
            dim = 2**bound.num_qubits
            uf = np.column_stack([Statevector.from_int(i, dim).evolve(bound).data for i in range(256)])
        assert np.abs(uf[256:, :]).max() < 1e-12  # an input with |0> ancillas leaves them |0>
        block = uf[:256, :]
        phase = np.vdot(block.ravel(), ug.ravel()) / 256
        assert abs(abs(phase) - 1) < 1e-10
        np.testing.assert_allclose(ug, phase * block, atol=1e-10)


@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_flag_and_gray_plan_alike_on_aer(name):
    """The same unitary at the same parameters: the same values, so the same search. (Each
    synthesis optimised on its own may stop elsewhere on COBYLA's flat landscape, so the
    parameters are found once and given to both.)"""
    env = generate_scenario(name, seed=0)
    graph = build_graph(env)
    gray, flag = (QAOAModel(graph, QAOAConfig(synthesis=s)) for s in ("gray", "flag"))
    params, _ = find_parameters(gray, ExactBackend(gray))
    with get_backend("aer", disk_cache=False) as aer:
        runs = [plan(env, planner=QAOAHeuristic(m, aer, params), graph=graph) for m in (gray, flag)]
    assert runs[0].path == runs[1].path and runs[0].expansions == runs[1].expansions
    assert runs[1].stats.device_error["max"] < 1e-9
    exact = plan(env, planner=QAOAHeuristic(flag, ExactBackend(flag), params), graph=graph)
    assert exact.path == runs[1].path


@pytest.mark.parametrize("scenario", sorted(SCENARIOS))
def test_flag_and_gray_synthesis_give_the_same_parameters_and_plan(scenario):
    """One unitary, two circuits: energies differing in the last bits must not move the optimum."""
    env = generate_scenario(scenario, seed=0)
    graph = build_graph(env)
    flag, gray = (
        plan(env, planner="qaoa", graph=graph, backend="exact", config={"synthesis": s}, use_cache=False)
        for s in ("flag", "gray")
    )
    assert np.allclose(flag.stats.qaoa_gamma, gray.stats.qaoa_gamma, atol=1e-4)
    assert np.allclose(flag.stats.qaoa_beta, gray.stats.qaoa_beta, atol=1e-4)
    assert flag.path == gray.path and flag.expansions == gray.expansions


def test_a_minimizer_of_the_callers_is_used_and_nothing_it_finds_is_cached(tmp_path):
    env = generate_scenario("20-17", seed=0)
    model = QAOAModel(build_graph(env), QAOAConfig())
    calls = []

    def nelder_mead(fun, x0):
        calls.append(x0)
        return minimize(fun, x0, method="Nelder-Mead", options={"maxfev": 40})

    cache = ParameterCache(tmp_path)
    params, source = find_parameters(model, ExactBackend(model), cache=cache, minimizer=nelder_mead)
    assert len(calls) == 1 and source is ParameterSource.OFF and params.evaluations <= 41
    assert not (tmp_path / "qaoa").exists()
    default, _ = find_parameters(model, ExactBackend(model), cache=None)
    assert default.energy == pytest.approx(
        float(
            model.energy(
                ExactBackend(model)
                .probabilities(model.template, model.rows([model.graph.start], default.gamma, default.beta))
                .values,
                [model.graph.start],
            )[0]
        ),
        abs=1e-9,
    )


def test_without_the_rounding_the_syntheses_give_other_parameters(monkeypatch):
    """The negative control of the test above: the optimiser does see the last bits."""
    import qiskit_astar.heuristics.qaoa_parameters as qaoa_parameters

    monkeypatch.setattr(qaoa_parameters, "OBJECTIVE_DIGITS", 17)
    env = generate_scenario("20-35", seed=0)
    graph = build_graph(env)
    flag, gray = (
        plan(env, planner="qaoa", graph=graph, backend="exact", config={"synthesis": s}, use_cache=False)
        for s in ("flag", "gray")
    )
    assert np.abs(np.subtract(flag.stats.qaoa_gamma, gray.stats.qaoa_gamma)).max() > 1e-3


_ENV = generate_scenario("20-17", seed=2)
MISSES = {
    "config": {"config": {"p": 2}},
    "graph": {"graph": GraphConfig(k=6)},
    "environment": {"env": generate_scenario("20-17", seed=3)},
    "start": {"env": _ENV.replace(start=(_ENV.start[0] + 0.5, _ENV.start[1]))},
    "goal": {"env": _ENV.replace(goal=(_ENV.goal[0] - 0.5, _ENV.goal[1]))},
    "backend": {"backend": "aer", "config": {"optimize_on": "backend"}},  # optimised through it
    "seed": {"seed": 1},
}
"""A plan that differs from the first in one input of the parameter cache's key; the optimiser's
settings and the package version are constants of a release."""


def test_every_input_of_the_parameter_key_has_a_plan_that_changes_it():
    from qiskit_astar.backends.identity import QAOA_PARAMETERS

    assert set(MISSES) | {"optimizer", "version"} == set(QAOA_PARAMETERS.inputs)


@pytest.mark.parametrize("changed", sorted(MISSES))
def test_a_plan_that_differs_in_what_its_optimum_depends_on_misses_the_cache(tmp_path, changed):
    base = {"env": _ENV, "backend": "exact", "cache_dir": str(tmp_path)}
    if changed == "backend":  # the default optimises on the model, whatever the backend
        base["config"] = {"optimize_on": "backend"}
    assert plan(planner="qaoa", **base).stats.cache == "miss"
    assert plan(planner="qaoa", **base).stats.cache == "hit"
    assert plan(planner="qaoa", **{**base, **MISSES[changed]}).stats.cache == "miss"
