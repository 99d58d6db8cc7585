"""Any BackendV2 as the backend: ISA circuits for its Target, the matching sampler, the ISA
report and job plan from the Target's own data, and plain words where it has none."""

from __future__ import annotations

import numpy as np
import pytest
from _oracles import assert_within_shot_noise, small_circuit
from qiskit.providers import BackendV2, Options
from qiskit.providers.fake_provider import GenericBackendV2
from qiskit.quantum_info import SparsePauliOp
from qiskit.transpiler import generate_preset_pass_manager
from qiskit_aer import AerSimulator
from qiskit_ibm_runtime.fake_provider import FakeManilaV2

from qiskit_astar import build_graph, generate_scenario, get_backend, plan
from qiskit_astar.backends.compile import SUCCESS_SEEDS
from qiskit_astar.backends.resources import estimated_success, template_report
from qiskit_astar.planner import PLANNERS

ENV = generate_scenario("20-17", seed=0)
GRAPH = build_graph(ENV)
CQRW = PLANNERS["cqrw"]
HARDWARE = CQRW.make_config("hardware")


class ThirdPartyBackend(BackendV2):
    """What another provider's backend looks like to us: a Target and a run(); here Aer does
    the running."""

    def __init__(self) -> None:
        super().__init__(name="third_party_5q", backend_version="1.0")
        self._generic = GenericBackendV2(num_qubits=5, seed=4)
        self._sim = AerSimulator()

    @property
    def target(self):
        return self._generic.target

    @property
    def max_circuits(self):
        return None

    @classmethod
    def _default_options(cls):
        return Options(shots=1024)

    def run(self, run_input, **options):
        options.pop("seed_simulator", None)
        return self._sim.run(run_input, seed_simulator=3, **options)


@pytest.mark.parametrize(
    "device",
    [AerSimulator(), GenericBackendV2(num_qubits=5, seed=3), ThirdPartyBackend()],
    ids=["AerSimulator", "GenericBackendV2", "third-party"],
)
def test_a_backend_object_plans_with_isa_circuits_and_a_job_plan(device):
    exact = plan(ENV, planner="cqrw", preset="hardware", graph=GRAPH, backend="exact")
    r = plan(ENV, planner="cqrw", preset="hardware", graph=GRAPH, backend=device)
    assert r.backend == f"backend:{device.name}"
    assert r.length <= exact.length * 1.05 and r.shots == 1024 * r.circuits
    assert r.stats.backend_settings["sampler"] == "BackendSamplerV2"
    with get_backend(device) as runner:
        report = template_report(CQRW.model(GRAPH, HARDWARE).template, runner)["transpiled"]
        isa = runner.transpiled(CQRW.model(GRAPH, HARDWARE).template, measured=True)
        names = set(device.target.operation_names)
        assert {i.operation.name for i in isa.data} <= names | {"barrier", "measure"}
        jp = CQRW.job_plan(GRAPH, HARDWARE, runner, schedule="frontier")
    ideal = plan(ENV, planner="cqrw", preset="hardware", graph=GRAPH, backend="aer", batch_rows=48)
    assert runner.frontier_rows == 48 and jp.rows == ideal.circuits  # the rows of the exact search
    assert jp.device == device.name and jp.shots_per_row == 1024
    assert report["two_qubit_gates"] == sum(
        len(i.qubits) == 2 for i in isa.data if i.operation.name != "barrier"
    )
    if isinstance(device, AerSimulator):  # no error rates, no durations: said so, no number made up
        assert report["estimated_success"] is None and jp.estimated_qpu_seconds is None
        assert "no error rates" in jp.unknown and "no gate durations" in jp.unknown
    else:
        p = 1.0
        for inst in (i for i in isa.data if i.operation.name != "barrier"):
            props = device.target[inst.operation.name].get(tuple(isa.find_bit(q).index for q in inst.qubits))
            if props is not None and props.error is not None:
                p *= 1 - props.error
        assert report["estimated_success"] == pytest.approx(p)
        assert jp.estimated_qpu_seconds == pytest.approx(jp.rows * 1024 * jp.shot_seconds)
        assert "repetition delay" in jp.unknown  # GenericBackendV2 has durations but no rep delay


def test_generic_backend_values_agree_with_statevector_within_shot_noise():
    qc = small_circuit()
    rows = np.random.default_rng(0).uniform(-3, 3, (30, 6))
    runner = get_backend(GenericBackendV2(num_qubits=5, seed=3, noise_info=False), shots=4000)
    obs = [SparsePauliOp("IIZ"), SparsePauliOp("ZII")]
    est = runner.expectation_values(qc, rows, obs)
    assert runner.usage.jobs == 1 and est.shots == 4000
    assert_within_shot_noise(qc, rows, obs, est)


