"""Sampled estimates (``aer-shots`` and every sampling runner): shot noise, seeds, observables."""

from __future__ import annotations

import numpy as np
import pytest
from _circuits import Z8, statevector_values

from qiskit_astar import BackendError
from qiskit_astar.backends import get_backend


def test_aer_shots_within_five_standard_errors(template, rows):
    sh = get_backend("aer-shots", shots=4096, seed=11)
    est = sh.expectation_values(template, rows[:200], Z8)
    ref, ref_probs = statevector_values(template, rows[:200])
    z = np.abs(est.values - ref) / np.maximum(est.stderr, 1e-9)
    assert z.max() < 5
    assert sh.usage.jobs == 1 and sh.usage.shots == 200 * 4096
    probs = sh.probabilities(template, rows[:50])
    np.testing.assert_allclose(probs.values.sum(axis=1), 1)
    # where the binomial is near-Gaussian (4096 p >= 20), within 5 of its standard errors
    true = ref_probs[:50]
    big = true >= 20 / 4096
    z = np.abs(probs.values - true)[big] / np.sqrt(true * (1 - true) / 4096)[big]
    assert big.sum() > 500 and z.max() < 5


def test_aer_shots_is_seeded(template, rows):
    a = get_backend("aer-shots", shots=256, seed=3).probabilities(template, rows[:5]).values
    b = get_backend("aer-shots", shots=256, seed=3).probabilities(template, rows[:5]).values
    np.testing.assert_array_equal(a, b)
    c = get_backend("aer-shots", shots=256, seed=4).probabilities(template, rows[:5]).values
    assert not np.array_equal(a, c)  # another seed, other samples ...
    evs, _ = statevector_values(template, rows[:5])
    for seed in (3, 4):  # ... of the same distribution: <Z_j> within 5 standard errors of the ideal
        est = get_backend("aer-shots", shots=4096, seed=seed).expectation_values(template, rows[:5], Z8)
        assert np.all(np.abs(est.values - evs) <= 5 * np.maximum(est.stderr, 1 / 4096))
    np.testing.assert_allclose(a.sum(axis=1), 1.0)
    assert np.allclose(a * 256, np.round(a * 256))  # frequencies of 256 shots


def test_sampling_rejects_non_diagonal_observables(template):
    sh = get_backend("aer-shots", shots=16)
    with pytest.raises(BackendError, match="observable 0 .* is not diagonal"):
        sh.expectation_values(template, np.zeros((1, 40)), ["IIIIIIIX"])


def test_default_shots_only_when_none_are_given():
    assert get_backend("aer-shots").shots == 1024
    assert get_backend("aer-shots", shots=7).shots == 7


# The conversions themselves, each against an oracle: Qiskit's BitArray counts, scipy's binomial,
# the observable's own matrix.


def _bit_array(strings_per_row, num_bits):
    from qiskit.primitives import BitArray

    rows = [BitArray.from_samples(s, num_bits) for s in strings_per_row]
    return BitArray.concatenate([r.reshape(1) for r in rows]), rows  # shape (rows,), each row's own


def _frequencies(rows, num_bits, keep):
    out = np.zeros((len(rows), 1 << keep))
    for r, ba in enumerate(rows):
        for value, n in ba.get_int_counts().items():
            out[r, value % (1 << keep)] += n / ba.num_shots
    return out


@pytest.mark.parametrize(("stored", "keep"), [(3, 3), (10, 10), (12, 9)])
def test_probabilities_from_bits_are_bitarrays_own_counts(stored, keep):
    rng = np.random.default_rng(stored)
    strings = [[format(int(v), f"0{stored}b") for v in rng.integers(0, 1 << stored, 37)] for _ in range(3)]
    joined, rows = _bit_array(strings, stored)
    from qiskit_astar.backends.sampling import probabilities_from_bits

    got = probabilities_from_bits(np.asarray(joined.array), keep)
    np.testing.assert_allclose(got, _frequencies(rows, stored, keep), rtol=0, atol=1e-15)


