"""Noisy simulation of a device on the qubits a circuit uses: the fast path of ``fake:NAME``.

The runtime's local testing mode simulates a fake device's ISA circuit with the noise model of
the whole device (``NoiseModel.from_backend`` over all 156 qubits of FakeFez takes 7-17 s, and
is made again for every job). Gate and readout errors act only where gates and measurements
are, so the same distribution comes from the circuit *compacted* onto its active physical
qubits, with a noise model built from the device's Target restricted to those qubits (their
gate errors and durations, readout errors, T1/T2), simulated by Aer with the parameter rows
bound at run time. Twirling and dynamical decoupling are the runtime's: they run through its
own ``Sampler`` in local testing mode, on an ``AerSimulator`` of the restricted Target and
noise model, which gives the bitstrings of the whole device with the same seed (a test holds
this) at a fiftieth of the time. A circuit with delays (scheduled by its caller) is not
compacted: relaxation during delays is the runtime's to add.
"""

from __future__ import annotations

import functools
from collections.abc import Iterable
from types import SimpleNamespace
from typing import Any

import numpy as np
from qiskit import ClassicalRegister, QuantumCircuit, QuantumRegister
from qiskit.primitives import BaseSamplerV2, BitArray, DataBin, PrimitiveResult, SamplerPubResult
from qiskit.primitives.containers.sampler_pub import SamplerPub
from qiskit.primitives.primitive_job import PrimitiveJob
from qiskit.providers import QubitProperties
from qiskit.transpiler import InstructionProperties, Target

from ..exceptions import BackendError
from .config import SETTING
from .identity import COMPACTED
from .runtime import runtime_sampler, twirled_shots

__all__ = ["CompactSampler", "Compacted", "active_qubits", "compact"]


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
def _restricted(device_key: str, qubits: tuple[int, ...], target: Any, scale: float) -> tuple[Target, Any]:
    """The device's Target on ``qubits`` (errors times ``scale``) and Aer's noise model of it."""
    from qiskit_aer.noise import NoiseModel  # Aer only where a fake device is simulated

    sub = _restricted_target(target, qubits, scale)
    return sub, NoiseModel.from_backend(_restricted_device(sub, f"{device_key}{list(qubits)}"))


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
        clbits = ClassicalRegister(isa.num_clbits, "c") if isa.num_clbits else None
        circuit = QuantumCircuit(
            QuantumRegister(len(qubits), "q"), *([clbits] if clbits else []), name=isa.name
        )
        for inst in isa.data:
            if inst.operation.name == "barrier":
                continue
            circuit.append(
                inst.operation,
                [remap[isa.find_bit(q).index] for q in inst.qubits],
                [isa.find_bit(c).index for c in inst.clbits],  # one flat register: bit j is isa's bit j
            )
        self.qubits = qubits
        """The physical qubits, in the order of the compacted circuit's."""
        self.circuit = circuit
        """The compacted circuit, its classical bits in one register in ``isa``'s order (so that
        aliased registers and bits in no register read the same shots)."""
        self.measured = any(inst.operation.name == "measure" for inst in isa.data)
        """Whether anything is measured (else every bit reads 0, as Qiskit's samplers give)."""
        self.target, self.noise_model = _restricted(device_key, qubits, target, noise_scale)
        """The device's Target on :attr:`qubits`, renumbered, and Aer's noise model of it."""
        self._simulators: dict[Any, Any] = {}

    def method(self, shots: int) -> str:
        """Aer's method for ``shots`` per row: the density matrix (its cost does not grow with
        shots) for a few qubits or many shots, else statevector trajectories with fusion.
        ``benchmarks/bench_noise.py`` on FakeFez, per row: 2 qubits, 1024 shots, 1.5 ms against
        238 ms; 10 qubits (with :data:`AER_OPTIONS`, a busy machine), 256 shots, 3.0 s against
        0.42 s, 1024 shots 3.1 s against 1.5 s: about equal near 2,000 shots.
        """
        n = len(self.qubits)
        return "density_matrix" if n <= 6 or (n <= 12 and shots >= 2000) else "statevector"

    def samples(
        self,
        values: np.ndarray,
        *,
        shots: int,
        seed: int | None,
        twirling: bool = False,
        dd: str | None = None,
    ) -> np.ndarray:
        """The classical bits of every shot of each row of ``values`` (columns as
        ``self.circuit.parameters``), ``(rows, shots, clbits)`` with bit j of the ISA circuit in
        column j, in the order the shots were taken: one Aer job, or with ``twirling`` or a
        ``dd`` sequence one job of the runtime's ``Sampler`` (whose twirling rounds ``shots`` up
        to whole randomizations: the shots axis is the shots it took).
        """
        rows, width = len(values), self.circuit.num_clbits
        if not self.measured or width == 0:
            return np.zeros((rows, shots, width), dtype=bool)
        if twirling or dd:
            return self._runtime_samples(values, shots=shots, seed=seed, twirling=twirling, dd=dd)
        method = self.method(shots)
        if method not in self._simulators:
            from qiskit_aer import AerSimulator  # Aer only where a fake device is simulated

            sim = AerSimulator(noise_model=self.noise_model, method=method, **AER_OPTIONS[method])
            self._simulators[method] = sim
        params = self.circuit.parameters
        binds = [{p: values[:, j] for j, p in enumerate(params)}] if values.shape[1] else None
        job = self._simulators[method].run(
            self.circuit, parameter_binds=binds, shots=shots, seed_simulator=seed, memory=True
        )
        result = job.result()
        text = "".join("".join(result.get_memory(i)) for i in range(rows)).encode()
        bits = (np.frombuffer(text, dtype=np.uint8) == ord("1")).reshape(rows, shots, width)
        return bits[:, :, ::-1]  # the strings print bit 0 last

    def _runtime_samples(
        self, values: np.ndarray, *, shots: int, seed: int | None, twirling: bool, dd: str | None
    ) -> np.ndarray:
        each = shots
        if twirling:  # shots in whole randomizations, each one circuit
            each = twirled_shots(shots)[1]
        method = self.method(each)
        if ("runtime", method) not in self._simulators:
            from qiskit_aer import AerSimulator  # Aer only where a fake device is simulated

            self._simulators["runtime", method] = AerSimulator(
                noise_model=self.noise_model, target=self.target, method=method, **AER_OPTIONS[method]
            )
        sampler = runtime_sampler(self._simulators["runtime", method], twirling=twirling, dd=dd, seed=seed)
        (result,) = sampler.run([(self.circuit, values)], shots=shots).result()
        bits = result.data[self.circuit.cregs[0].name].to_bool_array(order="little")
        return bits.reshape(len(values), -1, self.circuit.num_clbits)


