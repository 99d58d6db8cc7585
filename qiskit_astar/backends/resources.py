"""Resource counts of templates and their transpiled (ISA) versions, estimated success on a
device, and the job plan (QPU-time estimate) of a run before it is submitted.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

from qiskit import QuantumCircuit

from ..exceptions import InvalidValue
from .base import Runner
from .mitigation import CALIBRATION_SHOTS, calibration_circuits, fold_two_qubit_gates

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


def template_report(template: QuantumCircuit, backend: Runner | None = None) -> dict[str, Any]:
    """Counts of the logical template and, for a circuit backend, of the circuit it runs."""
    report: dict[str, Any] = {"name": template.name, "logical": resource_counts(template)}
    if backend is not None and backend.runs_circuits:
        report["backend"] = backend.name
        if backend.target is not None:
            report["transpiled"] = device_report(template, backend)
        else:
            report["transpiled"] = resource_counts(backend.transpiled(template))
    return report


def estimated_success(isa: QuantumCircuit, target: Any, noise_scale: float = 1.0) -> float | None:
    """Product over the ISA circuit's operations of ``1 - error`` from the device's own gate and
    readout error rates (``Target`` instruction properties), each times ``noise_scale`` (at most
    1) as a scaled fake device's noise model has them; an upper bound on the chance that a shot
    runs without any error. None when the Target holds no error rate for any of them.
    """
    p, known = 1.0, False
    for inst in isa.data:
        name = inst.operation.name
        if name in ("barrier", "delay") or name not in target.operation_names:
            continue
        qargs = tuple(isa.find_bit(q).index for q in inst.qubits)
        props = (target[name] or {}).get(qargs)
        if props is not None and props.error is not None:
            error = props.error
            if isinstance(error, bool) or not isinstance(error, int | float) or not 0.0 <= error <= 1.0:
                raise InvalidValue(
                    f"the Target's error rate of {name} on qubits {qargs} is {error!r}; an error rate "
                    "is a probability, in [0, 1]."
                )
            p *= 1.0 - min(error * noise_scale, 1.0)
            known = True
    return p if known else None


def device_report(template: QuantumCircuit, backend: Runner) -> dict[str, Any]:
    """ISA counts of ``template`` on a runner with a Target, its estimated success probability
    and the duration of one shot (circuit schedule plus the device's repetition delay), with
    ``unknown`` saying in words what the Target does not tell (None in the numbers).
    """
    isa = backend.transpiled(template, measured=True)
    target = backend.target
    if target is None:
        raise InvalidValue(f"{backend.name} has no Target: it runs no ISA circuits.")
    device = getattr(backend, "device", None)
    unknown = []
    scale = float(backend.executor.describe().get("noise_scale", 1.0))  # a scaled fake device's
    success = estimated_success(isa, target, scale)
    if success is None:
        unknown.append("the Target holds no error rates, so the estimated success is unknown")
    try:
        duration: float | None = float(isa.estimate_duration(target, unit="s"))
    except Exception:  # a target without durations
        duration = None
        unknown.append("the Target holds no gate durations, so the QPU time is unknown")
    configuration = getattr(device, "configuration", None)
    config = configuration() if callable(configuration) else None
    rep_delay = getattr(config, "default_rep_delay", None)
    if rep_delay is None and duration is not None:
        unknown.append("the backend gives no repetition delay: shot time is the circuit's alone")
    meta = isa.metadata or {}
    return {
        **resource_counts(isa),
        "device": device.name if device is not None else backend.name,
        "transpile_seed": meta.get("transpile_seed"),
        "seeds_tried": meta.get("seeds_tried", 1),
        "estimated_success": success,
        "shot_seconds": None if duration is None else duration + float(rep_delay or 0.0),
        "unknown": "; ".join(unknown),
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
    shot_seconds: float | None
    """Duration of one shot: the ISA circuit's schedule plus the repetition delay (None: the
    Target has no durations); with ZNE, one shot of each folded circuit as well."""
    estimated_qpu_seconds: float | None
    """rows x shots x shot_seconds, plus the readout calibration's shots at their own
    duration; the service's overheads come on top."""
    max_qpu_seconds: float | None
    """The same for ``max_rows``."""
    estimated_success: float | None
    """Estimated probability that a shot runs without error (None: the Target has no errors)."""
    two_qubit_gates: int
    """Two-qubit gates of the ISA circuit."""
    unknown: str = ""
    """What the Target does not tell, in words ("" when it tells everything)."""
    mitigation: str | None = None
    """The runner's mitigation of its estimates: readout, zne, both, or None."""
    circuits_per_row: int = 1
    """Circuits each row runs (ZNE: one per noise scale, in as many jobs per batch)."""
    calibration_circuits: int = 0
    """Readout calibration circuits (one job, once per ISA circuit)."""
    calibration_shots: int = 0
    """Shots of all calibration circuits."""
    total_shots: int = 0
    """Every shot the plan submits: rows x circuits per row x shots, plus the calibration's."""
    on_device: bool = True
    """Whether it runs on a device with a Target (else a local simulation: no QPU time)."""

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return asdict(self)


