"""A fake IBM Quantum service: qiskit-ibm-runtime's own unit-test mocks of its service
(``fake_runtime_service.py``, ``fake_runtime_client.py``, ``fake_api_backend.py``, vendored
beside this file), with a server behind them that does what IBM's does with what the client
sends: it validates the executor's parameters against the wire schema (``ParamsModel``),
decodes them into the ``QuantumProgram`` the client encoded, runs it with the runtime's own
local simulator of the device and encodes the result in the wire schema, which the client's
own decoders read back. Jobs live on the server, not in the client, so a new client (a
resumed run) finds them by id, as on IBM Quantum.

What the tests steer: jobs that fail or are cancelled, a client killed or interrupted while
it waits, a result with items missing, usage still pending, a recalibration.
"""

from __future__ import annotations

import hashlib
import json
import os
import pickle
import uuid
from typing import Any

from ibm_quantum_schemas.executor.version_2_0 import (
    ItemMetadataModel,
    MetadataModel,
    ParamsModel,
    QuantumProgramResultItemModel,
    QuantumProgramResultModel,
)
from qiskit_ibm_runtime import fake_provider
from qiskit_ibm_runtime.api.exceptions import RequestsApiError
from qiskit_ibm_runtime.fake_provider.executor.run_quantum_program import run_quantum_program
from qiskit_ibm_runtime.options_models import SimulatorOptions
from qiskit_ibm_runtime.quantum_program.converters.converters_2_0 import (
    CompressedTensorModel,
    passthrough_data_to_2_0,
    quantum_program_from_2_0,
)

from .fake_api_backend import FakeApiBackendSpecs
from .fake_runtime_client import BaseFakeRuntimeClient
from .fake_runtime_service import FakeRuntimeService

__all__ = ["FakeApiBackendSpecs", "Killed", "Server", "Service"]


class Killed(BaseException):
    """The client process dies while it waits (SIGKILL, a power cut): nothing of it runs on."""


class Job:
    """One job on the server: QUEUED, RUNNING, then its final state, one step per status poll."""

    def __init__(self, job_id: str, backend_name: str, params: dict, session_id: str, final: str) -> None:
        self.job_id = job_id
        self.backend_name = backend_name
        ParamsModel.model_validate(params)  # the wire schema: refused if malformed
        self.params = params
        self.session_id = session_id
        self.final = final
        self.status = "QUEUED"
        self.result: str | None = None
        self.reason: str | None = None

    def to_dict(self) -> dict[str, Any]:
        return {
            "id": self.job_id,
            "backend": self.backend_name,
            "state": {"status": self.status, "reason": self.reason, "reasonCode": None},
            "program": {"id": "executor"},
            "image": "",
            "session_id": self.session_id,
            "created": "2026-12-24T00:00:00Z",
            "params": {"version": 2},
        }


