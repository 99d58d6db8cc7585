"""The Aer runners (``aer``, statevector, and chunked jobs) against Statevector."""

from __future__ import annotations

import numpy as np
import pytest
from _circuits import Z8, statevector_values

from qiskit_astar.backends import get_backend


@pytest.mark.usefixtures("new_process")
def test_aer_agrees_with_statevector_in_one_job(template, rows, tmp_path):
    aer = get_backend("aer", cache_dir=str(tmp_path))
    evs = aer.expectation_values(template, rows, Z8)
    assert aer.usage.jobs == 1 and aer.usage.rows == 1000 and evs.stderr is None
    probs = aer.probabilities(template, rows)
    assert aer.usage.jobs == 2 and aer.usage.transpiles == 1  # transpiled once, bound twice
    ref_evs, ref_probs = statevector_values(template, rows)
    np.testing.assert_allclose(evs.values, ref_evs, atol=1e-10)
    np.testing.assert_allclose(probs.values, ref_probs, atol=1e-10)


def test_chunking_splits_jobs(template, rows):
    aer = get_backend("aer", disk_cache=False, max_rows=300)
    est = aer.probabilities(template, rows)
    assert aer.usage.jobs == 4 and est.values.shape == (1000, 256)
    whole = get_backend("aer", disk_cache=False)  # one job: the chunks' values, in the same order
    np.testing.assert_allclose(est.values, whole.probabilities(template, rows).values, atol=1e-12)
    assert whole.usage.jobs == 1
    evs = aer.expectation_values(template, rows, Z8).values
    np.testing.assert_allclose(evs, whole.expectation_values(template, rows, Z8).values, atol=1e-12)
