"""What reuse is keyed on: the content of everything a reused result depends on.

Every cache and checkpoint of the package finds its entries again through a :class:`Key`
declared here, never through a name, an object id or a printed form. A key declares its
inputs, each of a :data:`KINDS` kind, and hashes each input by its content:

- ``circuit``: the circuit's QPY serialisation (every instruction, gate definitions,
  operators such as a ``PauliEvolutionGate``'s, registers, global phase), made canonical
  first: each parameter gets a UUID derived from its name (QPY records each parameter's random
  UUID, so two equal builds would otherwise differ), and the circuit's own name is dropped
  (Qiskit numbers unnamed circuits per process); its metadata (a model's column order among
  it) and its layout (initial positions and routing permutation: QPY writes a layout's
  registers in set order, which differs from call to call) are hashed beside it;
- ``array``: dtype, shape and bytes;
- ``json``: canonical JSON (sorted keys);
- ``text``: the string.

A key is computed afresh from the object each time (a circuit edited in place gets its new
key). The tests are generated from :data:`KEYS`: changing any one declared input changes the
key, and the same inputs give the same key in another process.
"""

from __future__ import annotations

import hashlib
import io
import json
import uuid
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = [
    "CALIBRATION",
    "COMPACTED",
    "JOB",
    "KEYS",
    "KINDS",
    "QAOA_PARAMETERS",
    "TRANSPILED",
    "Key",
    "digest",
]

_NAMESPACE = uuid.UUID("2b9d5f0e-3c41-4a8e-9f27-6d1e8c0a4b73")
"""The namespace of the canonical parameter UUIDs (any fixed value: it only has to be fixed)."""


def _circuit(circuit: Any) -> bytes:
    from qiskit import QuantumCircuit, qpy
    from qiskit.circuit import Parameter

    if not isinstance(circuit, QuantumCircuit):
        raise TypeError(f"a circuit key input must be a QuantumCircuit, got {type(circuit).__name__}.")
    mapping = {p: Parameter(p.name, uuid=uuid.uuid5(_NAMESPACE, p.name)) for p in circuit.parameters}
    canonical = circuit.assign_parameters(mapping, inplace=False) if mapping else circuit.copy()
    canonical.name = "canonical"
    canonical.metadata = {}
    layout = canonical.layout
    canonical._layout = None  # QPY writes a layout's registers in set order: described below instead
    buf = io.BytesIO()
    qpy.dump(canonical, buf)
    described = {
        "metadata": circuit.metadata or {},
        "layout": None
        if layout is None
        else {
            "initial": layout.initial_index_layout(filter_ancillas=False),
            "routing": layout.routing_permutation(),
            "inputs": len(layout.input_qubit_mapping),
        },
    }
    return buf.getvalue() + b"\0described\0" + json.dumps(described, sort_keys=True, default=str).encode()


def _array(value: Any) -> bytes:
    a = np.ascontiguousarray(value)
    if a.dtype.kind in "iub":
        a = a.astype(np.int64)
    elif a.dtype.kind == "f":
        a = a.astype(np.float64)
    return f"{a.dtype.str}{a.shape}".encode() + a.tobytes()


def _json(value: Any) -> bytes:
    return json.dumps(value, sort_keys=True, default=str).encode()


def _text(value: Any) -> bytes:
    if not isinstance(value, str):
        raise TypeError(f"a text key input must be a str, got {type(value).__name__}.")
    return value.encode()


KINDS: dict[str, Callable[[Any], bytes]] = {
    "array": _array,
    "circuit": _circuit,
    "json": _json,
    "text": _text,
}
"""How each kind of input is turned into the bytes its key hashes."""


def digest(kind: str, value: Any) -> str:
    """SHA-256 (hex) of one input of ``kind`` (a circuit's content, an array's bytes, ...)."""
    return hashlib.sha256(KINDS[kind](value)).hexdigest()


@dataclass(frozen=True)
class Key:
    """A declared key: its name, and its inputs by name with their kinds."""

    name: str
    """What it keys (and a prefix of every key it makes, so two keys never share a value)."""
    inputs: Mapping[str, str]
    """Every input the reused result depends on, each with its kind in :data:`KINDS`."""
    doc: str
    """What is reused, and where."""

    def __post_init__(self) -> None:
        unknown = sorted(set(self.inputs.values()) - set(KINDS))
        if unknown:
            raise ValueError(f"Key {self.name!r} declares kinds {unknown}; the kinds are {sorted(KINDS)}.")

    def __call__(self, **values: Any) -> str:
        """The key of these inputs: each declared one given, no other."""
        missing = sorted(set(self.inputs) - set(values))
        extra = sorted(set(values) - set(self.inputs))
        if missing or extra:
            raise TypeError(
                f"key {self.name!r} takes {sorted(self.inputs)}; missing {missing}, unknown {extra}."
            )
        h = hashlib.sha256(self.name.encode())
        for name in sorted(self.inputs):
            h.update(f"\0{name}\0".encode())
            h.update(digest(self.inputs[name], values[name]).encode())
        return h.hexdigest()


TRANSPILED = Key(
    "transpiled",
    {"circuit": "circuit", "target": "json", "qiskit": "text", "format": "json"},
    "A transpiled circuit (the transpile cache, in memory and on disk): the circuit as given, what "
    "the compiler depends on (Target content, level, seeds), the Qiskit version, the file format.",
)
COMPACTED = Key(
    "compacted",
    {"circuit": "circuit"},
    "A fake device's compacted circuit and noise model, within one sampler (whose device and noise "
    "scale are fixed): the ISA circuit as given, registers and layout included.",
)
CALIBRATION = Key(
    "calibration",
    {"circuit": "circuit"},
    "Readout assignment matrices, within one runner: the measured ISA circuit they calibrate.",
)
JOB = Key(
    "job",
    {
        "runner": "json",
        "kind": "text",
        "circuit": "circuit",
        "observables": "json",
        "rows": "array",
        "seeds": "json",
    },
    "A finished job's estimate (the job checkpoints of a run folder): the runner's whole "
    "description, what was asked (probabilities or expectation values, of which observables), "
    "the template, the parameter rows and the seeds its samples drew.",
)
QAOA_PARAMETERS = Key(
    "qaoa-parameters",
    {
        "config": "json",
        "optimizer": "json",
        "environment": "text",
        "start": "json",
        "goal": "json",
        "graph": "json",
        "backend": "json",
        "seed": "json",
        "version": "text",
    },
    "Optimised QAOA angles (the parameter cache): the whole config, the optimiser's settings, "
    "the problem (environment, start, goal, graph settings) and the runner they are optimised on.",
)

KEYS: dict[str, Key] = {k.name: k for k in (TRANSPILED, COMPACTED, CALIBRATION, JOB, QAOA_PARAMETERS)}
"""Every key the package reuses results by."""