def compact(
    isa: QuantumCircuit, target: Target, device_key: str, noise_scale: float = 1.0
) -> Compacted | None:
    """The compacted form of ``isa`` (its noise model's error rates times ``noise_scale``), or
    None when it holds delays (kept on the runtime path).
    """
    if any(inst.operation.name == "delay" for inst in isa.data):
        return None
    return Compacted(isa, target, device_key, noise_scale)


class CompactSampler(BaseSamplerV2):
    """The fast noisy simulation of a device, as a Qiskit sampler: ISA circuits of a fake device
    (or of any ``BackendV2`` whose Target has error rates) in, bitstrings out, with the
    distribution of qiskit-ibm-runtime's local testing mode at a fraction of its time.

    Each PUB's circuit is compacted onto the qubits it uses and simulated by Aer with the
    device's noise restricted to them (its error rates times ``noise_scale``, T1 and T2 divided
    by it: 0 is noiseless), all parameter rows in one Aer job. A circuit holding delays is
    refused: relaxation during delays is the runtime's to simulate.

    Args:
        backend: the device (its Target gives the noise; nothing is run on it).
        default_shots: shots per PUB unless the PUB or ``run`` says otherwise.
        seed: seeds the PUBs of every run, each PUB its own child of this seed (as Qiskit's
            samplers, a run with the same PUBs gives the same bitstrings; None: unseeded).
        noise_scale: every error rate times this, in [0, 10].
        twirling: gate and measurement twirling, by qiskit-ibm-runtime's ``Sampler``.
        dd: a dynamical decoupling sequence (``XX``, ``XpXm``, ``XY4``), by the same.

    Example:
        >>> from qiskit import QuantumCircuit, transpile
        >>> from qiskit_ibm_runtime.fake_provider import FakeManilaV2
        >>> bell = QuantumCircuit(2)
        >>> _ = bell.h(0)
        >>> _ = bell.cx(0, 1)
        >>> bell.measure_all()
        >>> device = FakeManilaV2()
        >>> isa = transpile(bell, device, seed_transpiler=0)
        >>> (result,) = CompactSampler(device, seed=1).run([isa]).result()
        >>> counts = result.data.meas.get_counts()
        >>> sorted(counts) == ["00", "01", "10", "11"], (counts.get("00", 0) + counts.get("11", 0)) > 950
        (True, True)

    """

    def __init__(
        self,
        backend: Any,
        *,
        default_shots: int = 1024,
        seed: int | None = None,
        noise_scale: float = 1.0,
        twirling: bool = False,
        dd: str | None = None,
    ) -> None:
        target = getattr(backend, "target", None)
        if target is None:
            raise BackendError(f"{type(backend).__name__} has no Target to take a noise model from.")
        self.backend = backend
        self.default_shots = SETTING["shots"].check(default_shots, label="CompactSampler default_shots")
        self.seed = None if seed is None else SETTING["seed"].check(seed, label="CompactSampler seed")
        self.noise_scale = SETTING["noise_scale"].check(noise_scale, label="CompactSampler noise_scale")
        self.twirling = SETTING["twirling"].check(twirling, label="CompactSampler twirling")
        self.dd = None if dd is None else SETTING["dd"].check(dd, label="CompactSampler dd")
        self._compacted: dict[str, Compacted] = {}

    def reseeded(self, seed: int) -> CompactSampler:
        """A copy with another seed, sharing what it compacted (a runner gives each job
        its own seed this way).
        """
        other = CompactSampler(
            self.backend,
            default_shots=self.default_shots,
            seed=seed,
            noise_scale=self.noise_scale,
            twirling=self.twirling,
            dd=self.dd,
        )
        other._compacted = self._compacted
        return other

    def _for(self, circuit: QuantumCircuit) -> Compacted:
        key = COMPACTED(circuit=circuit)
        if key not in self._compacted:
            self._check_isa(circuit)
            made = compact(
                circuit, self.backend.target, getattr(self.backend, "name", "device"), self.noise_scale
            )
            if made is None:
                raise BackendError(
                    f"{circuit.name!r} holds delays; relaxation during delays is the runtime's to "
                    "simulate: run it through qiskit-ibm-runtime's local testing mode."
                )
            self._compacted[key] = made
        return self._compacted[key]

    def _check_isa(self, circuit: QuantumCircuit) -> None:
        """Refuse what the device could not run, as qiskit-ibm-runtime's sampler does: a circuit
        wider than the device, or an instruction its Target lacks on those qubits (it would be
        simulated without the noise it has nowhere).
        """
        target, name = self.backend.target, getattr(self.backend, "name", "the device")
        if target.num_qubits is not None and circuit.num_qubits > target.num_qubits:
            raise BackendError(
                f"{circuit.name!r} has {circuit.num_qubits} qubits, {name} has {target.num_qubits}: "
                "transpile it for the device first."
            )
        for inst in circuit.data:
            op = inst.operation.name
            if op == "barrier":
                continue
            qargs = tuple(circuit.find_bit(q).index for q in inst.qubits)
            if not target.instruction_supported(op, qargs):
                raise BackendError(
                    f"{circuit.name!r} is not an ISA circuit of {name}: {op} on qubits {qargs} is not "
                    "in its Target; transpile it for the device first."
                )

    def run(
        self, pubs: Iterable[Any], *, shots: int | None = None
    ) -> PrimitiveJob[PrimitiveResult[SamplerPubResult]]:
        """Sample every PUB (circuit, parameter values, shots), one Aer job each."""
        coerced = [SamplerPub.coerce(pub, shots if shots is not None else self.default_shots) for pub in pubs]
        job = PrimitiveJob(self._run, coerced)
        job._submit()
        return job

    def _run(self, pubs: list[SamplerPub]) -> PrimitiveResult[SamplerPubResult]:
        results = []
        children = np.random.SeedSequence(self.seed).spawn(len(pubs)) if self.seed is not None else None
        for i, pub in enumerate(pubs):
            circuit = pub.circuit
            compacted = self._for(circuit)
            shape = pub.parameter_values.shape
            values = pub.parameter_values.as_array(compacted.circuit.parameters)
            flat = (
                values.reshape(-1, values.shape[-1])
                if circuit.num_parameters
                else np.zeros((int(np.prod(shape, dtype=int)), 0))
            )
            seed = None if children is None else int(children[i].generate_state(1, dtype=np.uint32)[0])
            bits = compacted.samples(flat, shots=pub.shots, seed=seed, twirling=self.twirling, dd=self.dd)
            data = {}
            for creg in circuit.cregs:  # every register reads the same shots, in order
                columns = [circuit.find_bit(b).index for b in creg]
                data[creg.name] = BitArray.from_bool_array(bits[:, :, columns], order="little").reshape(shape)
            metadata = {"shots": bits.shape[1], "circuit_metadata": circuit.metadata}  # as Qiskit's samplers
            results.append(SamplerPubResult(DataBin(**data, shape=shape), metadata=metadata))
        return PrimitiveResult(results, metadata={"version": 2})
