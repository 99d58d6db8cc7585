"""Resource counts of templates and their transpiled (ISA) versions."""

from __future__ import annotations

from typing import Any

from qiskit import QuantumCircuit

from .base import Backend

__all__ = ["resource_counts", "template_report"]


def resource_counts(circuit: QuantumCircuit) -> dict[str, Any]:
    """Qubits used, depth, two-qubit gate count and depth, parameters, operation counts."""
    ops = dict(circuit.count_ops())
    active = {
        circuit.find_bit(q).index
        for inst in circuit.data
        for q in inst.qubits
        if inst.operation.name != "barrier"
    }
    two = sum(
        1 for inst in circuit.data if len(inst.qubits) == 2 and inst.operation.name != "barrier"
    )
    return {
        "qubits": len(active),
        "depth": circuit.depth(),
        "two_qubit_gates": two,
        "two_qubit_depth": circuit.depth(lambda inst: len(inst.qubits) == 2),
        "parameters": circuit.num_parameters,
        "operations": {k: int(v) for k, v in sorted(ops.items())},
    }


def template_report(template: QuantumCircuit, backend: Backend | None = None) -> dict[str, Any]:
    """Counts of the logical template and, for a circuit backend, of the circuit it runs."""
    report: dict[str, Any] = {"name": template.name, "logical": resource_counts(template)}
    if backend is not None and backend.name != "exact":
        isa = backend.transpiled(template, measured=backend.shots is not None)
        report["backend"] = backend.name
        report["transpiled"] = resource_counts(isa)
    return report
