"""The fake devices' fast path: the ISA circuit on its active qubits with the device's noise
restricted to them samples the same distribution as the runtime's local testing mode."""

from __future__ import annotations

import numpy as np
import pytest
from qiskit import QuantumCircuit
from qiskit_aer import AerSimulator
from qiskit_ibm_runtime.fake_provider import FakeManilaV2
from scipy.stats import chi2

from qiskit_astar import build_graph, generate_scenario
from qiskit_astar.backends import BackendConfig, CompactSampler, Runner, TranspileCache, get_backend
from qiskit_astar.backends.compact import active_qubits, compact
from qiskit_astar.backends.compile import TargetCompiler
from qiskit_astar.backends.device import device_executor
from qiskit_astar.exceptions import BackendError, InvalidValue
from qiskit_astar.experiments import ReproductionSettings, reproduce
from qiskit_astar.planner import PLANNERS

GRAPH = build_graph(generate_scenario("20-17", seed=0))
CQRW = PLANNERS["cqrw"]


def _two_sample_chi2(a: np.ndarray, b: np.ndarray) -> float:
    """The p-value of two samples of counts (rows x outcomes) coming from one distribution."""
    stat, dof = 0.0, 0
    for p, q in zip(a, b, strict=True):  # two-sample chi-square over every row's outcomes
        keep = (p + q) > 0
        stat += float(np.sum((p[keep] - q[keep]) ** 2 / (p[keep] + q[keep])))
        dof += int(keep.sum()) - 1
    return float(chi2.sf(stat, dof))


def test_compacted_and_local_testing_mode_sample_the_same_distribution():
    model = CQRW.model(GRAPH, CQRW.make_config("hardware"))
    rows = model.rows(np.arange(30))
    shots = 1000
    compiler = TargetCompiler(FakeManilaV2(), seed=1)  # one ISA circuit for both ...
    kinds = {"fake": 1, "ibm": 2}  # ... and other seeds: two independent samples
    counts = []
    for kind, seed in kinds.items():
        executor = device_executor(compiler, name=kind, kind=kind, shots=shots)
        with Runner(executor, compiler, shots=shots, seed=seed, cache=TranspileCache(False)) as runner:
            counts.append(runner.probabilities(model.template, rows).values * shots)
    assert _two_sample_chi2(*counts) > 1e-3
    ideal = model.product_formula_probabilities(rows)
    assert np.abs(counts[0] / shots - ideal).max() > 0.02  # the noise is there: not the ideal walk


def test_the_compacted_sampler_is_a_qiskit_sampler_with_local_testing_modes_distribution():
    from qiskit_ibm_runtime.executor_sampler import Sampler

    bell = QuantumCircuit(2)
    bell.h(0)
    bell.cx(0, 1)
    bell.measure_all()
    device = FakeManilaV2()
    isa = TargetCompiler(device).transpile(bell)
    (ours,) = CompactSampler(device, seed=3).run([isa], shots=4000).result()
    runtime = Sampler(mode=device)
    runtime.options.simulator.seed_simulator = 4
    (theirs,) = runtime.run([(isa, None, 4000)]).result()
    a, b = ours.data.meas.get_counts(), theirs.data.meas.get_counts()
    keys = sorted(set(a) | set(b))
    assert ours.data.meas.num_shots == 4000 and set(keys) <= {"00", "01", "10", "11"}
    assert (a.get("00", 0) + a.get("11", 0)) / 4000 > 0.85  # a Bell pair, with the device's errors
    assert (
        _two_sample_chi2(np.array([[a.get(k, 0) for k in keys]]), np.array([[b.get(k, 0) for k in keys]]))
        > 1e-3
    )


def test_the_compacted_sampler_keeps_registers_parameter_shapes_and_its_seed():
    from qiskit.circuit import ClassicalRegister, Parameter, QuantumRegister

    t = Parameter("t")
    qc = QuantumCircuit(
        QuantumRegister(2, "q"), ClassicalRegister(1, "first"), ClassicalRegister(1, "second")
    )
    qc.rx(t, 0)
    qc.x(1)
    qc.measure(0, 0)
    qc.measure(1, 1)
    device = FakeManilaV2()
    isa = TargetCompiler(device).transpile(qc)
    values = np.array([[[0.0], [np.pi]], [[np.pi], [0.0]]])  # shape (2, 2) of one parameter
    sampler = CompactSampler(device, default_shots=500, seed=5)
    (result,) = sampler.run([(isa, values)]).result()
    first, second = result.data.first, result.data.second
    assert first.shape == second.shape == (2, 2) and first.num_shots == 500
    ones = first.bitcount().mean(axis=-1)  # the rotated qubit: |1> at t = pi
    assert np.all(np.abs(ones - np.array([[0, 1], [1, 0]])) < 0.1)
    assert np.all(second.bitcount().mean(axis=-1) > 0.9)  # the X'd qubit, another register
    (again,) = sampler.run([(isa, values)]).result()
    assert again.data.first == first  # one seed, the same bitstrings, as Qiskit's samplers
    (other,) = CompactSampler(device, default_shots=500, seed=6).run([(isa, values)]).result()
    assert other.data.first != first


