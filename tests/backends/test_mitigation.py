"""Readout mitigation and zero-noise extrapolation: each against an oracle (Operator for the
folded circuits, polynomials for the extrapolation, the Target's readout errors for the
calibration, Statevector for the mitigated values), and their cost in the job plan and usage."""

from __future__ import annotations

import numpy as np
import pytest
from _oracles import small_circuit
from qiskit import QuantumCircuit
from qiskit.circuit import ParameterVector
from qiskit.providers.fake_provider import GenericBackendV2
from qiskit.quantum_info import Operator, SparsePauliOp, Statevector
from qiskit.transpiler import generate_preset_pass_manager

from qiskit_astar import BackendConfig, build_graph, generate_scenario, plan
from qiskit_astar.backends import get_backend
from qiskit_astar.backends.estimate import Estimate
from qiskit_astar.backends.mitigation import (
    CALIBRATION_SHOTS,
    Mitigation,
    fold_two_qubit_gates,
    richardson,
    richardson_weights,
)
from qiskit_astar.cli import main
from qiskit_astar.planner import get_planner


def _two_qubit_count(circuit):
    return sum(1 for inst in circuit.data if inst.operation.num_qubits == 2)


@pytest.mark.parametrize("basis", ["cz", "ecr", "cx"])
@pytest.mark.parametrize("scale", [1, 3, 5])
def test_folding_keeps_the_unitary_and_multiplies_two_qubit_gates(scale, basis):
    device = GenericBackendV2(4, basis_gates=[basis, "rz", "sx", "x"], seed=1)
    pm = generate_preset_pass_manager(optimization_level=1, backend=device, seed_transpiler=0)
    isa = pm.run(small_circuit().assign_parameters(np.linspace(0.1, 1.2, 6)))
    folded = fold_two_qubit_gates(isa, scale, device.target)
    assert _two_qubit_count(folded) == scale * _two_qubit_count(isa) > 0
    assert Operator(folded).equiv(Operator(isa))
    for inst in folded.data:  # still an ISA circuit
        qargs = tuple(folded.find_bit(q).index for q in inst.qubits)
        assert device.target.instruction_supported(inst.operation.name, qargs)


@pytest.mark.parametrize("scale", [0, 2, -1, 1.0, True])
def test_folding_refuses_scales_that_are_not_odd_integers(scale):
    with pytest.raises(ValueError, match="odd integer >= 1"):
        fold_two_qubit_gates(QuantumCircuit(2), scale)


def test_richardson_is_exact_on_polynomials_and_propagates_errors():
    scales = (1, 3, 5)
    rng = np.random.default_rng(3)
    a, b, c = rng.normal(size=(3, 4, 5))
    est = [Estimate(a + b * s + c * s**2, np.full((4, 5), 0.01 * s), 100) for s in scales]
    out = richardson(est, scales)
    np.testing.assert_allclose(out.values, a, atol=1e-12)
    w = richardson_weights(scales)
    np.testing.assert_allclose(w, [15 / 8, -5 / 4, 3 / 8])
    np.testing.assert_allclose(
        out.stderr, np.sqrt(sum((wi * 0.01 * s) ** 2 for wi, s in zip(w, scales, strict=True)))
    )


def test_readout_calibration_meets_the_targets_readout_errors():
    """The calibrated assignment matrices are the device's measure errors (the noise model's
    readout error), within the calibration's shot noise."""
    qc = small_circuit()
    with get_backend("fake:FakeFez", shots=256, mitigation="readout") as be:
        be.probabilities(qc, np.zeros((1, 6)))
        matrices = be._readout(qc, None)  # calibrated by the run above: its seed is not asked for
        isa = be.transpiled(qc, measured=True)
        target = be.target
    from qiskit_astar.backends.mitigation import measured_qubits

    for (q, _), m in zip(measured_qubits(isa), matrices, strict=True):
        p = target["measure"][(q,)].error
        sigma = np.sqrt(p * (1 - p) / CALIBRATION_SHOTS)
        assert abs(m[1, 0] - p) < 5 * sigma + 1e-4 and abs(m[0, 1] - p) < 5 * sigma + 1e-4
        np.testing.assert_allclose(m.sum(axis=0), 1.0)


