"""From a sampler's bitstrings to probabilities and I/Z expectation values, with standard errors.

The shot count of a job is read from the bits the primitive returned (``num_shots``), never
from the request: with twirling the service returns randomizations x shots per randomization.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from qiskit.quantum_info import SparsePauliOp

from ..exceptions import BackendError
from .config import MAX_SHOTS
from .estimate import Estimate

__all__ = [
    "MAX_SHOTS",
    "counts_estimate",
    "diagonal_expectations",
    "frequencies_estimate",
    "probabilities_from_bits",
    "sampled_estimate",
]

"""Largest shot count per row a backend accepts (IBM's own per-job limit is of this order)."""


def probabilities_from_bits(array: np.ndarray, num_bits: int) -> np.ndarray:
    """Turn a BitArray's packed ``(N, shots, bytes)`` uint8 array into ``(N, 2**bits)`` frequencies."""
    n_rows, shots, nbytes = array.shape
    weights = (256 ** np.arange(nbytes - 1, -1, -1)).astype(np.int64)  # big-endian bytes
    ints = (array.astype(np.int64) * weights).sum(axis=2) & ((1 << num_bits) - 1)
    dim = 1 << num_bits
    flat = (ints + dim * np.arange(n_rows)[:, None]).ravel()
    return np.bincount(flat, minlength=n_rows * dim).reshape(n_rows, dim) / shots


def sampled_estimate(bits: Any, rows: int, num_qubits: int) -> Estimate:
    """Probabilities ``(rows, 2**n)`` with binomial standard errors from a sampler's BitArray;
    ``Estimate.shots`` is the number of shots per row the BitArray holds.
    """
    shots = int(bits.num_shots)
    if shots < 1:
        raise BackendError("the sampler returned no shots.")
    array = np.asarray(bits.array)
    if array.size != rows * shots * array.shape[-1]:
        raise BackendError(f"the sampler returned {array.shape[:-1]} bitstrings for {rows} rows.")
    return frequencies_estimate(probabilities_from_bits(array.reshape(rows, shots, -1), num_qubits), shots)


def counts_estimate(counts: Sequence[dict[str, int]], num_qubits: int, shots: int) -> Estimate:
    """:func:`frequencies_estimate` of one counts dictionary per row (Qiskit bit strings, qubit 0
    rightmost), as ``Result.get_counts`` gives them.
    """
    probs = np.zeros((len(counts), 1 << num_qubits))
    for r, c in enumerate(counts):
        for key, k in c.items():
            probs[r, int(key.replace(" ", ""), 2) & ((1 << num_qubits) - 1)] += k
    return frequencies_estimate(probs / shots, shots)


def frequencies_estimate(probs: np.ndarray, shots: int) -> Estimate:
    """Observed frequencies ``(rows, 2**n)`` with their binomial standard errors."""
    return Estimate(probs, np.sqrt(probs * (1 - probs) / shots), shots)


def _diagonals(observables: Sequence[SparsePauliOp], num_qubits: int) -> np.ndarray:
    """``(K, 2**n)`` diagonals of I/Z observables; BackendError for any X or Y."""
    states = np.arange(1 << num_qubits)
    out = np.zeros((len(observables), len(states)))
    for k, obs in enumerate(observables):
        if np.any(obs.paulis.x):
            raise BackendError(
                f"observable {k} ({obs.paulis[np.flatnonzero(obs.paulis.x.any(axis=1))[0]]}) is "
                "not diagonal: sampling backends estimate only I/Z observables."
            )
        for z, c in zip(obs.paulis.z, obs.coeffs, strict=True):
            mask = int(np.dot(z, 1 << np.arange(num_qubits)))
            parity = (np.bitwise_count(states & mask) & 1).astype(np.int64)
            out[k] += np.real(c) * (1 - 2 * parity)
    return out


def diagonal_expectations(
    probs: np.ndarray, observables: Sequence[SparsePauliOp], shots: int | None
) -> Estimate:
    """Expectation values of I/Z observables from probabilities, with shot standard errors."""
    num_qubits = int(np.log2(probs.shape[1]))
    diag = _diagonals(observables, num_qubits)
    mean = probs @ diag.T
    if shots is None:
        return Estimate(mean)
    var = np.clip(probs @ (diag**2).T - mean**2, 0, None)
    return Estimate(mean, np.sqrt(var / shots), shots)