def test_the_compacted_circuit_and_its_noise_cover_only_the_active_qubits():
    model = CQRW.model(GRAPH, CQRW.make_config("hardware"))
    fast = get_backend(FakeManilaV2(), disk_cache=False)
    isa = fast.transpiled(model.template, measured=True)
    used = active_qubits(isa)
    c = compact(isa, fast.target, fast.name)
    assert c is not None and c.qubits == used and c.circuit.num_qubits == len(used) < isa.num_qubits
    assert set(c.noise_model.noise_qubits) == set(range(len(used)))
    two = [i for i in isa.data if len(i.qubits) == 2 and i.operation.name != "barrier"]
    assert len([i for i in c.circuit.data if len(i.qubits) == 2]) == len(two)


def test_a_circuit_with_delays_is_left_to_the_runtime():
    qc = QuantumCircuit(5, 1)
    qc.x(0)
    qc.delay(1000, 0)
    qc.measure(0, 0)
    assert compact(qc, FakeManilaV2().target, "fake:FakeManilaV2") is None


def test_noise_scale_zero_is_the_ideal_walk_and_more_noise_moves_it_further():
    model = CQRW.model(GRAPH, CQRW.make_config("hardware"))
    rows = model.rows(np.arange(30))
    ideal = model.product_formula_probabilities(rows)
    shots = 1000
    far = []
    for scale in (0.0, 1.0, 4.0):
        runner = get_backend(FakeManilaV2(), shots=shots, noise_scale=scale, disk_cache=False)
        p = runner.probabilities(model.template, rows).values
        if scale == 0:  # multinomial goodness of fit against the exact product formula
            expected = ideal * shots
            keep = expected > 0
            stat = float(np.sum((p * shots - expected)[keep] ** 2 / expected[keep]))
            dof = int(keep.sum()) - len(rows)
            assert chi2.sf(stat, dof) > 1e-3, (stat, dof)
        far.append(float(np.abs(p - ideal).sum(axis=1).mean()))
    assert far[0] < far[1] < far[2]


def test_noise_scale_is_refused_off_fake_devices_and_goes_with_twirling_and_dd():
    with pytest.raises(
        ValueError, match="BackendConfig.noise_scale applies to fake devices .*, not to backend 'aer'"
    ):
        BackendConfig(name="aer", noise_scale=2)
    with get_backend(BackendConfig(name="fake:FakeManilaV2", twirling=True, dd="XX", noise_scale=2)) as r:
        assert r.describe()["noise_scale"] == 2 and r.describe()["mitigation"] == {
            "twirling": True,
            "dd": "XX",
        }


def test_a_grid_over_noise_scales_the_fake_devices_noise():
    settings = ReproductionSettings(
        scenarios=("20-17",),
        seeds=(0,),
        planners=("cqrw",),
        preset="hardware",
        backend="fake:FakeManilaV2",
        grid=(("noise", (0.0, 4.0)),),
    )
    (cell,) = reproduce(settings)
    quiet, loud = cell.planners["cqrw[noise=0.0]"], cell.planners["cqrw[noise=4.0]"]
    assert quiet.device_error < loud.device_error
    assert cell.produced_by["planners"]["cqrw[noise=4.0]"]["backend_settings"] == {"noise_scale": 4.0}


def _transpiled(qc):
    from qiskit import transpile

    return transpile(qc, FakeManilaV2(), seed_transpiler=0)


def test_every_register_reads_the_same_shots_ghz_against_backend_sampler():
    """A GHZ state measured into three 1-bit registers: shot i of one register is shot i of the
    others, so the joint outcomes are mostly 000 and 111, as Qiskit's BackendSamplerV2 gives
    on the same noisy device (each register rebuilt from its own counts gave 1 % of them)."""
    from qiskit import ClassicalRegister, QuantumRegister
    from qiskit.primitives import BackendSamplerV2

    regs = [ClassicalRegister(1, n) for n in "abc"]
    qc = QuantumCircuit(QuantumRegister(3), *regs)
    qc.h(0)
    qc.cx(0, 1)
    qc.cx(1, 2)
    for i in range(3):
        qc.measure(i, regs[i][0])
    isa = _transpiled(qc)

    def together(result):
        a, b, c = (np.asarray(result.data[n].array).ravel() for n in "abc")
        return float(np.mean((a == b) & (b == c)))

    ours = together(CompactSampler(FakeManilaV2(), seed=1).run([isa], shots=4000).result()[0])
    theirs = together(
        BackendSamplerV2(backend=FakeManilaV2(), options={"seed_simulator": 1})
        .run([isa], shots=4000)
        .result()[0]
    )
    assert theirs > 0.8 and abs(ours - theirs) < 0.03


def test_samples_come_in_shot_order_not_sorted_by_outcome():
    qc = QuantumCircuit(1, 1)
    qc.h(0)
    qc.measure(0, 0)
    (result,) = (
        CompactSampler(FakeManilaV2(), seed=2, noise_scale=0.0).run([_transpiled(qc)], shots=400).result()
    )
    shots = result.data.c.array.ravel()
    changes = int(np.count_nonzero(np.diff(shots)))
    assert 150 < changes < 250  # a fair coin changes about every other shot; sorted: once


