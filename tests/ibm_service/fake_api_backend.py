# This code is part of Qiskit.
#
# (C) Copyright IBM 2019-2026.
#
# This code is licensed under the Apache License, Version 2.0. You may
# obtain a copy of this license in the LICENSE.txt file in the root directory
# of this source tree or at http://www.apache.org/licenses/LICENSE-2.0.
#
# Any modifications or derivative works of this code must retain this
# copyright notice, and modified files need to carry a notice indicating
# that they have been altered from the originals.

"""Classes for FakeApiBackends."""

from dataclasses import dataclass
from datetime import datetime as python_datetime

from qiskit_ibm_runtime.fake_provider import FakeLimaV2, backends
from qiskit_ibm_runtime.fake_provider.fake_backend import FakeBackendV2


@dataclass
class FakeApiBackendSpecs:
    """FakeApiBackend specs."""

    backend_name: str
    """Backend name.

    If it matches with any class name in qiskit_ibm_runtime.fake_provider.backends,
    fake backend class is imported and used as a model of
    backend configuration, properties and deafults.
    """
    configuration: dict = None
    """Backend configuration to overwrite."""
    status: dict = None
    """Backend status to overwrite."""
    crns: list = None
    """Instances that can access this backend. None if all can."""


class FakeApiBackend:
    """Fake backend."""

    def __init__(self, specs: FakeApiBackendSpecs | None = None):
        if hasattr(backends, specs.backend_name):
            model_backend = getattr(backends, specs.backend_name)()
            if isinstance(model_backend, FakeBackendV2):
                model_backend._set_props_dict_from_json()
                self.configuration = model_backend._conf_dict
                self.properties = model_backend._props_dict

                # BackendV2 doesn't implement .status.
                # This is a copy of default definition in Qiskit.
                self.status = {
                    "backend_name": model_backend.name,
                    "backend_version": "1",
                    "operational": True,
                    "pending_jobs": 0,
                    "status_msg": "",
                }
            else:
                self.configuration = model_backend.configuration().to_dict()
                self.properties = model_backend.properties().to_dict()
                self.status = model_backend.status().to_dict()
        else:
            model_backend = FakeLimaV2()
            # FakeApiBackend can modify arbitrary configuration field.
            # Modified configuration may not match with the
            # model description for Lima device in the properties and defaults.
            # convert_to_target function may fail when its target is accessed
            # for the first time because of this mismatch.
            # To avoid unexpected errors, the properties and defaults are removed.
            self.configuration = model_backend.configuration().to_dict()
            self.configuration["backend_name"] = specs.backend_name
            self.status = model_backend.status().to_dict()
            self.properties = None

        self.configuration["online_date"] = python_datetime.now().isoformat()
        if specs.configuration:
            self.configuration.update(**specs.configuration)
        self.name = self.configuration["backend_name"]

        if specs.status:
            self.status.update(**specs.status)

        self.crns = specs.crns

    def has_access(self, crn):
        """Check if crn is accessible."""
        if not self.crns:
            return True
        return crn in self.crns
