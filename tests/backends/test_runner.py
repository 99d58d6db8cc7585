"""Runners composed of parts: every sampling kind under every mitigation against Statevector, a
description that follows every part, independent seeds for the samples of one estimate, the
caller's object run as the caller set it, and what a primitive returns checked."""

from __future__ import annotations

import numpy as np
import pytest
from _oracles import small_circuit
from qiskit import QuantumCircuit
from qiskit.circuit import ParameterVector
from qiskit.primitives import (
    BaseEstimatorV2,
    PrimitiveResult,
    StatevectorEstimator,
    StatevectorSampler,
)
from qiskit.primitives.primitive_job import PrimitiveJob
from qiskit.providers.fake_provider import GenericBackendV2
from qiskit.quantum_info import SparsePauliOp, Statevector
from qiskit_aer import AerSimulator
from qiskit_ibm_runtime.fake_provider import FakeManilaV2

from qiskit_astar.backends import BackendConfig, Runner, TranspileCache, get_backend
from qiskit_astar.backends.compile import TargetCompiler
from qiskit_astar.backends.device import device_executor
from qiskit_astar.backends.ibm import ibm_runner
from qiskit_astar.backends.mitigation import MitigationKind
from qiskit_astar.exceptions import BackendError

QC = small_circuit()
ROWS = np.random.default_rng(3).uniform(-3, 3, (30, 6))
OBS = [SparsePauliOp("IIZ"), SparsePauliOp("ZZI"), SparsePauliOp("ZIZ")]
MITIGATIONS = [None, *(k.value for k in MitigationKind)]
QUIET = {"cache": TranspileCache(False)}


def _assert_meets_statevector(est) -> None:
    """Within the estimate's own standard errors of Statevector's values: of 90 values, at
    least 85 % within 2 of them (95 % expected) and none beyond 5."""
    ref = np.array(
        [[Statevector(QC.assign_parameters(r)).expectation_value(o).real for o in OBS] for r in ROWS]
    )
    z = np.abs(est.values - ref) / est.stderr
    assert np.mean(z < 2) > 0.85 and z.max() < 5, (np.mean(z < 2), z.max())


def _sampling_runner(kind: str, mitigation: str | None) -> Runner:
    """A runner of each sampling kind with its noise off, so that Statevector is the oracle."""
    settings = {"shots": 4000, "mitigation": mitigation, "disk_cache": False}
    if kind == "aer-shots":
        return get_backend("aer-shots", **settings)
    if kind == "fake":
        return get_backend("fake:FakeManilaV2", noise_scale=0.0, **settings)
    if kind == "backend":
        return get_backend(AerSimulator(), **settings)
    if kind == "sampler":
        return get_backend(StatevectorSampler(), **settings)
    assert kind == "ibm"  # the runtime's Sampler in a Batch, on a noiseless simulator
    return ibm_runner(device=AerSimulator(), shots=4000, mitigation=mitigation, **QUIET)


@pytest.mark.parametrize("mitigation", MITIGATIONS)
@pytest.mark.parametrize("kind", ["aer-shots", "fake", "backend", "sampler", "ibm"])
def test_every_sampling_kind_under_every_mitigation_meets_statevector(kind, mitigation):
    with _sampling_runner(kind, mitigation) as runner:
        est = runner.expectation_values(QC, ROWS, OBS)
        described = runner.describe()
    _assert_meets_statevector(est)
    scales = 3 if mitigation in ("zne", "both") else 1
    calibrations = 2 if mitigation in ("readout", "both") else 0
    assert runner.usage.circuits == scales * len(ROWS) + calibrations  # every row at every scale
    assert runner.usage.jobs == scales + (1 if calibrations else 0)
    assert described["mitigation_applied"] is (mitigation is not None)
    if mitigation is not None:
        with _sampling_runner(kind, None) as plain:
            assert plain.describe() != described
        assert described["mitigation"]["estimates"]["kind"] == mitigation


@pytest.mark.parametrize(
    ("backend", "what"),
    [("aer", "backend 'aer'"), (StatevectorEstimator(), "StatevectorEstimator")],
)
def test_mitigation_is_refused_where_nothing_is_sampled(backend, what):
    with pytest.raises(ValueError, match=f"mitigation applies to sampling backends .*, not to {what}"):
        get_backend(backend, mitigation="zne")


