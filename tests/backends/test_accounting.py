"""What the job plan and the usage say is what runs: twirling's real shots, the readout
calibration's shots and QPU time, an Estimator's shots, and settings that would act on nothing."""

from __future__ import annotations

import numpy as np
import pytest
from qiskit import QuantumCircuit
from qiskit.circuit import Parameter
from qiskit.primitives import StatevectorEstimator
from qiskit_ibm_runtime.fake_provider import FakeManilaV2

from qiskit_astar.backends import get_backend, job_plan
from qiskit_astar.backends.mitigation import CALIBRATION_SHOTS, calibration_circuits


def _template() -> QuantumCircuit:
    qc = QuantumCircuit(2)
    qc.ry(Parameter("a"), 0)
    qc.cx(0, 1)
    return qc


def test_a_twirled_plan_says_the_shots_the_runtime_takes():
    with get_backend("fake:FakeManilaV2", shots=100, twirling=True) as runner:
        planned = job_plan(_template(), runner, rows=1, heuristic_jobs=1).shots_per_row
        est = runner.probabilities(_template(), np.array([[0.3]]))
    assert est.shots == 128  # the runtime's sampler: 2 randomizations of 64
    assert planned == est.shots and runner.usage.shots == 128


def test_the_readout_calibration_is_in_the_plans_qpu_time():
    template = _template()
    with (
        get_backend("fake:FakeManilaV2", shots=200) as plain,
        get_backend("fake:FakeManilaV2", shots=200, mitigation="readout") as readout,
    ):
        bare = job_plan(template, plain, rows=10, heuristic_jobs=1)
        mitigated = job_plan(template, readout, rows=10, heuristic_jobs=1)
        isa, target = readout.transpiled(template, measured=True), readout.target
    delay = bare.shot_seconds - isa.estimate_duration(target, unit="s")
    calibration = sum(
        CALIBRATION_SHOTS * (c.estimate_duration(target, unit="s") + delay) for c in calibration_circuits(isa)
    )
    assert calibration > 0 and mitigated.calibration_shots == 2 * CALIBRATION_SHOTS
    assert mitigated.estimated_qpu_seconds == pytest.approx(bare.estimated_qpu_seconds + calibration)
    assert mitigated.total_shots == bare.total_shots + 2 * CALIBRATION_SHOTS


def test_ibms_estimator_counts_the_shots_it_was_asked_for():
    from qiskit_astar.backends.ibm import ibm_runner

    with ibm_runner(device=FakeManilaV2(), shots=500, resilience_level=0) as runner:
        runner.expectation_values(_template(), np.array([[0.3], [0.9]]), ["ZZ", "IZ"])
    assert runner.usage.jobs == 1 and runner.usage.shots == 2 * 500


def test_an_estimator_of_a_given_precision_counts_its_shots():
    with get_backend(StatevectorEstimator(default_precision=0.05, seed=1)) as runner:
        runner.expectation_values(_template(), np.array([[0.3], [0.9]]), ["ZZ"])
    assert runner.usage.shots == 2 * 400  # 1 / 0.05**2 per row


def test_resilience_level_is_refused_for_a_planner_that_asks_for_no_expectation_values():
    from qiskit_astar import generate_scenario, plan
    from qiskit_astar.backends import BackendConfig

    config = BackendConfig(name="ibm:ibm_fez", resilience_level=1)
    with pytest.raises(
        ValueError,
        match="resilience_level applies to planners whose heuristic asks for expectation values, not to cqrw",
    ):
        plan(generate_scenario("20-17", seed=0), planner="cqrw", backend=config)
