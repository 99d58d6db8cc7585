"""Resource counts of templates and their transpiled (ISA) versions."""

from __future__ import annotations

from typing import Any

from qiskit import QuantumCircuit

from .base import Backend

__all__ = ["device_report", "estimated_success", "resource_counts", "template_report"]


def resource_counts(circuit: QuantumCircuit) -> dict[str, Any]:
    """Qubits used, depth, two-qubit gate count and depth, parameters, operation counts."""
    ops = dict(circuit.count_ops())
    active = {
        circuit.find_bit(q).index
        for inst in circuit.data
        for q in inst.qubits
        if inst.operation.name != "barrier"
    }
    two = sum(1 for inst in circuit.data if len(inst.qubits) == 2 and inst.operation.name != "barrier")
    return {
        "qubits": len(active),
        "depth": circuit.depth(),
        "two_qubit_gates": two,
        "two_qubit_depth": circuit.depth(
            lambda inst: len(inst.qubits) == 2 and inst.operation.name != "barrier"
        ),
        "parameters": circuit.num_parameters,
        "operations": {k: int(v) for k, v in sorted(ops.items())},
    }


def template_report(template: QuantumCircuit, backend: Backend | None = None) -> dict[str, Any]:
    """Counts of the logical template and, for a circuit backend, of the circuit it runs."""
    report: dict[str, Any] = {"name": template.name, "logical": resource_counts(template)}
    if backend is not None and backend.name != "exact":
        report["backend"] = backend.name
        if hasattr(backend, "device"):
            report["transpiled"] = device_report(template, backend)
        else:
            report["transpiled"] = resource_counts(backend.transpiled(template))
    return report


def estimated_success(isa: QuantumCircuit, target: Any) -> float:
    """Product over the ISA circuit's operations of ``1 - error`` from the device's own gate and
    readout error rates (``Target`` instruction properties); an upper bound on the chance that
    a shot runs without any error.
    """
    p = 1.0
    for inst in isa.data:
        name = inst.operation.name
        if name in ("barrier", "delay") or name not in target.operation_names:
            continue
        qargs = tuple(isa.find_bit(q).index for q in inst.qubits)
        props = target[name].get(qargs)
        if props is not None and props.error is not None:
            p *= 1.0 - props.error
    return p


def device_report(template: QuantumCircuit, backend: Backend) -> dict[str, Any]:
    """ISA counts of ``template`` on a device backend with its estimated success probability
    and the duration of one shot (circuit schedule plus the device's repetition delay).
    """
    isa = backend.transpiled(template, measured=True)
    device = backend.device  # type: ignore[attr-defined]
    target = device.target
    config = device.configuration() if hasattr(device, "configuration") else None
    rep_delay = float(getattr(config, "default_rep_delay", 250e-6) or 250e-6)
    try:
        duration = float(isa.estimate_duration(target, unit="s"))
    except Exception:  # a target without durations
        duration = float("nan")
    return {
        **resource_counts(isa),
        "device": device.name,
        "estimated_success": estimated_success(isa, target),
        "shot_seconds": duration + rep_delay,
    }
