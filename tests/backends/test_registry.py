"""get_backend and BackendConfig: names, settings, refusals, the listing of what runs here."""

from __future__ import annotations

import numpy as np
import pytest
from qiskit import QuantumCircuit

from qiskit_astar import BackendError
from qiskit_astar.backends import BackendConfig, available_backends, get_backend


@pytest.mark.parametrize(
    ("call", "error", "match"),
    [
        (
            lambda b, t: b.probabilities(t, np.zeros((3, 39))),
            ValueError,
            r"rows must have shape \(N, 40\) for the template's 40 parameters, got \(3, 39\)",
        ),
        (
            lambda b, t: b.probabilities(t, np.full((2, 40), np.nan)),
            ValueError,
            r"rows\[0, 0\] \(parameter 'θ\[0\]'\) is nan, not a finite number",
        ),
        (
            lambda b, t: b.expectation_values(t, np.zeros((1, 40)), ["ZZ"]),
            ValueError,
            "observable 0 acts on 2 qubits, the template has 8",
        ),
    ],
)
def test_bad_rows(template, call, error, match):
    with pytest.raises(error, match=match):
        call(get_backend("aer", disk_cache=False), template)


def test_unknown_and_misused_backends():
    with pytest.raises(ValueError, match="unknown backend 'qpu'; choose exact, aer, aer-shots"):
        get_backend("qpu")
    with pytest.raises(BackendError, match="unknown fake device 'FakeNowhere'"):
        get_backend("fake:FakeNowhere")
    with pytest.raises(ValueError, match="shots applies to sampling backends .*, not to backend 'aer'"):
        get_backend("aer", shots=100)
    with pytest.raises(
        BackendError, match="the exact backend computes a model's numpy reference: pass reference="
    ):
        get_backend("exact")
    with pytest.raises(TypeError, match=r"get_backend\(\) config must be a name, .*, got int"):
        get_backend(3)


@pytest.mark.parametrize(
    ("settings", "error", "match"),
    [
        (
            {"name": "aer-shots", "shots": 0},
            ValueError,
            r"BackendConfig.shots must be an integer in \[1, 1000000\], got 0",
        ),
        ({"name": "aer-shots", "shots": -5}, ValueError, r"BackendConfig.shots must be an integer in"),
        (
            {"name": "aer-shots", "shots": 2.5},
            TypeError,
            r"BackendConfig.shots must be an integer .* got float",
        ),
        (
            {"name": "fake:FakeFez", "optimization_level": 4},
            ValueError,
            r"optimization_level must be an integer in \[0, 3\]",
        ),
        (
            {"name": "aer", "max_rows": 0},
            ValueError,
            r"BackendConfig.max_rows must be an integer in \[1, 10000000\], got 0",
        ),
    ],
)
def test_backend_settings_are_checked_not_reinterpreted(settings, error, match):
    """Regression: --shots 0 became 1024."""
    with pytest.raises(error, match=match):
        BackendConfig(**settings)


def test_circuit_wider_than_device():
    wide = QuantumCircuit(6)
    wide.h(range(6))
    with pytest.raises(BackendError, match="the circuit has 6 qubits but fake_manila has 5"):
        get_backend("fake:FakeManilaV2").transpiled(wide)


def test_available_backends_lists_every_kind():
    names = [b["name"] for b in available_backends()]
    objects = ["BackendV2 object", "BaseSamplerV2 object", "BaseEstimatorV2 object"]
    assert names == ["exact", "aer", "aer-shots", "fake:NAME", "ibm[:NAME]", *objects]


def test_backend_is_a_deprecated_alias_of_runner():
    import qiskit_astar
    from qiskit_astar import backends

    with pytest.warns(DeprecationWarning, match="now called Runner .*not a qiskit.providers.Backend"):
        assert backends.Backend is backends.Runner
    with pytest.warns(DeprecationWarning, match="now called Runner"):
        assert qiskit_astar.Backend is qiskit_astar.Runner
