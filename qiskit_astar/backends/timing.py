"""The local time of a job plan on a simulator, measured on a few small jobs (a dry run's
estimate): nothing is read from or written to disk.
"""

from __future__ import annotations

import dataclasses
import time
from typing import Any

import numpy as np
from qiskit import QuantumCircuit

from .config import BackendConfig
from .registry import get_backend
from .runtime import twirled_shots

__all__ = ["SLOW_ROW_SECONDS", "LocalTime", "measured_local_time"]

SLOW_ROW_SECONDS = 2.0
"""A first job of one row slower than this is the estimate's only measured job."""


@dataclasses.dataclass(frozen=True)
class LocalTime:
    """Wall time of a job (its own, rows aside) and of a row of one circuit, and how measured."""

    per_job: float
    per_row: float
    how: str

    def seconds(self, jobs: int, rows: int) -> float:
        """The estimate for ``jobs`` jobs holding ``rows`` circuit rows in all."""
        return jobs * self.per_job + rows * self.per_row


def measured_local_time(template: QuantumCircuit, config: BackendConfig, reference: Any) -> LocalTime:
    """Wall time on a fresh runner of ``config`` (its disk cache off), mitigation aside (a job
    plan counts the circuits it adds to each row), from jobs of rows of random angles at the
    plan's shots (at fewer, a row's time does not scale with them: 4x too low from 128 shots to
    1,024 on FakeFez). With twirling a row is measured at one randomization's shots and counted
    once per randomization (each is a circuit of its own: with dynamical decoupling on a fake
    device a randomization takes seconds). A first job of one row pays what the runner
    transpiles, imports and builds; where it took over :data:`SLOW_ROW_SECONDS` it is the one
    measurement (its row's time, the job's own counted in it: the estimate errs high), else jobs
    of one row and of three (two rows can run side by side on two cores) are timed and give both.
    """
    randomizations = 1
    measured = dataclasses.replace(config, mitigation=None, disk_cache=False)
    if config.twirling and config.sampled_shots is not None:
        randomizations, each = twirled_shots(config.sampled_shots)
        measured = dataclasses.replace(measured, shots=each)
    observable = ["I" * (template.num_qubits - 1) + "Z"]
    rows = np.random.default_rng(0).uniform(0, 2 * np.pi, (3, template.num_parameters))
    per = f" of one randomization, times {randomizations}" if randomizations > 1 else ""
    seconds = []
    with get_backend(measured, reference=reference) as fresh:
        for n in (1, 1, 3):
            t = time.perf_counter()
            fresh.expectation_values(template, rows[:n], observable)
            seconds.append(time.perf_counter() - t)
            if seconds[0] > SLOW_ROW_SECONDS:
                how = f"on one job of 1 row{per}, its set-up included"
                return LocalTime(0.0, seconds[0] * randomizations, how)
    per_row = max((seconds[2] - seconds[1]) / 2, 0.0)
    how = f"on jobs of 1 and 3 rows{per}"
    return LocalTime(max(seconds[1] - per_row, 0.0), per_row * randomizations, how)