def test_a_zne_estimate_samples_its_scales_with_independent_seeds():
    """64 identical rows: the deviations of scale 1 and scale 3 from their means are uncorrelated
    (they were 0.80-0.85 correlated with one seed for every scale), and the same check on a
    runner given one seed for all scales finds the correlation, so the check can fail."""
    th = ParameterVector("t", 2)
    qc = QuantumCircuit(2)
    qc.ry(th[0], 0)
    qc.cx(0, 1)
    qc.ry(th[1], 1)
    rows = np.tile([[1.1, 0.4]], (64, 1))

    def scale_samples(runner: Runner) -> list[np.ndarray]:
        seen = []
        real = runner.executor.probabilities

        def spy(*args, **kwargs):
            ran = real(*args, **kwargs)
            seen.append(ran.estimate.values)
            return ran

        runner.executor.probabilities = spy  # type: ignore[method-assign]
        runner.expectation_values(qc, rows, ["IZ", "ZI"])
        return seen

    def correlation(samples: list[np.ndarray]) -> float:
        a, b = (s[:, 0] - s[:, 0].mean() for s in samples[:2])
        return float(np.corrcoef(a, b)[0, 1])

    independent = get_backend("fake:FakeManilaV2", shots=256, mitigation="zne", seed=11, disk_cache=False)
    assert abs(correlation(scale_samples(independent))) < 0.35
    shared = get_backend("fake:FakeManilaV2", shots=256, mitigation="zne", seed=11, disk_cache=False)
    one = shared._seeds(1, 0)[0]
    shared._seeds = lambda n, job: [one] * n  # type: ignore[method-assign]
    assert correlation(scale_samples(shared)) > 0.6


def test_a_resumed_run_draws_the_seeds_of_the_first(tmp_path):
    settings = {"shots": 200, "max_rows": 2, "disk_cache": False, "seed": 5}
    rows = np.random.default_rng(0).uniform(-3, 3, (6, 6))
    whole = get_backend("aer-shots", **settings).probabilities(QC, rows).values
    first = get_backend("aer-shots", checkpoint_dir=str(tmp_path), **settings)
    first.probabilities(QC, rows[:4])  # two of three jobs done, then the run stops
    again = get_backend("aer-shots", checkpoint_dir=str(tmp_path), **settings)
    resumed = again.probabilities(QC, rows).values
    assert again.usage.resumed_jobs == 2 and again.usage.jobs == 1
    np.testing.assert_array_equal(resumed, whole)


def _compiled(level: int = 2, seed: int = 0) -> TargetCompiler:
    return TargetCompiler(FakeManilaV2(), optimization_level=level, seed=seed)


def test_two_runners_that_differ_in_one_part_describe_themselves_differently():
    compiler = _compiled()
    fast = device_executor(compiler, name="fake:FakeManilaV2", kind="fake", shots=100)
    runtime = device_executor(compiler, name="fake:FakeManilaV2", kind="ibm", shots=100)
    base = Runner(fast, compiler, shots=100, seed=0, **QUIET).describe()
    variants = {
        "executor": Runner(runtime, compiler, shots=100, seed=0, **QUIET),
        "compiler": Runner(fast, _compiled(level=1), shots=100, seed=0, **QUIET),
        "mitigation": Runner(fast, compiler, shots=100, seed=0, mitigation="zne", **QUIET),
        "shots": Runner(fast, compiler, shots=101, seed=0, **QUIET),
        "seed": Runner(fast, compiler, shots=100, seed=1, **QUIET),
        "noise": Runner(
            device_executor(compiler, name="fake:FakeManilaV2", kind="fake", shots=100, noise_scale=2.0),
            compiler,
            shots=100,
            seed=0,
            **QUIET,
        ),
    }
    described = {part: r.describe() for part, r in variants.items()}
    assert all(d != base for d in described.values()), [p for p, d in described.items() if d == base]
    assert len({str(sorted(d.items(), key=str)) for d in described.values()}) == len(variants)


def test_the_callers_backend_runs_with_its_own_seed_and_records_it():
    values = []
    for seed in (1, 2, 1):
        with get_backend(AerSimulator(seed_simulator=seed), shots=300, disk_cache=False) as runner:
            values.append(runner.probabilities(QC, ROWS).values)
            described = runner.describe()
            assert described["device_options"] == {"seed_simulator": seed}
            assert described["sampler"] == "BackendSamplerV2" and described["seeded_by"] == "device"
    assert not np.array_equal(values[0], values[1]) and np.array_equal(values[0], values[2])
    with get_backend(AerSimulator(), shots=300, disk_cache=False) as ours:
        assert ours.describe()["device_options"] == {} and ours.describe()["seeded_by"] == "runner"


