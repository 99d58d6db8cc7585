# This code is part of Qiskit.
#
# (C) Copyright IBM 2021-2026.
#
# This code is licensed under the Apache License, Version 2.0. You may
# obtain a copy of this license in the LICENSE.txt file in the root directory
# of this source tree or at http://www.apache.org/licenses/LICENSE-2.0.
#
# Any modifications or derivative works of this code must retain this
# copyright notice, and modified files need to carry a notice indicating
# that they have been altered from the originals.

"""Fake RuntimeClient."""

import base64
import json
import uuid
from datetime import datetime as python_datetime
from datetime import timezone
from typing import Any

from qiskit.providers.exceptions import QiskitBackendNotFoundError

from qiskit_ibm_runtime.api.exceptions import RequestsApiError
from qiskit_ibm_runtime.json import RuntimeEncoder

from .fake_api_backend import FakeApiBackend, FakeApiBackendSpecs


class BaseFakeProgram:
    """Base class for faking a program."""

    def __init__(
        self,
        program_id,
        name,
        data,
        cost,
        description,
        backend_requirements=None,
        parameters=None,
        return_values=None,
        is_public=False,
    ):
        """Initialize a fake program."""
        self._id = program_id
        self._name = name
        self._data = data
        self._cost = cost
        self._description = description
        self._backend_requirements = backend_requirements
        self._parameters = parameters
        self._return_values = return_values
        self._is_public = is_public

    def to_dict(self, include_data=False):
        """Convert this program to a dictionary format."""
        out = {
            "id": self._id,
            "name": self._name,
            "cost": self._cost,
            "description": self._description,
            "is_public": self._is_public,
            "creation_date": "2021-09-13T17:27:42Z",
            "update_date": "2021-09-14T19:25:32Z",
        }
        if include_data:
            out["data"] = base64.standard_b64decode(self._data).decode()
        out["spec"] = {}
        if self._backend_requirements:
            out["spec"]["backend_requirements"] = self._backend_requirements
        if self._parameters:
            out["spec"]["parameters"] = self._parameters
        if self._return_values:
            out["spec"]["return_values"] = self._return_values

        return out


class BaseFakeRuntimeJob:
    """Base class for faking a runtime job."""

    _job_progress = ["QUEUED", "RUNNING", "COMPLETED"]

    def __init__(
        self,
        job_id,
        program_id,
        backend_name,
        final_status,
        image,
        job_tags=None,
        log_level=None,
        session_id=None,
        max_execution_time=None,
        start_session=None,
    ):
        """Initialize a fake job."""
        self._job_id = job_id
        self._status = final_status or "QUEUED"
        self._reason: str | None = None
        self._reason_code: int | None = None
        self._program_id = program_id
        self._backend_name = backend_name
        self._image = image
        self._job_tags = job_tags
        self.log_level = log_level
        self._session_id = session_id
        self._max_execution_time = max_execution_time
        self._start_session = start_session
        self._creation_date = python_datetime.now(timezone.utc)
        if final_status is None:
            self._result = None
        elif final_status == "COMPLETED":
            self._result = json.dumps({"quasi_dists": [{0: 0.5, 3: 0.5}], "metadata": []})
        self._final_status = final_status

    def advance_progress(self):
        """Progress to the next job status."""
        if self._status != self._final_status:
            self._status = self._job_progress[self._job_progress.index(self._status) + 1]

            if self._status == "COMPLETED":
                self._result = json.dumps({"quasi_dists": [{0: 0.5, 3: 0.5}], "metadata": []})

    def to_dict(self):
        """Convert to dictionary format."""
        return {
            "id": self._job_id,
            "backend": self._backend_name,
            "state": {
                "status": self._status,
                "reason": self._reason,
                "reasonCode": self._reason_code,
            },
            "program": {"id": self._program_id},
            "image": self._image,
            "params": {
                "version": 2,
            },
        }

    def result(self):
        """Return job result."""
        return self._result

    def status(self):
        """Return job status."""
        return self._status


class FailedRuntimeJob(BaseFakeRuntimeJob):
    """Class for faking a failed runtime job."""

    _job_progress = ["QUEUED", "RUNNING", "FAILED"]

    def advance_progress(self):
        """Progress to the next job status."""
        super().advance_progress()

        if self._status == "FAILED":
            self._result = "Kaboom!"