def job_plan(
    template: QuantumCircuit,
    backend: Runner,
    *,
    rows: int,
    heuristic_jobs: int,
    max_rows: int | None = None,
    schedule: str = "eager",
    setup_jobs: int = 0,
    setup: str = "",
) -> JobPlan:
    """The :class:`JobPlan` of running ``template`` for ``rows`` heuristic rows plus
    ``setup_jobs`` one-row set-up jobs on a circuit backend.

    On a device (a runner with a Target), QPU seconds = rows x shots x (the ISA circuit's
    duration + the device's repetition delay), from the device's own timing data; elsewhere the
    plan counts jobs, rows and shots, and the QPU time is None.
    """
    if backend.target is not None:
        report = device_report(template, backend)
    else:  # a simulator or a primitive without a backend: the counts, no QPU time
        report = {
            "device": backend.name,
            "shot_seconds": None,
            "estimated_success": None,
            "two_qubit_gates": resource_counts(backend.transpiled(template))["two_qubit_gates"],
            "unknown": "a local simulation (no Target, no QPU time)",
        }
    total = setup_jobs + rows
    bound = setup_jobs + (rows if max_rows is None else max_rows)
    shots = int(backend.shots_per_row() or 0)
    shot = report["shot_seconds"]
    mitigation = backend.mitigation
    if (
        len(mitigation.scales) > 1 and shot is not None and backend.target is not None
    ):  # the folded circuits run longer
        isa, target = backend.transpiled(template, measured=True), backend.target
        rep = shot - float(isa.estimate_duration(target, unit="s"))  # the repetition delay
        shot += sum(
            float(fold_two_qubit_gates(isa, s, target).estimate_duration(target, unit="s")) + rep
            for s in mitigation.scales[1:]
        )  # one shot at every scale, per row
    cal_shots = mitigation.calibration_circuits * CALIBRATION_SHOTS
    cal_seconds = 0.0  # the readout calibration's own shots: each circuit's schedule and delay
    if cal_shots and shot is not None and backend.target is not None:
        isa, target = backend.transpiled(template, measured=True), backend.target
        rep = report["shot_seconds"] - float(isa.estimate_duration(target, unit="s"))
        cal_seconds = sum(
            CALIBRATION_SHOTS * (float(c.estimate_duration(target, unit="s")) + rep)
            for c in calibration_circuits(isa)
        )
    return JobPlan(
        backend=backend.name,
        device=report["device"],
        setup_jobs=setup_jobs,
        setup=setup,
        schedule=schedule,
        heuristic_jobs=heuristic_jobs * len(mitigation.scales) + (1 if mitigation.readout else 0),
        pubs_per_job=1,
        rows=total,
        max_rows=bound,
        shots_per_row=shots,
        shot_seconds=shot,
        estimated_qpu_seconds=None if shot is None else total * shots * shot + cal_seconds,
        max_qpu_seconds=None if shot is None else bound * shots * shot + cal_seconds,
        estimated_success=report["estimated_success"],
        two_qubit_gates=report["two_qubit_gates"],
        unknown=report["unknown"],
        mitigation=mitigation.name,
        circuits_per_row=len(mitigation.scales),
        calibration_circuits=mitigation.calibration_circuits,
        calibration_shots=cal_shots,
        total_shots=total * len(mitigation.scales) * shots + cal_shots,
        on_device=backend.target is not None,
    )
