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