class Server(BaseFakeRuntimeClient):
    """The mocks' runtime client, as the service's server: it runs the executor's programs."""

    def __init__(
        self, backend_specs: list[FakeApiBackendSpecs], models: dict[str, str], **kwargs: Any
    ) -> None:
        super().__init__(backend_specs=backend_specs, **kwargs)
        self.models = models
        """Backend name -> the class name of the fake device whose noise the server simulates it
        with."""
        self.store: str | None = None
        """Where the server keeps itself (its jobs) after each change, for clients in other
        processes (:meth:`load`); None: in memory only."""
        self.submitted: list[str] = []
        self.finals: list[str] = []
        """Final states of the next jobs (default COMPLETED): FAILED, CANCELLED."""
        self.interrupt: tuple[int, BaseException | None] | None = None
        """``(n, exc)``: the first status poll after the n-th submission raises ``exc`` (Killed:
        the client dies; KeyboardInterrupt: Ctrl-C), once; ``exc`` None: the client's process is
        killed there and then (``os._exit``, nothing of it runs on)."""
        self.drop_items = 0
        """Items (PUBs) the next result leaves out."""
        self.usage_pending = False
        self.qpu_seconds = 2.5

    # the 0.51 client's calls that the vendored mocks predate
    def list_backends(self, include_mocks: bool = False, crn: str | None = None) -> list[dict[str, Any]]:
        return [
            {
                "name": b.name,
                "class": "device",
                "status": {"name": "online"},
                "queue_length": 0,
                "qubits": b.configuration["n_qubits"],
            }
            for b in self._backends
            if b.has_access(crn)
        ]

    def backend_configuration(self, backend_name: str, refresh: bool = False, calibration_id: Any = None):
        return super().backend_configuration(backend_name)

    def recalibrate(self, backend_name: str, factor: float) -> None:
        """New calibration data: every gate error of ``backend_name`` times ``factor``."""
        props = self._find_backend(backend_name).properties
        for gate in props["gates"]:
            for p in gate["parameters"]:
                if p["name"] == "gate_error":
                    p["value"] *= factor

    def program_run(self, program_id: str, backend_name: str | None, params: dict, **kwargs: Any) -> dict:
        job_id = uuid.uuid4().hex
        final = self.finals.pop(0) if self.finals else "COMPLETED"
        session = kwargs.get("session_id") or job_id
        self._jobs[job_id] = Job(job_id, backend_name or self._backends[0].name, params, session, final)
        self.submitted.append(job_id)
        self._save()
        return {"id": job_id, "backend": self._jobs[job_id].backend_name}

    def job_get(self, job_id: str, exclude_params: bool = True) -> dict[str, Any]:
        if self.interrupt is not None and len(self.submitted) >= self.interrupt[0]:
            raised, self.interrupt = self.interrupt[1], None
            if raised is None:
                os._exit(137)  # as SIGKILL: no handler, no clean-up
            raise raised
        job = self._get_job(job_id)
        if job.status == "QUEUED":
            job.status = "RUNNING"
        elif job.status == "RUNNING":
            self._finish(job)
        self._save()
        return job.to_dict()

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        state["_job_classes"] = []  # the mocked client's, set by the service: not the server's
        state["interrupt"] = None  # what happens to one client process, not the server's state
        return state

    def _save(self) -> None:
        if self.store is not None:
            data = pickle.dumps(self)
            tmp = f"{self.store}.tmp"
            with open(tmp, "wb") as f:
                f.write(data)
            os.replace(tmp, self.store)

    @classmethod
    def load(cls, store: str) -> Server:
        """The server a client in another process left at ``store``, keeping itself there."""
        with open(store, "rb") as f:
            server = pickle.load(f)
        server.store = store
        return server

    def _finish(self, job: Job) -> None:
        job.status = job.final
        if job.final != "COMPLETED":
            job.reason = "Kaboom!" if job.final == "FAILED" else None
            job.result = "Kaboom!"
            return
        program, options = quantum_program_from_2_0(ParamsModel.model_validate(job.params))
        content = json.dumps(job.params, sort_keys=True, default=str).encode()
        seed = int(hashlib.sha256(content).hexdigest()[:8], 16)  # the same program, the same shots
        model = getattr(fake_provider, self.models[job.backend_name])()
        result = run_quantum_program(model, program, SimulatorOptions(seed_simulator=seed))
        items = list(result)
        items = items[: len(items) - self.drop_items]
        self.drop_items = 0
        job.result = QuantumProgramResultModel(
            data=[
                QuantumProgramResultItemModel(
                    results={k: CompressedTensorModel.from_numpy(v) for k, v in item.items()},
                    metadata=ItemMetadataModel(),
                )
                for item in items
            ],
            metadata=MetadataModel(chunk_timing=[]),
            passthrough_data=passthrough_data_to_2_0(result.passthrough_data),
            semantic_role=getattr(result, "_semantic_role", None) or program._semantic_role,
        ).model_dump_json()

    def job_results(self, job_id: str) -> str:
        return self._get_job(job_id).result

    def job_cancel(self, job_id: str) -> None:
        job = self._get_job(job_id)
        if job.status not in ("COMPLETED", "FAILED", "CANCELLED"):
            job.status = job.final = "CANCELLED"

    def job_metadata(self, job_id: str) -> dict[str, Any]:
        job = self._get_job(job_id)
        done = job.status == "COMPLETED" and not self.usage_pending
        return {
            "usage": {
                "status": "completed" if done else "pending",
                "qpu_charge_time_seconds": self.qpu_seconds,
            }
        }

    def _get_job(self, job_id: str, exclude_params: bool | None = None) -> Any:
        if job_id not in self._jobs:
            raise RequestsApiError("Job not found", status_code=404)
        return self._jobs[job_id]


class Service(FakeRuntimeService):
    """The mocks' service over a :class:`Server` (the 0.51 client lists backends as pairs)."""

    def _discover_backends_from_instance(self, instance: str) -> list[tuple[str, bool]]:
        return [(b["name"], False) for b in super()._discover_backends_from_instance(instance)]


def service(server: Server) -> Service:
    """A client of ``server``, as ``QiskitRuntimeService()`` gives with saved credentials."""
    return Service(channel="ibm_quantum_platform", token="not-a-real-token", runtime_client=server)