def test_aliased_unmeasured_and_empty_registers_as_qiskits_samplers_give_them():
    from qiskit import ClassicalRegister, QuantumRegister
    from qiskit.primitives import BackendSamplerV2

    c0 = ClassicalRegister(2, "c0")
    aliased = QuantumCircuit(QuantumRegister(2), c0)
    aliased.add_register(ClassicalRegister(name="c1", bits=c0[:1]))  # c1 is c0's bit 0
    aliased.x(0)
    aliased.measure([0, 1], c0)
    unmeasured = QuantumCircuit(2, 2, metadata={"who": "unmeasured"})
    unmeasured.x(0)
    empty = QuantumCircuit(QuantumRegister(1), ClassicalRegister(0, "z"), ClassicalRegister(1, "m"))
    empty.x(0)
    empty.measure(0, 0)
    pubs = [_transpiled(c) for c in (aliased, unmeasured, empty)]
    ours = CompactSampler(FakeManilaV2(), noise_scale=0.0).run(pubs, shots=50).result()
    theirs = BackendSamplerV2(backend=AerSimulator()).run(pubs, shots=50).result()
    for mine, reference in zip(ours, theirs, strict=True):
        assert list(mine.data) == list(reference.data)
        for name in mine.data:
            assert mine.data[name].num_bits == reference.data[name].num_bits
            if mine.data[name].num_bits:
                assert mine.data[name].get_counts() == reference.data[name].get_counts()
    assert ours[0].data.c1.get_counts() == {"1": 50} and ours[1].data.c.get_counts() == {"00": 50}
    assert ours[1].metadata["circuit_metadata"] == {"who": "unmeasured"}
    assert ours[1].metadata == {"shots": 50, "circuit_metadata": {"who": "unmeasured"}}


@pytest.mark.parametrize(
    ("build", "message"),
    [
        (lambda: QuantumCircuit(6, name="wide"), "'wide' has 6 qubits, fake_manila has 5"),
        (lambda: _hadamard(), "'not-isa' is not an ISA circuit of fake_manila: h on qubits \\(0,\\)"),
    ],
    ids=["too-wide", "not-isa"],
)
def test_what_the_device_could_not_run_is_refused_naming_it(build, message):
    with pytest.raises(BackendError, match=message):
        CompactSampler(FakeManilaV2()).run([build()]).result()


def _hadamard() -> QuantumCircuit:
    qc = QuantumCircuit(1, 1, name="not-isa")
    qc.h(0)
    qc.measure(0, 0)
    return qc


@pytest.mark.parametrize("twirling, dd", [(True, None), (False, "XX"), (True, "XY4")])
def test_twirling_and_dd_on_the_compacted_circuit_give_the_whole_devices_bitstrings(twirling, dd):
    """The runtime's own Sampler on the restricted Target and noise model draws, with the same
    seed, exactly the bitstrings it draws on the whole device: nothing it twirls or pads with
    delays acts off the circuit's qubits."""
    from qiskit.circuit import Parameter

    from qiskit_astar.backends.compact import Compacted
    from qiskit_astar.backends.runtime import runtime_sampler

    theta = Parameter("t")
    qc = QuantumCircuit(3)
    qc.rx(theta, 0)
    qc.cx(0, 1)
    qc.cx(1, 2)
    qc.measure_all()
    device = FakeManilaV2()
    isa = TargetCompiler(device, seed=1).transpile(qc)
    rows = np.array([[0.7], [2.1]])
    ours = Compacted(isa, device.target, "fake_manila").samples(
        rows, shots=300, seed=9, twirling=twirling, dd=dd
    )
    (full,) = runtime_sampler(device, twirling=twirling, dd=dd, seed=9).run([(isa, rows)], shots=300).result()
    columns = [isa.find_bit(b).index for b in isa.cregs[0]]
    assert ours.shape[1] == full.data.meas.num_shots  # twirling's rounding (300 -> 5 x 64) kept
    np.testing.assert_array_equal(ours[:, :, columns], full.data.meas.to_bool_array(order="little"))


def test_twirled_compact_sampler_runs_through_the_runtime_and_scales_its_noise():
    bell = QuantumCircuit(2)
    bell.h(0)
    bell.cx(0, 1)
    bell.measure_all()
    isa = TargetCompiler(FakeManilaV2(), seed=1).transpile(bell)
    (clean,) = (
        CompactSampler(FakeManilaV2(), seed=2, noise_scale=0.0, twirling=True).run([isa], shots=400).result()
    )
    assert set(clean.data.meas.get_counts()) == {"00", "11"}  # no noise: Bell outcomes only
    assert clean.metadata["shots"] == clean.data.meas.num_shots == 448  # the runtime's 7 randomizations x 64
    (noisy,) = CompactSampler(FakeManilaV2(), seed=2, twirling=True).run([isa], shots=400).result()
    assert set(noisy.data.meas.get_counts()) > {"00", "11"}
    with pytest.raises(InvalidValue, match="CompactSampler dd"):
        CompactSampler(FakeManilaV2(), dd="XZ")
