"""Resource counts of templates and their transpiled (ISA) versions, estimated success on a
device, and the job plan (QPU-time estimate) of a run before it is submitted.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

from qiskit import QuantumCircuit

from .base import Backend

__all__ = ["JobPlan", "device_report", "estimated_success", "job_plan", "resource_counts", "template_report"]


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


@dataclass(frozen=True, kw_only=True)
class JobPlan:
    """What a plan will submit to a device, and an estimate of its QPU time, before it runs."""

    backend: str
    """Backend name."""
    device: str
    """Device name."""
    setup_jobs: int
    """Jobs before the heuristic's (QAOA's optimisation through the backend; 0 otherwise)."""
    setup: str
    """What the set-up jobs are for ("" when there are none)."""
    schedule: str
    """The search's schedule: eager (all rows known), lazy or frontier (the search decides)."""
    heuristic_jobs: int
    """Heuristic jobs (lazy and frontier: those of the same search on exact values)."""
    pubs_per_job: int
    """PUBs in each job."""
    rows: int
    """Parameter rows in all jobs, set-up included (lazy, frontier: as in the exact search)."""
    max_rows: int
    """Upper bound of ``rows``: every reachable node, set-up included."""
    shots_per_row: int
    """Shots per row."""
    shot_seconds: float
    """Duration of one shot: the ISA circuit's schedule plus the repetition delay."""
    estimated_qpu_seconds: float
    """rows x shots x shot_seconds; the service's overheads come on top."""
    max_qpu_seconds: float
    """The same for ``max_rows``."""
    estimated_success: float
    """Estimated probability that a shot runs without error."""
    two_qubit_gates: int
    """Two-qubit gates of the ISA circuit."""

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return asdict(self)


def job_plan(
    template: QuantumCircuit,
    backend: Backend,
    *,
    rows: int,
    heuristic_jobs: int,
    max_rows: int | None = None,
    schedule: str = "eager",
    setup_jobs: int = 0,
    setup: str = "",
) -> JobPlan:
    """The :class:`JobPlan` of running ``template`` for ``rows`` heuristic rows plus
    ``setup_jobs`` one-row set-up jobs on a device backend.

    QPU seconds = rows x shots x (the ISA circuit's duration + the device's repetition delay),
    from the device's own timing data.

    Raises:
        ValueError: ``backend`` is not a device backend (fake:NAME or ibm[:NAME]).

    """
    if not hasattr(backend, "device"):
        raise ValueError("job_plan needs a device backend object (fake:NAME or ibm[:NAME]).")
    report = device_report(template, backend)
    total = setup_jobs + rows
    bound = setup_jobs + (rows if max_rows is None else max_rows)
    shots = int(backend.shots or 0)
    return JobPlan(
        backend=backend.name,
        device=report["device"],
        setup_jobs=setup_jobs,
        setup=setup,
        schedule=schedule,
        heuristic_jobs=heuristic_jobs,
        pubs_per_job=1,
        rows=total,
        max_rows=bound,
        shots_per_row=shots,
        shot_seconds=report["shot_seconds"],
        estimated_qpu_seconds=total * shots * report["shot_seconds"],
        max_qpu_seconds=bound * shots * report["shot_seconds"],
        estimated_success=report["estimated_success"],
        two_qubit_gates=report["two_qubit_gates"],
    )
