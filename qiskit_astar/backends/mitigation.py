"""Error mitigation for sampler-based estimates on devices: readout mitigation and ZNE.

- **Readout** (mthree's M3): two calibration circuits per ISA circuit's measured qubits (all
  prepared in 0, all in 1; the ``mitigation`` extra installs mthree) give each qubit's 2 x 2
  assignment matrix, and M3 corrects every row's counts to quasi-probabilities.
- **Zero-noise extrapolation**: each row also runs with every two-qubit gate ``g`` of the ISA
  circuit folded to ``g (g^-1 g)^k`` (noise scale ``2k + 1``; the circuit's unitary is
  unchanged and it stays ISA), and Richardson extrapolation (the polynomial through the
  scales' values, at scale 0) combines them. Folding the two-qubit gates only is the usual
  choice on IBM devices, whose two-qubit gates carry most of the error; written here on Qiskit
  (a few dozen lines) because mitiq 1.1 pins numpy < 2.3 and older Qiskit Aer and runtime.

Readout correction acts on probabilities (expectation values are computed from the corrected
ones); ZNE on whatever is estimated. Each noise scale, and each calibration, is sampled with its
own seed, spawned from the runner's: with one seed for all scales their shot noise is
correlated (0.80-0.85 on QAOA-A*'s FakeFez circuit) and Richardson extrapolation cancels it,
which makes ZNE look better than it is. Standard errors are propagated linearly through the
extrapolation (its weights 15/8, -5/4, 3/8 make the extrapolated error about 2.3 times one
scale's); after readout correction they are the binomial errors of the corrected values, an
approximation.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from qiskit import QuantumCircuit
from qiskit.quantum_info import SparsePauliOp

from .._choices import Choice
from ..exceptions import BackendError, InvalidValue, MissingDependency
from .estimate import Estimate
from .sampling import _diagonals

__all__ = [
    "CALIBRATION_SHOTS",
    "ZNE_SCALES",
    "Mitigation",
    "MitigationKind",
    "assignment_matrices",
    "calibration_circuits",
    "corrected_stderr",
    "fold_two_qubit_gates",
    "measured_qubits",
    "mitigated",
    "readout_corrected",
    "richardson",
    "richardson_weights",
]

ZNE_SCALES = (1, 3, 5)
"""Noise scales of ZNE: the circuit as it is, each two-qubit gate three and five times."""

CALIBRATION_SHOTS = 8192
"""Shots of each readout calibration circuit (two per ISA circuit)."""


class MitigationKind(Choice):
    """Which mitigation a device runner applies to its sampled estimates."""

    READOUT = "readout"
    """M3 readout mitigation."""
    ZNE = "zne"
    """Zero-noise extrapolation by two-qubit gate folding."""
    BOTH = "both"
    """Readout mitigation at every noise scale, then extrapolation."""


@dataclass(frozen=True)
class Mitigation:
    """What a runner does to its estimates, and what it costs."""

    kind: MitigationKind | None = None
    """None: nothing."""

    @classmethod
    def parse(cls, value: str | MitigationKind | Mitigation | None, what: str = "mitigation") -> Mitigation:
        """From ``None`` / ``"none"``, ``"readout"``, ``"zne"`` or ``"both"`` (a Mitigation: itself)."""
        if isinstance(value, Mitigation):
            return value
        if value is None or value == "none":
            return cls()
        return cls(MitigationKind.parse(value, what))

    @property
    def name(self) -> str | None:
        """The setting's value: ``readout``, ``zne``, ``both``, or None."""
        return None if self.kind is None else self.kind.value

    @property
    def readout(self) -> bool:
        """Whether counts are readout-corrected."""
        return self.kind in (MitigationKind.READOUT, MitigationKind.BOTH)

    @property
    def scales(self) -> tuple[int, ...]:
        """Noise scales each row runs at (``(1,)`` without ZNE)."""
        return ZNE_SCALES if self.kind in (MitigationKind.ZNE, MitigationKind.BOTH) else (1,)

    @property
    def calibration_circuits(self) -> int:
        """Readout calibration circuits per ISA circuit (run once, cached with it)."""
        return 2 if self.readout else 0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form, for descriptions, reports and cache keys."""
        return {
            "kind": self.name,
            "zne_scales": list(self.scales) if len(self.scales) > 1 else None,
            "calibration_circuits": self.calibration_circuits,
            "calibration_shots": CALIBRATION_SHOTS if self.readout else 0,
        }


def fold_two_qubit_gates(isa: QuantumCircuit, scale: int, target: Any = None) -> QuantumCircuit:
    """``isa`` with every two-qubit gate ``g`` replaced by ``g (g^-1 g)^k``, ``scale = 2k + 1``.

    Raises:
        ValueError: ``scale`` is not an odd integer >= 1.
        BackendError: a gate's inverse is not an instruction ``target`` supports (it would not
            be an ISA circuit).

    """
    if isinstance(scale, bool) or not isinstance(scale, int) or scale < 1 or scale % 2 == 0:
        raise InvalidValue(f"a ZNE noise scale must be an odd integer >= 1, got {scale!r}.")
    out = isa.copy_empty_like()
    k = (scale - 1) // 2
    for inst in isa.data:
        out.append(inst)
        if k and inst.operation.num_qubits == 2 and not inst.clbits and inst.operation.name != "barrier":
            inverse = inst.operation.inverse()
            qargs = tuple(isa.find_bit(q).index for q in inst.qubits)
            if target is not None and not target.instruction_supported(inverse.name, qargs):
                raise BackendError(
                    f"ZNE folds two-qubit gates, but the inverse of {inst.operation.name} on qubits "
                    f"{qargs} ({inverse.name}) is not in the device's Target."
                )
            for _ in range(k):
                out.append(inverse, inst.qubits)
                out.append(inst.operation, inst.qubits)
    return out


def richardson_weights(scales: Sequence[float]) -> np.ndarray:
    """Weights ``w`` with ``sum_i w_i f(scale_i) = f(0)`` for every polynomial of degree
    ``len(scales) - 1`` (the Lagrange basis at 0).
    """
    s = np.asarray(scales, dtype=float)
    w = np.ones(len(s))
    for i in range(len(s)):
        for j in range(len(s)):
            if i != j:
                w[i] *= s[j] / (s[j] - s[i])
    return w


def richardson(estimates: Sequence[Estimate], scales: Sequence[float]) -> Estimate:
    """The zero-noise extrapolation of ``estimates`` (one per scale), errors propagated."""
    w = richardson_weights(scales)
    values = sum(wi * e.values for wi, e in zip(w, estimates, strict=True))
    stderr = None
    if all(e.stderr is not None for e in estimates):
        stderr = np.sqrt(sum(wi**2 * e.stderr**2 for wi, e in zip(w, estimates, strict=True)))  # type: ignore[operator]
    return Estimate(np.asarray(values), stderr, estimates[0].shots)


def measured_qubits(isa: QuantumCircuit) -> list[tuple[int, int]]:
    """``(physical qubit, clbit)`` of each measurement of ``isa``, by clbit."""
    pairs = {
        isa.find_bit(inst.clbits[0]).index: isa.find_bit(inst.qubits[0]).index
        for inst in isa.data
        if inst.operation.name == "measure"
    }
    return [(pairs[c], c) for c in sorted(pairs)]


def calibration_circuits(isa: QuantumCircuit) -> tuple[QuantumCircuit, QuantumCircuit]:
    """Two circuits on ``isa``'s qubits: every measured qubit prepared in 0, then in 1 (an X
    gate), measured into the same clbits as in ``isa``.
    """
    pairs = measured_qubits(isa)
    zeros = isa.copy_empty_like(name="readout_cal_0")
    ones = isa.copy_empty_like(name="readout_cal_1")
    for q, _ in pairs:
        ones.x(q)
    for circ in (zeros, ones):
        for q, c in pairs:
            circ.measure(q, c)
    return zeros, ones


def assignment_matrices(zeros: np.ndarray, ones: np.ndarray) -> list[np.ndarray]:
    """Each clbit's assignment matrix ``A[measured, prepared]`` from the two calibrations'
    probabilities ``(2**n,)`` (all prepared in 0, all in 1).
    """
    n = int(np.log2(len(zeros)))
    states = np.arange(len(zeros))
    mats = []
    for j in range(n):
        bit = (states >> j) & 1
        p1_given_0 = float(zeros[bit == 1].sum())
        p0_given_1 = float(ones[bit == 0].sum())
        mats.append(np.array([[1 - p1_given_0, p0_given_1], [p1_given_0, 1 - p0_given_1]]))
    return mats


@functools.cache
def _mthree() -> Any:
    try:
        import mthree  # the mitigation extra: only where readout mitigation is asked for
    except ImportError:
        raise MissingDependency(
            "readout mitigation uses mthree: pip install 'qiskit-astar[mitigation]'."
        ) from None
    return mthree


def readout_corrected(
    estimate: Estimate,
    matrices: list[np.ndarray],
    *,
    calibration_shots: int = CALIBRATION_SHOTS,
    observables: Sequence[SparsePauliOp] | None = None,
) -> Estimate:
    """``estimate``'s probabilities corrected by M3 with the clbits' assignment ``matrices``
    (each estimated from ``calibration_shots`` shots a preparation), or the I/Z
    ``observables``' values from them, with standard errors that hold both noises
    (:func:`corrected_stderr`).
    """
    mthree = _mthree()
    mit = mthree.M3Mitigation(None)
    mit.cals_from_matrices(matrices)
    n = len(matrices)
    shots = int(estimate.shots or 0)
    if shots < 1:
        raise BackendError("readout mitigation needs shot counts; the estimate has none.")
    counts = []
    for row in estimate.values:
        nz = np.flatnonzero(row)
        counts.append({format(int(k), f"0{n}b"): int(round(row[k] * shots)) for k in nz})
    quasis = mit.apply_correction(counts, list(range(n)))
    out = np.zeros_like(estimate.values)
    for r, quasi in enumerate(quasis):
        for key, value in quasi.items():
            out[r, int(key, 2)] = value
    if observables is None:
        return Estimate(out, corrected_stderr(estimate.values, matrices, shots, calibration_shots), shots)
    diag = _diagonals(observables, n)
    err = corrected_stderr(estimate.values, matrices, shots, calibration_shots, functionals=diag)
    return Estimate(out @ diag.T, err, shots)


def _along(rows: np.ndarray, ops: list[np.ndarray]) -> np.ndarray:
    """``(N, 2**n)`` rows with the 2 x 2 ``ops[j]`` applied on bit j of the index (qubit 0 the
    least significant): the tensor product of the ops, one axis at a time.
    """
    n = len(ops)
    t = rows.reshape((len(rows),) + (2,) * n)
    for j, op in enumerate(ops):
        t = np.moveaxis(np.tensordot(op, t, axes=([1], [n - j])), 0, n - j)
    return t.reshape(rows.shape)


_DA = (np.array([[-1.0, 0.0], [1.0, 0.0]]), np.array([[0.0, 1.0], [0.0, -1.0]]))
"""How an assignment matrix moves with its two error rates, P(1|0) and P(0|1)."""


def corrected_stderr(
    measured: np.ndarray,
    matrices: list[np.ndarray],
    shots: int,
    calibration_shots: int,
    functionals: np.ndarray | None = None,
) -> np.ndarray:
    """Standard errors of the readout-corrected probabilities ``A^-1 q`` (``A`` the tensor
    product of the clbits' ``matrices``, ``q`` the ``measured`` frequencies of ``shots``), or of
    linear ``functionals`` of them (``(K, 2**n)``: an I/Z observable's diagonal), to first order
    in both noises.

    - The sampling noise of ``q`` through the inversion: for a functional ``w`` of the
      corrected probabilities, ``v = A^-T w`` and ``(v^2 . q - (v . q)^2) / shots``: the
      inversion's amplification included.
    - The calibration's: each error rate ``e`` of each clbit estimated from
      ``calibration_shots`` shots, variance ``e (1 - e) / calibration_shots``, moving the
      result by ``-w . A^-1 (dA/de) A^-1 q``.
    """
    inverses = [np.linalg.inv(m) for m in matrices]
    q = np.asarray(measured, dtype=float)
    w = np.eye(q.shape[1]) if functionals is None else np.asarray(functionals, dtype=float)
    v = _along(w, [i.T for i in inverses])  # (K, 2**n): each functional pulled back to q
    mean = q @ v.T
    var = ((q @ (v * v).T) - mean * mean) / shots
    for j, (m, inv) in enumerate(zip(matrices, inverses, strict=True)):
        for b, da in enumerate(_DA):
            e = float(m[1 - b, b])  # P(1|0), then P(0|1)
            ops = list(inverses)
            ops[j] = -inv @ da @ inv
            var += (_along(q, ops) @ w.T) ** 2 * (e * (1 - e) / calibration_shots)
    return np.sqrt(np.clip(var, 0.0, None))


def mitigated(
    mitigation: Mitigation,
    sample: Callable[[int, int | None], Estimate],
    seeds: Sequence[int | None],
) -> Estimate:
    """``sample(scale, seed)`` at each of ``mitigation``'s noise scales, each with its own seed
    of ``seeds`` (one per scale: shot noise correlated across the scales would cancel in the
    extrapolation and flatter it), extrapolated to zero noise with more than one scale.
    """
    if len(seeds) < len(mitigation.scales):
        raise BackendError(f"internal: {len(seeds)} seeds for {len(mitigation.scales)} noise scales")
    estimates = [sample(scale, seed) for scale, seed in zip(mitigation.scales, seeds, strict=False)]
    return estimates[0] if len(estimates) == 1 else richardson(estimates, mitigation.scales)