def _layered_circuit(layers=6):
    """Three qubits, ``layers`` x (RY on each, CZ(0, 1), CZ(1, 2)): parametric layers the
    transpiler cannot merge, so the ISA circuit keeps its 2 x ``layers`` CZ."""
    th = ParameterVector("t", 3 * layers)
    qc = QuantumCircuit(3)
    for layer in range(layers):
        for q in range(3):
            qc.ry(th[3 * layer + q], q)
        qc.cz(0, 1)
        qc.cz(1, 2)
    return qc


def test_mitigation_brings_values_towards_statevector():
    """Mean |<Z> - ideal| over rows and qubits (FakeFez's noise doubled, 40,000 shots): one run
    here gave 0.054 unmitigated, 0.038 readout, 0.021 ZNE, 0.005 both."""
    qc = _layered_circuit()
    rows = np.random.default_rng(5).uniform(-0.6, 0.6, (6, 18))
    obs = [SparsePauliOp(s) for s in ("IIZ", "IZI", "ZII")]
    ideal = np.array(
        [[Statevector(qc.assign_parameters(r)).expectation_value(o).real for o in obs] for r in rows]
    )
    err, stderr = {}, {}
    for kind in ("none", "readout", "zne", "both"):
        with get_backend("fake:FakeFez", shots=40_000, noise_scale=2.0, mitigation=kind) as be:
            est = be.expectation_values(qc, rows, obs)
        err[kind], stderr[kind] = float(np.abs(est.values - ideal).mean()), float(est.stderr.mean())
    assert err["both"] < 0.25 * err["none"]
    assert err["zne"] < 0.6 * err["none"] and err["readout"] < 0.85 * err["none"]
    # extrapolation amplifies the shot noise by sqrt(sum w_i^2) = 2.28 for scales 1, 3, 5
    assert 1.8 < stderr["zne"] / stderr["none"] < 2.8


def test_mitigation_on_any_backend_v2():
    """The BackendSamplerV2 path: an AerSimulator whose only noise is a readout error."""
    from qiskit_aer import AerSimulator
    from qiskit_aer.noise import NoiseModel, ReadoutError

    noise = NoiseModel()
    noise.add_all_qubit_readout_error(ReadoutError([[0.9, 0.1], [0.05, 0.95]]))
    qc = small_circuit()
    rows = np.random.default_rng(2).uniform(0, np.pi, (4, 6))
    obs = [SparsePauliOp(s) for s in ("IIZ", "IZI", "ZII")]
    ideal = np.array(
        [[Statevector(qc.assign_parameters(r)).expectation_value(o).real for o in obs] for r in rows]
    )
    sim = AerSimulator(noise_model=noise)
    with get_backend(sim, shots=20_000) as raw, get_backend(sim, shots=20_000, mitigation="readout") as mit:
        e_raw = np.abs(raw.expectation_values(qc, rows, obs).values - ideal).mean()
        est = mit.expectation_values(qc, rows, obs)
    e_mit = np.abs(est.values - ideal).mean()
    assert e_raw > 0.05 and e_mit < 0.2 * e_raw
    assert np.all(np.abs(est.values - ideal) < 5 * est.stderr + 0.01)


def test_job_plan_and_usage_count_the_mitigations_circuits_and_shots():
    """Eager CQRW-A* on 20-17: the job plan's circuits and shots are what the plan submits."""
    env = generate_scenario("20-17", seed=0)
    g = build_graph(env)
    spec = get_planner("cqrw")
    config = spec.make_config("hardware")
    with get_backend("fake:FakeFez", shots=64, seed=3, mitigation="both") as be:  # seed: its own ISA
        jp = spec.job_plan(g, config, be, schedule="eager")
        r = plan(env, planner="cqrw", graph=g, config=config, backend=be, schedule="eager")
    assert (jp.mitigation, jp.circuits_per_row, jp.calibration_circuits) == ("both", 3, 2)
    assert jp.calibration_shots == 2 * CALIBRATION_SHOTS
    assert jp.total_shots == jp.rows * 3 * 64 + 2 * CALIBRATION_SHOTS == r.shots
    assert r.circuits == 3 * jp.rows + 2 and r.jobs == jp.heuristic_jobs == 3 + 1
    assert r.stats.backend_settings["mitigation"]["estimates"] == Mitigation.parse("both").to_dict()