@pytest.mark.parametrize(
    ("obj", "setting", "value", "what"),
    [
        (StatevectorSampler(), "seed", 0, "StatevectorSampler"),
        (AerSimulator(), "noise_scale", 0, "AerSimulator"),
        (AerSimulator(), "noise_scale", 0.0, "AerSimulator"),
        (FakeManilaV2(), "session", False, "FakeManilaV2"),
        (StatevectorEstimator(), "shots", 10, "StatevectorEstimator"),
    ],
)
def test_a_setting_given_for_an_object_it_does_not_apply_to_is_refused_even_at_zero(
    obj, setting, value, what
):
    with pytest.raises(ValueError, match=f"{setting} applies to .*, not to {what}"):
        get_backend(obj, **{setting: value})


def test_session_on_a_fake_device_is_refused_by_its_declaration():
    with pytest.raises(
        ValueError, match=r"BackendConfig.session applies to IBM Quantum \(ibm\[:NAME\]\), not to"
    ):
        BackendConfig(name="fake:FakeFez", session=True)


def test_a_generator_seeded_sampler_is_never_resumed_from_a_checkpoint(tmp_path):
    results = []
    for seed in (1, 2):
        sampler = StatevectorSampler(seed=np.random.default_rng(seed), default_shots=500)
        runner = get_backend(sampler, checkpoint_dir=str(tmp_path), disk_cache=False)
        assert runner.describe()["describable"] is False
        results.append(runner.probabilities(QC, ROWS).values)
        assert runner.usage.resumed_jobs == 0
    assert not np.array_equal(*results)
    assert list(tmp_path.glob("*")) == []  # nothing was kept to be read back


def test_credential_like_options_are_never_recorded():
    sampler = StatevectorSampler(default_shots=64)
    sampler.options = {  # type: ignore[attr-defined]
        "access_key": "AKIA-s3cr3t",
        "private_key": "-----BEGIN s3cr3t",
        "pwd": "s3cr3t",
        "endpoint": "https://user:s3cr3t@example.com",
        "headers": {"X-Api-Key": "s3cr3t", "Authorization": "bearer s3cr3t"},
        "default_shots": 64,
    }
    with get_backend(sampler, disk_cache=False) as runner:
        described = runner.describe()
    assert "s3cr3t" not in str(described) and described["options"]["options"] == {"default_shots": 64}
    assert described["describable"] is False  # what it left out is set


class _Returning(BaseEstimatorV2):
    """An estimator whose results are whatever the test says."""

    def __init__(self, make):
        self.make = make

    def run(self, pubs, *, precision=None):
        job = PrimitiveJob(lambda: self.make(list(pubs)))
        job._submit()
        return job


def _evs(values):
    from qiskit.primitives import DataBin, PubResult

    return PrimitiveResult([PubResult(DataBin(evs=np.asarray(values), stds=np.zeros_like(values), shape=()))])


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda pubs: PrimitiveResult([]), "_Returning returned 0 results for 1 PUBs"),
        (lambda pubs: _evs(np.zeros(5)), r"_Returning returned \(5,\) values for 30 rows x 3 observables"),
        (lambda pubs: _evs(np.full(90, np.nan)), "_Returning returned values that are not finite"),
        (lambda pubs: 42, "_Returning returned int, not a PrimitiveResult"),
    ],
)
def test_what_an_estimator_returns_is_checked_and_a_failure_names_it(make, message):
    with pytest.raises(BackendError, match=message):
        get_backend(_Returning(make)).expectation_values(QC, ROWS, OBS)


def test_an_estimators_precision_gives_exact_values_or_shots_never_a_crash():
    fine = get_backend(StatevectorEstimator(default_precision=1e-200)).probabilities(QC, ROWS)
    exact = np.array([Statevector(QC.assign_parameters(r)).probabilities() for r in ROWS])
    np.testing.assert_allclose(fine.values, exact, atol=1e-9)
    assert fine.shots is None
    coarse = get_backend(StatevectorEstimator(default_precision=1.0, seed=0)).probabilities(QC, ROWS)
    assert coarse.shots == 1 and np.allclose(coarse.values.sum(axis=1), 1) and (coarse.values >= 0).all()


def test_a_device_the_circuit_cannot_be_mapped_to_is_named():
    split = GenericBackendV2(4, coupling_map=[[0, 1], [1, 0], [2, 3], [3, 2]], seed=1)
    qc = QuantumCircuit(4)
    qc.h(0)
    for j in range(3):
        qc.cx(j, j + 1)
    with pytest.raises(BackendError, match=f"cannot transpile .* for {split.name}: "):
        get_backend(split, disk_cache=False).probabilities(qc, np.zeros((1, 0)))
