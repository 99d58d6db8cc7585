from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from _circuits import random_template

MOVINGAI = Path(__file__).resolve().parent / "data" / "movingai"
"""The Moving AI benchmark files, vendored with their origin and licence (README.md there)."""


@pytest.fixture
def movingai() -> Path:
    return MOVINGAI


@pytest.fixture(scope="module")
def template():
    """A random 8-qubit, 40-parameter template."""
    return random_template()


@pytest.fixture(scope="module")
def rows():
    """1000 parameter rows for ``template``."""
    return np.random.default_rng(1).uniform(-np.pi, np.pi, (1000, 40))


@pytest.fixture
def new_process():
    """This process's memory of transpiled circuits emptied, before and after, as in a new
    process: for a test that counts transpiles or looks for what was written to disk (the suite
    runs in a random order, and an earlier test may have transpiled the same circuit)."""
    from qiskit_astar.backends import TranspileCache

    TranspileCache.forget()
    yield
    TranspileCache.forget()


IBM_DEVICE = "fake_guadalupe"
"""The device the fake IBM service offers (16 qubits: the least busy device must have 8)."""


@pytest.fixture
def ibm_service(monkeypatch):
    """IBM Quantum, offline: ``QiskitRuntimeService()`` is a client (the runtime's own code) of
    a fake server (:mod:`ibm_service.server`) offering :data:`IBM_DEVICE`; the server is
    returned, to steer and inspect."""
    import logging

    import qiskit_ibm_runtime
    from ibm_service.server import FakeApiBackendSpecs, Server, service

    logging.getLogger("qiskit_ibm_runtime").setLevel(logging.ERROR)
    up = Server([FakeApiBackendSpecs(backend_name="FakeGuadalupeV2")], {IBM_DEVICE: "FakeGuadalupeV2"})
    monkeypatch.setattr(qiskit_ibm_runtime, "QiskitRuntimeService", lambda **_: service(up))
    monkeypatch.setenv("QISKIT_IBM_TOKEN", "not-a-real-token")
    return up