class FailedRanTooLongRuntimeJob(BaseFakeRuntimeJob):
    """Class for faking a failed runtime job."""

    _job_progress = ["QUEUED", "RUNNING", "CANCELLED"]

    def advance_progress(self):
        """Progress to the next job status."""
        super().advance_progress()

        if self._status == "CANCELLED":
            self._reason = "RAN TOO LONG"
            self._reason_code = 1305
            self._result = "Kaboom!"


class CancelableRuntimeJob(BaseFakeRuntimeJob):
    """Class for faking a cancelable runtime job."""

    _job_progress = ["QUEUED", "RUNNING"]

    def __init__(self, *args, **kwargs):
        """Initialize a cancellable job."""
        super().__init__(*args, **kwargs)
        self._cancelled = False

    def cancel(self):
        """Cancel the job."""
        self._cancelled = True

    def to_dict(self):
        """Convert to dictionary format."""
        data = super().to_dict()
        if self._cancelled:
            data["state"]["status"] = "CANCELLED"
        return data


class CustomResultRuntimeJob(BaseFakeRuntimeJob):
    """Class for using custom job result."""

    custom_result = "bar"

    def advance_progress(self):
        """Progress to the next job status."""
        super().advance_progress()

        if self._status == "COMPLETED":
            self._result = json.dumps(self.custom_result, cls=RuntimeEncoder)


