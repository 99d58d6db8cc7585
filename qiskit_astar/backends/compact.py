"""Noisy simulation of a device on the qubits a circuit uses: the fast path of ``fake:NAME``.

The runtime's local testing mode simulates a fake device's ISA circuit with the noise model of
the whole device (``NoiseModel.from_backend`` over all 156 qubits of FakeFez takes 13-17 s,
and the simulator is copied per job). Gate and readout errors act only where gates and
measurements are, so the same distribution comes from the circuit *compacted* onto its active
physical qubits, with a noise model built from the device's Target restricted to those qubits
(their gate errors and durations, readout errors, T1/T2), simulated by Aer with the parameter
rows bound at run time. A circuit with delays (scheduled, dynamical decoupling) is not
compacted: relaxation during delays is the runtime's to add.
"""

from __future__ import annotations

import functools
from types import SimpleNamespace
from typing import Any

import numpy as np
from qiskit import QuantumCircuit
from qiskit.providers import QubitProperties
from qiskit.transpiler import InstructionProperties, Target

__all__ = ["Compacted", "active_qubits", "compact"]


def active_qubits(circuit: QuantumCircuit) -> tuple[int, ...]:
    """Physical qubits that a gate or a measurement touches, in increasing order."""
    used = {
        circuit.find_bit(q).index
        for inst in circuit.data
        if inst.operation.name != "barrier"
        for q in inst.qubits
    }
    return tuple(sorted(used))


def _restricted_device(target: Target, name: str) -> Any:
    """What Aer's ``NoiseModel.from_backend`` reads of a ``BackendV2`` (interface version 2, its
    Target, operation names and ``dt``), for a device's Target on a few of its qubits: no
    backend that could be run is made for it.
    """
    return SimpleNamespace(
        version=2, name=name, target=target, operation_names=list(target.operation_names), dt=target.dt
    )


def _scaled(p: Any, scale: float) -> Any:
    if p is None or scale == 1 or p.error is None:
        return p
    return InstructionProperties(duration=p.duration, error=min(p.error * scale, 1.0))


def _scaled_qubit(q: Any, scale: float) -> Any:
    if q is None or scale == 1:
        return q

    def times(t: float | None) -> float | None:
        return None if t is None else (float("inf") if scale == 0 else t / scale)

    return QubitProperties(t1=times(q.t1), t2=times(q.t2), frequency=q.frequency)


def _restricted_target(target: Target, qubits: tuple[int, ...], scale: float = 1.0) -> Target:
    """``target`` on ``qubits`` only, renumbered; every error rate times ``scale`` (at most 1)
    and T1, T2 divided by it.
    """
    remap = {q: i for i, q in enumerate(qubits)}
    props = target.qubit_properties
    sub = Target(
        num_qubits=len(qubits),
        dt=target.dt,
        qubit_properties=None if props is None else [_scaled_qubit(props[q], scale) for q in qubits],
    )
    for name in target.operation_names:
        op = target.operation_from_name(name)
        if isinstance(op, type):  # a variable-width class (control flow): no noise of its own
            continue
        kept = {
            tuple(remap[q] for q in qargs): _scaled(p, scale)
            for qargs, p in (target[name] or {}).items()
            if qargs is not None and all(q in remap for q in qargs)
        }
        if kept:
            sub.add_instruction(op, kept, name=name)
    return sub


@functools.lru_cache(maxsize=32)
def _noise_model(device_key: str, qubits: tuple[int, ...], target: Any, scale: float) -> Any:
    from qiskit_aer.noise import NoiseModel  # Aer only where a fake device is simulated

    device = _restricted_device(_restricted_target(target, qubits, scale), f"{device_key}{list(qubits)}")
    return NoiseModel.from_backend(device)


_FAST = {"fusion_threshold": 1, "max_parallel_experiments": 0}
AER_OPTIONS = {"statevector": {**_FAST, "fusion_max_qubit": 3}, "density_matrix": _FAST}
"""Aer's options per method: gate fusion from one qubit up (Aer fuses only from 14 qubits by
default, 4x slower per row), rows rather than shots across the threads (a row's shots run on
one thread) and, for statevector trajectories, gates fused with their noise into Kraus
channels of at most 3 qubits. ``benchmarks/bench_noise.py`` prints them against fusion alone:
on QAOA-A*'s 10-qubit FakeFez circuit 1.67x faster a row at 256 shots and 1.44x at 1,024 on
statevector, 1.14-1.16x on the density matrix."""


class Compacted:
    """An ISA circuit on its active qubits and the noise model of those qubits, made once."""

    def __init__(
        self, isa: QuantumCircuit, target: Target, device_key: str, noise_scale: float = 1.0
    ) -> None:
        qubits = active_qubits(isa)
        remap = {q: i for i, q in enumerate(qubits)}
        circuit = QuantumCircuit(len(qubits), isa.num_clbits, name=isa.name)
        for inst in isa.data:
            if inst.operation.name == "barrier":
                continue
            circuit.append(
                inst.operation,
                [remap[isa.find_bit(q).index] for q in inst.qubits],
                [isa.find_bit(c).index for c in inst.clbits],
            )
        self.qubits = qubits
        """The physical qubits, in the order of the compacted circuit's."""
        self.circuit = circuit
        """The compacted circuit."""
        self.noise_model = _noise_model(device_key, qubits, target, noise_scale)
        """Aer's noise model of the device on :attr:`qubits`."""
        self._simulators: dict[str, Any] = {}

    def method(self, shots: int) -> str:
        """Aer's method for ``shots`` per row: the density matrix (its cost does not grow with
        shots) for a few qubits or many shots, else statevector trajectories with fusion.
        ``benchmarks/bench_noise.py`` on FakeFez, per row: 2 qubits, 1024 shots, 1.5 ms against
        238 ms; 10 qubits (with :data:`AER_OPTIONS`, a busy machine), 256 shots, 3.0 s against
        0.42 s, 1024 shots 3.1 s against 1.5 s: about equal near 2,000 shots.
        """
        n = len(self.qubits)
        return "density_matrix" if n <= 6 or (n <= 12 and shots >= 2000) else "statevector"

    def counts(self, values: np.ndarray, *, shots: int, seed: int | None) -> list[dict[str, int]]:
        """Counts of each row of ``values`` (columns as ``self.circuit.parameters``), one Aer job."""
        method = self.method(shots)
        if method not in self._simulators:
            from qiskit_aer import AerSimulator  # Aer only where a fake device is simulated

            sim = AerSimulator(noise_model=self.noise_model, method=method, **AER_OPTIONS[method])
            self._simulators[method] = sim
        params = self.circuit.parameters
        binds = [{p: values[:, j] for j, p in enumerate(params)}] if values.shape[1] else None
        job = self._simulators[method].run(
            self.circuit, parameter_binds=binds, shots=shots, seed_simulator=seed
        )
        result = job.result()
        return [result.get_counts(i) for i in range(len(values))]


def compact(
    isa: QuantumCircuit, target: Target, device_key: str, noise_scale: float = 1.0
) -> Compacted | None:
    """The compacted form of ``isa`` (its noise model's error rates times ``noise_scale``), or
    None when it holds delays (kept on the runtime path).
    """
    if any(inst.operation.name == "delay" for inst in isa.data):
        return None
    return Compacted(isa, target, device_key, noise_scale)