@pytest.mark.usefixtures("new_process")
def test_transpile_cache_is_keyed_on_the_target_not_the_name(tmp_path):
    template = CQRW.model(GRAPH, HARDWARE).template
    a, b = GenericBackendV2(num_qubits=5, seed=3), GenericBackendV2(num_qubits=5, seed=9)
    assert a.name == b.name  # same name, other couplings and error rates
    keys = [get_backend(d, cache_dir=str(tmp_path)).compiler.key() for d in (a, b)]
    assert keys[0] != keys[1]
    one = get_backend(a, cache_dir=str(tmp_path))
    one.transpiled(template)
    again = get_backend(GenericBackendV2(num_qubits=5, seed=3), cache_dir=str(tmp_path))
    again.transpiled(template)
    assert (one.usage.transpiles, again.usage.cache_hits) == (1, 1)
    assert len(list((tmp_path / "transpiled").glob("*.qpy"))) == 1


def test_runtime_fake_passed_as_object_runs_through_the_compacted_sampler():
    r = plan(ENV, planner="cqrw", preset="hardware", graph=GRAPH, backend=FakeManilaV2())
    settings = r.stats.backend_settings
    assert r.backend == "fake:FakeManilaV2" and settings["sampler"] == "CompactSampler"
    assert settings["provider"]["package"] == "qiskit-ibm-runtime" and settings["seed"] == 0
    with get_backend(FakeManilaV2(), twirling=True) as twirled:  # the runtime twirls, compacted
        assert twirled.describe()["sampler"] == "CompactSampler"
        assert twirled.describe()["mitigation"] == {"twirling": True}


def test_settings_that_do_not_apply_to_a_backend_are_refused():
    with pytest.raises(
        ValueError, match="twirling applies to qiskit-ibm-runtime devices .*, not to AerSimulator"
    ):
        get_backend(AerSimulator(), twirling=True)
    with pytest.raises(ValueError, match="resilience_level applies to IBM Quantum .*, not to FakeManilaV2"):
        get_backend(FakeManilaV2(), resilience_level=1)
    for zero in (0, 0.0):  # a falsy value is given all the same
        with pytest.raises(ValueError, match="noise_scale applies to fake devices"):
            get_backend(AerSimulator(), noise_scale=zero)


def test_the_isa_circuit_kept_has_the_best_estimated_success_of_the_seeds_tried_at_its_level():
    template = PLANNERS["qaoa"].model(GRAPH, PLANNERS["qaoa"].make_config("hardware")).template
    measured = template.copy()
    measured.measure_all()
    device = GenericBackendV2(num_qubits=16, seed=5)  # error rates that differ qubit to qubit
    for level in (2, 3):
        with get_backend(device, optimization_level=level) as runner:
            report = template_report(template, runner)["transpiled"]
        each = [
            estimated_success(
                generate_preset_pass_manager(optimization_level=level, backend=device, seed_transpiler=s).run(
                    measured
                ),
                device.target,
            )
            for s in range(SUCCESS_SEEDS)
        ]
        assert report["seeds_tried"] == SUCCESS_SEEDS
        assert report["estimated_success"] == pytest.approx(max(each))
        assert each[report["transpile_seed"]] == pytest.approx(max(each))


def test_a_target_with_fractional_rzz_gates_is_accepted_and_reported():
    device = GenericBackendV2(num_qubits=12, basis_gates=["cz", "rz", "sx", "x", "rzz", "id"], seed=1)
    assert "rzz" in device.target.operation_names
    template = PLANNERS["qaoa"].model(GRAPH, PLANNERS["qaoa"].make_config("hardware")).template
    with get_backend(device) as runner:
        report = template_report(template, runner)["transpiled"]
        jp = PLANNERS["qaoa"].job_plan(
            GRAPH, PLANNERS["qaoa"].make_config("hardware"), runner, schedule="eager"
        )
    assert set(report["operations"]) <= set(device.target.operation_names) | {"barrier"}
    assert 0 < report["estimated_success"] < 1 and jp.estimated_success == report["estimated_success"]


@pytest.mark.parametrize("error", [-0.5, 1.5, float("nan")])
def test_a_target_error_rate_that_is_no_probability_is_refused_naming_the_gate(error):
    from qiskit import QuantumCircuit
    from qiskit.providers.fake_provider import GenericBackendV2

    device = GenericBackendV2(num_qubits=2, seed=1)
    device.target["cx"][(0, 1)].error = error
    qc = QuantumCircuit(2)
    qc.cx(0, 1)
    with pytest.raises(ValueError, match=r"error rate of cx on qubits \(0, 1\) is .*in \[0, 1\]"):
        estimated_success(qc, device.target)