def test_a_sampled_estimate_is_the_frequencies_with_the_binomials_standard_errors():
    from scipy.stats import binom

    from qiskit_astar.backends.sampling import sampled_estimate

    strings = [["01", "01", "11", "00", "01"], ["10", "10", "10", "10", "00"]]
    joined, rows = _bit_array(strings, 2)
    est = sampled_estimate(joined, 2, 2)
    p = _frequencies(rows, 2, 2)
    np.testing.assert_allclose(est.values, p, atol=1e-15)
    np.testing.assert_allclose(est.stderr, binom.std(5, p) / 5, atol=1e-15)
    assert est.shots == 5
    with pytest.raises(BackendError, match=r"^the sampler returned \(2, 1\) bitstrings for 3 rows\.$"):
        sampled_estimate(_bit_array([["0"]] * 2, 1)[0], 3, 1)


def test_a_sampler_that_returned_no_shots_is_named():
    from qiskit.primitives import BitArray

    from qiskit_astar.backends.sampling import sampled_estimate

    with pytest.raises(BackendError, match=r"^the sampler returned no shots\.$"):
        sampled_estimate(BitArray(np.zeros((2, 0, 1), dtype=np.uint8), 3), 2, 3)


def test_counts_read_qiskit_keys_register_spaces_and_wider_registers():
    from scipy.stats import binom

    from qiskit_astar.backends.sampling import counts_estimate

    counts = [{"1 01": 3, "0 11": 1}, {"0 00": 2, "1 10": 2}]  # a 1-bit register beside a 2-bit one
    est = counts_estimate(counts, 2, 4)  # the 2 qubits measured are the low bits
    p = np.array([[0, 3 / 4, 0, 1 / 4], [2 / 4, 0, 2 / 4, 0]])
    np.testing.assert_allclose(est.values, p, atol=1e-15)
    np.testing.assert_allclose(est.stderr, binom.std(4, p) / 4, atol=1e-15)
    assert est.shots == 4
    wide = counts_estimate([{"101": 4}], 3, 4)
    np.testing.assert_allclose(wide.values, [[0, 0, 0, 0, 0, 1, 0, 0]])


def test_diagonal_expectations_are_the_observables_matrices_on_the_probabilities():
    from qiskit.quantum_info import SparsePauliOp

    from qiskit_astar.backends.sampling import diagonal_expectations

    rng = np.random.default_rng(5)
    probs = rng.dirichlet(np.ones(8), size=4)
    observables = [
        SparsePauliOp(["IIZ", "ZZI", "III"], [0.5, -1.25 + 0.0j, 0.3]),
        SparsePauliOp(["ZIZ"], [2.0]),
        SparsePauliOp(["IZI", "ZII"], [1.0, -0.5]),
    ]
    diag = np.array([np.real(np.diag(o.to_matrix())) for o in observables])  # the oracle
    mean = probs @ diag.T
    exact = diagonal_expectations(probs, observables, None)
    np.testing.assert_allclose(exact.values, mean, atol=1e-14)
    assert exact.stderr is None and exact.shots is None
    sampled = diagonal_expectations(probs, observables, 100)
    variance = probs @ (diag**2).T - mean**2  # the variance of one shot's value
    np.testing.assert_allclose(sampled.stderr, np.sqrt(variance / 100), atol=1e-14)
    assert sampled.shots == 100
    certain = diagonal_expectations(np.eye(8)[[5]], observables, 10)  # a basis state: no spread
    np.testing.assert_allclose(certain.stderr, 0, atol=0)
    with pytest.raises(BackendError, match=r"^observable 1 \(XI\) is not diagonal"):
        diagonal_expectations(np.full((1, 4), 0.25), [SparsePauliOp("ZZ"), SparsePauliOp(["IZ", "XI"])], 10)