class BaseFakeRuntimeClient:
    """Base class for faking the runtime client."""

    def __init__(
        self,
        job_classes=None,
        final_status=None,
        job_kwargs=None,
        backend_client=None,
        channel="ibm_quantum_platform",
        num_backends=2,
        backend_specs=None,
        instance=None,
    ):
        """Initialize a fake runtime client."""
        self._jobs = {}
        self._job_classes = job_classes or []
        self._final_status = final_status
        self._job_kwargs = job_kwargs or {}
        self._channel = channel
        self.session_time = 0
        self._sessions = set()
        self._params = {}
        if instance is not None:
            self._instance = instance
        else:
            self._instance = "crn:v1:bluemix:public:quantum-computing:my-region:a/...:...::"

        # Setup the available backends
        if not backend_specs:
            backend_specs = [
                FakeApiBackendSpecs(backend_name=f"backend{idx}") for idx in range(num_backends)
            ]
        self._backends = [FakeApiBackend(specs) for specs in backend_specs]

    def set_job_classes(self, classes):
        """Set job classes to use."""
        if not isinstance(classes, list):
            classes = [classes]
        self._job_classes = classes

    def set_final_status(self, final_status):
        """Set job status to passed in final status instantly."""
        self._final_status = final_status

    def program_run(
        self,
        program_id: str,
        backend_name: str | None,
        params: dict,
        image: str,
        log_level: str | None,
        session_id: str | None = None,
        job_tags: list[str] | None = None,
        max_execution_time: int | None = None,
        start_session: bool | None = None,
        session_time: int | None = None,
        private: int | None = False,
        calibration_id: str | None = None,
    ) -> dict[str, Any]:
        """Run the specified program."""
        job_id = uuid.uuid4().hex
        job_cls = self._job_classes.pop(0) if len(self._job_classes) > 0 else BaseFakeRuntimeJob

        if backend_name is None:
            backend_name = self.list_backends()[0]

        if session_id is None:
            session_id = job_id

        job = job_cls(
            job_id=job_id,
            program_id=program_id,
            backend_name=backend_name,
            final_status=self._final_status,
            image=image,
            log_level=log_level,
            session_id=session_id,
            job_tags=job_tags,
            max_execution_time=max_execution_time,
            start_session=start_session,
            **self._job_kwargs,
        )
        self.session_time = session_time
        self._params = params
        self._jobs[job_id] = job
        if start_session:
            self._sessions.add(job_id)
        return {"id": job_id, "backend": backend_name}

    def job_get(self, job_id: str, exclude_params: bool = True) -> Any:
        """Get the specific job."""
        return self._get_job(job_id, exclude_params).to_dict()

    def jobs_get(
        self,
        limit=None,
        skip=None,
        backend_name=None,
        pending=None,
        program_id=None,
        job_tags=None,
        session_id=None,
        created_after=None,
        created_before=None,
        descending=True,
    ):
        """Get all jobs."""
        pending_statuses = ["QUEUED", "RUNNING"]
        returned_statuses = ["COMPLETED", "FAILED", "CANCELLED"]
        limit = limit or len(self._jobs)
        skip = skip or 0
        jobs = list(self._jobs.values())

        if backend_name:
            jobs = [job for job in jobs if job._backend == backend_name]
        if pending is not None:
            job_status_list = pending_statuses if pending else returned_statuses
            jobs = [job for job in jobs if job._status in job_status_list]
        if program_id:
            jobs = [job for job in jobs if job._program_id == program_id]
        if job_tags:
            jobs = [job for job in jobs if job._job_tags == job_tags]
        if session_id:
            jobs = [job for job in jobs if job._session_id == session_id]
        if created_after:
            jobs = [job for job in jobs if job._creation_date >= created_after]
            jobs = [job for job in jobs if job._creation_date <= created_before]

        count = len(jobs)
        jobs = jobs[skip : limit + skip]
        if descending is False:
            jobs.reverse()

        return {"jobs": [job.to_dict() for job in jobs], "count": count}

    def job_results(self, job_id):
        """Get the results of a program job."""
        return self._get_job(job_id).result()

    def job_cancel(self, job_id):
        """Cancel the job."""
        self._get_job(job_id).cancel()

    def job_delete(self, job_id):
        """Delete the job."""
        self._get_job(job_id)
        del self._jobs[job_id]

    def wait_for_final_state(self, job_id):
        """Wait for the final state of a program job."""
        final_states = ["COMPLETED", "FAILED", "CANCELLED", "CANCELLED - RAN TOO LONG"]
        status = self._get_job(job_id).status()
        while status not in final_states:
            self._get_job(job_id).advance_progress()
            status = self._get_job(job_id).status()

    def _get_job(self, job_id: str, exclude_params: bool | None = None) -> Any:
        """Get job."""
        if job_id not in self._jobs:
            raise RequestsApiError("Job not found", status_code=404)
        return self._jobs[job_id]

    def list_backends(self, crn: str | None = None) -> list[str]:
        """Return IBM backends available for this service instance."""
        return [back.name for back in self._backends if back.has_access(crn)]

    def backend_configuration(
        self,
        backend_name: str,
        calibration_id: str | None = None,
    ) -> dict[str, Any]:
        """Return the configuration a backend."""
        if ret := self._find_backend(backend_name).configuration:
            return ret.copy()
        return None

    def backend_status(self, backend_name: str) -> dict[str, Any]:
        """Return the status of a backend."""
        return self._find_backend(backend_name).status

    def backend_properties(
        self, backend_name: str, datetime: Any = None, calibration_id: str | None = None
    ) -> dict[str, Any]:
        """Return the properties of a backend."""
        if datetime:
            raise NotImplementedError("'datetime' is not supported.")
        if ret := self._find_backend(backend_name).properties:
            return ret.copy()
        return None

    def create_session(
        self,
        backend: str | None = None,
        instance: str | None = None,
        max_time: int | None = None,
        channel: str | None = None,
        mode: str | None = None,
    ) -> dict[str, Any]:
        """Create a session."""
        session_id = uuid.uuid4().hex
        self._sessions.add(session_id)
        return {"id": session_id}

    def close_session(self, session_id: str) -> None:
        """Close the session."""
        if session_id not in self._sessions:
            raise ValueError(f"Session {session_id} not found.")
        self._sessions.remove(session_id)

    def session_details(self, session_id: str) -> dict[str, Any]:
        """Return the details of the session."""
        return {"id": session_id, "mode": "dedicated", "backend_name": "common_backend"}

    def cloud_usage(self) -> dict[str, Any]:
        """Return cloud instance usage information."""
        return {
            "instance_id": "instance_id",
            "plan_id": "plan_id",
            "usage_consumed_seconds": 6000,
            "usage_period": {
                "start_time": "2025-10-01T17:40:06.269Z",
                "end_time": "2025-10-29T17:40:06.269Z",
            },
            "usage_allocation_seconds": 90000,
            "usage_remaining_seconds": 84000,
            "usage_limit_reached": False,
        }

    def job_metadata(self, job_id: str) -> dict[str, Any]:
        """Get job metadata.

        Args:
            job_id: Program job ID.

        Returns:
            Job metadata.
        """
        return {}

    def _find_backend(self, backend_name):
        for back in self._backends:
            if back.name == backend_name:
                return back
        raise QiskitBackendNotFoundError(f"Backend {backend_name} not found")