def test_mitigation_is_a_device_setting(capsys):
    with pytest.raises(ValueError, match="BackendConfig.mitigation applies to sampling backends"):
        BackendConfig(name="aer", mitigation="zne")
    with pytest.raises(ValueError, match="mitigation"):
        BackendConfig(name="fake:FakeFez", mitigation="zero-noise")
    code = main(
        ["plan", "--scenario", "20-17", "--planner", "cqrw", "--backend", "aer", "--mitigation", "zne"]
    )
    err = capsys.readouterr().err
    assert code == 2 and "--mitigation applies to sampling backends" in err and "Traceback" not in err
    assert main(["circuits", "--planner", "cqrw", "--mitigation", "readout"]) == 2  # circuits samples nothing
    assert "unrecognized arguments: --mitigation" in capsys.readouterr().err
    assert BackendConfig(name="fake:FakeFez", mitigation="none").mitigation is None


def test_the_correction_is_the_tensor_product_of_the_inverses():
    from qiskit_astar.backends.mitigation import _along

    rng = np.random.default_rng(4)
    mats = [np.array([[0.9, 0.2], [0.1, 0.8]]), np.array([[0.7, 0.05], [0.3, 0.95]]), np.eye(2)]
    rows = rng.dirichlet(np.ones(8), size=3)
    full = np.kron(np.kron(mats[2], mats[1]), mats[0])  # qubit 0 the least significant bit
    assert np.allclose(_along(rows, mats), rows @ full.T)


@pytest.mark.parametrize("shots", [200, 2000])
def test_readout_corrected_standard_errors_hold_the_calibrations_noise(shots):
    """One qubit at 30 % readout error: the reported standard error against a bootstrap over
    the calibration's shots and the sampling shots (it was 0.0022 where the spread is 0.03)."""
    from qiskit_astar.backends.base import Estimate
    from qiskit_astar.backends.mitigation import CALIBRATION_SHOTS, readout_corrected

    rng = np.random.default_rng(11)
    e0, e1, p1 = 0.3, 0.3, 0.2  # P(1|0), P(0|1), the true P(1)
    values, reported = [], []
    for _ in range(300):
        f10 = rng.binomial(CALIBRATION_SHOTS, e0) / CALIBRATION_SHOTS
        f01 = rng.binomial(CALIBRATION_SHOTS, e1) / CALIBRATION_SHOTS
        matrix = np.array([[1 - f10, f01], [f10, 1 - f01]])
        seen1 = rng.binomial(shots, p1 * (1 - e1) + (1 - p1) * e0) / shots
        est = readout_corrected(Estimate(np.array([[1 - seen1, seen1]]), None, shots), [matrix])
        values.append(est.values[0, 1])
        reported.append(est.stderr[0, 1])
    spread, claimed = float(np.std(values)), float(np.mean(reported))
    assert abs(np.mean(values) - p1) < 3 * spread / np.sqrt(300)  # unbiased
    assert 1 / 1.5 < claimed / spread < 1.5, (claimed, spread)


def test_readout_corrected_expectation_values_carry_the_same_error_bars():
    """<Z> of one qubit at 30 % readout error: against the bootstrap, as the probabilities."""
    from qiskit_astar.backends.base import Estimate
    from qiskit_astar.backends.mitigation import CALIBRATION_SHOTS, readout_corrected

    rng = np.random.default_rng(12)
    e, p1, shots = 0.3, 0.2, 1000
    values, reported = [], []
    for _ in range(300):
        f10, f01 = rng.binomial(CALIBRATION_SHOTS, [e, e]) / CALIBRATION_SHOTS
        matrix = np.array([[1 - f10, f01], [f10, 1 - f01]])
        seen1 = rng.binomial(shots, p1 * (1 - e) + (1 - p1) * e) / shots
        raw = Estimate(np.array([[1 - seen1, seen1]]), None, shots)
        est = readout_corrected(raw, [matrix], observables=[SparsePauliOp("Z")])
        probs = readout_corrected(raw, [matrix]).values[0]
        assert est.values[0, 0] == pytest.approx(probs[0] - probs[1])  # <Z> = p0 - p1
        values.append(est.values[0, 0])
        reported.append(est.stderr[0, 0])
    assert 1 / 1.5 < np.mean(reported) / np.std(values) < 1.5
