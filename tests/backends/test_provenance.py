"""What produced a number is recorded by content: two objects that share a name never share a
checkpoint, a cache entry or a resumed reproduction cell; no credential is ever recorded."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from importlib.metadata import version

import pytest
from qiskit.primitives import StatevectorSampler
from qiskit.providers.fake_provider import GenericBackendV2
from qiskit_ibm_runtime.executor_sampler import Sampler
from qiskit_ibm_runtime.fake_provider import FakeManilaV2

from qiskit_astar import get_backend
from qiskit_astar.backends.provenance import (
    describable,
    mitigation_of,
    object_options,
    provenance,
    target_fingerprint,
)
from qiskit_astar.experiments import ReproductionSettings, reproduce, summarize


def test_provenance_names_the_class_package_and_version():
    p = provenance(StatevectorSampler())
    assert p == {
        "class": "qiskit.primitives.statevector_sampler.StatevectorSampler",
        "package": "qiskit",
        "version": version("qiskit"),
    }


def test_target_fingerprint_follows_content_not_name():
    a, b = GenericBackendV2(5, seed=3), GenericBackendV2(5, seed=3)
    c = GenericBackendV2(5, seed=4)
    assert a.name == c.name
    assert target_fingerprint(a.target) == target_fingerprint(b.target) != target_fingerprint(c.target)


def test_credentials_in_options_are_never_recorded():
    @dataclass
    class Opts:
        default_shots: int = 10
        token: str = "s3cr3t-token"
        extra: dict = field(default_factory=lambda: {"api_key": "s3cr3t-key", "depth": 2})

    class Primitive:
        options = Opts()

    recorded = json.dumps(object_options(Primitive()))
    assert "s3cr3t" not in recorded and json.loads(recorded) == {"options": {"default_shots": 10}}
    assert not describable(Primitive())  # what it left out is set: never resumed from a checkpoint


def test_mitigation_is_read_from_the_options_as_switched_on():
    plain = Sampler(mode=FakeManilaV2())
    assert mitigation_of(object_options(plain)) == {}  # defaults present, nothing switched on
    twirled = Sampler(mode=FakeManilaV2())
    twirled.options.twirling.enable_gates = True
    on = get_backend(twirled).describe()
    assert on["mitigation_applied"] and on["mitigation"]["twirling"]["enable_gates"] is True
    assert "dynamical_decoupling" not in on["mitigation"]


def test_a_resumed_cell_of_another_sampler_is_recomputed(tmp_path):
    def settings(seed):
        return ReproductionSettings(
            scenarios=("20-17",),
            seeds=(0,),
            planners=("euclidean", "cqrw"),
            preset="hardware",
            backend=StatevectorSampler(seed=seed),
        )

    first = reproduce(settings(1), out=tmp_path)
    lines: list[str] = []
    same = reproduce(settings(1), out=tmp_path, resume=True, report=lines.append)
    assert lines == [] and same[0].to_dict() == first[0].to_dict()  # the same object's content: reused
    other = reproduce(settings(2), out=tmp_path, resume=True, report=lines.append)
    assert lines == ["resume: recomputing 1 stored cell(s): 1 made with other settings"]
    assert other[0].produced_by["backend"]["options"] == {"default_shots": 1024, "seed": 2}
    assert summarize(other, ("euclidean", "cqrw"))[1].planner == "cqrw"


def test_an_object_backend_is_refused_across_processes():
    s = ReproductionSettings(
        scenarios=("20-17",), seeds=(0,), planners=("cqrw",), backend=StatevectorSampler()
    )
    with pytest.raises(ValueError, match="run it with jobs=1 and no dask"):
        reproduce(s, jobs=2)
